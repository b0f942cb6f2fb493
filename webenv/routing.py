"""Every request of an episode's context under its URL policy, and page loads under the politeness gate.

Why in one place: the policy is what keeps a hostile page (or agent) on the sites it may reach, so each
request the page makes (navigations, iframes, subresources, popups, WebSockets) passes `UrlPolicy.check`
here before it leaves the browser. With a politeness gate (webenv.politeness), a main-frame document
request (a page load, not its subresources) also waits for its host's turn, within what is left of the
step, and the gate is told how the load ended. The page work (observe, act, settle) is the session's.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import Any
from urllib.parse import urlsplit

from playwright.async_api import Error as PlaywrightError

from webenv.errors import first_line
from webenv.politeness import HostGate
from webenv.urlpolicy import UrlPolicy
from webenv.watch import PageWatch

LOAD_MARGIN_S = 1.0  # of a step's time, left to the page load itself after a wait for its host's turn


class Routing:
    """The context's request routing. `watch_of(page)` finds the page's PageWatch (refusals are told
    there); `deadline` is when the step under way must end (None between steps), set by the session."""

    def __init__(self, policy: UrlPolicy, gate: HostGate | None, step_s: float,
                 watch_of: Callable[[Any], PageWatch | None]) -> None:
        self.policy, self.gate, self.step_s = policy, gate, step_s
        self.deadline: float | None = None
        self._watch_of = watch_of
        self._loads: dict[Any, str] = {}  # page-load request -> its gate ticket
        self._doc_status: dict[Any, int | None] = {}  # page -> HTTP status of its last main-document response
        self._tasks: set[asyncio.Task] = set()

    async def install(self, context: Any) -> None:
        """Route every request and socket of the context from now on."""
        await context.route("**/*", self._route)
        await context.route_web_socket("**/*", self._route_ws)

    def watch_page(self, page: Any) -> None:
        """Hear how the page's requests end (PageWatch listens to the same events: no extra traffic)."""
        page.on("requestfinished", self._load_done)
        page.on("requestfailed", self._load_done)

    def status(self, page: Any) -> int | None:
        """The HTTP status of the page's last main-document response (None: none yet, or a refusal)."""
        return self._doc_status.get(page)

    def close(self) -> None:
        """The context is closing: the loads it cuts short give their slots back."""
        for req in list(self._loads):
            self._release(req, None)

    async def _route(self, route: Any) -> None:
        req = route.request
        reason = self.policy.check(req.url)
        if reason is None and self.gate is not None and _page_load(req):
            reason = await self._admit(req)
        if reason is None:
            try:
                await route.continue_()
            except PlaywrightError:
                self._release(req, None)  # the page or its context closed while the request waited
            return
        try:
            nav = req.is_navigation_request()
            if nav and req.frame.parent_frame is None:
                w = self._watch_of(req.frame.page)
                if w is not None:
                    w.refused.append(f"navigation to {req.url[:200]} refused: {reason}")
            await route.abort("aborted" if nav else "blockedbyclient")
        except PlaywrightError:
            pass  # closed meanwhile (the request dies with it), or a service worker's request (no frame)

    async def _admit(self, req: Any) -> str | None:
        """Wait for the host's turn (at most what is left of the step, less the load's own time);
        None when the load may go, else why not."""
        host = (urlsplit(req.url).hostname or "").lower()
        if not host:
            return None
        left = (self.deadline - time.monotonic()) if self.deadline else self.step_s
        try:
            grant = await self.gate.acquire(host, max(0.0, left - LOAD_MARGIN_S))
        except Exception as e:  # a gate that cannot answer (its actor died): no load goes unpaced
            return f"politeness: the host gate did not answer ({first_line(e)})"
        if grant.refused:
            return grant.refused
        self._loads[req] = grant.ticket
        return None

    def _load_done(self, req: Any) -> None:
        """A request of the page finished or failed: for a main-frame document, keep its status for the
        observation and, if the gate let it through, tell the gate how it ended (the response came with
        the event: no round trip)."""
        if req not in self._loads and not _page_load(req):
            return
        status, retry_after = None, None
        try:
            resp = req.existing_response  # a property (Playwright 1.5x): the response came with the event
            if resp is not None:
                status, retry_after = resp.status, resp.headers.get("retry-after")
                refused = resp.headers.get("x-rollwright-refused")
                if refused:  # our egress proxy's answer, not the site's: a refusal, told as one
                    status = None
                    w = self._watch_of(req.frame.page)
                    if w is not None:
                        w.refused.append(f"navigation to {req.url[:200]} refused by the proxy: {refused[:200]}")
                self._doc_status[req.frame.page] = status
        except PlaywrightError:
            pass  # its page closed meanwhile: no status to keep
        self._release(req, status, retry_after)

    def _release(self, req: Any, status: int | None, retry_after: str | None = None) -> None:
        ticket = self._loads.pop(req, None)
        if ticket is None or self.gate is None:
            return
        task = asyncio.ensure_future(self.gate.release(ticket, status, retry_after))
        self._tasks.add(task)
        task.add_done_callback(_quiet_done)
        task.add_done_callback(self._tasks.discard)

    async def _route_ws(self, ws: Any) -> None:
        """WebSockets bypass request routing; the same policy applies to them."""
        reason = self.policy.check(ws.url)
        try:
            if reason is None:
                ws.connect_to_server()
            else:
                await ws.close(code=1008, reason="refused by the URL policy")
        except PlaywrightError:
            pass  # the page closed first: the socket is gone either way


def _page_load(req: Any) -> bool:
    """A main-frame document request: what a person's click or a typed address costs a site."""
    try:
        return req.resource_type == "document" and req.frame.parent_frame is None
    except PlaywrightError:  # a service worker's request has no frame
        return False


def _quiet_done(task: asyncio.Task) -> None:
    if not task.cancelled():
        task.exception()  # a release the gate could not take is lost with its actor; nothing to do here
