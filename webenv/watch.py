"""What a page is doing: requests in flight, a navigation under way (until its load event), a crash.

Why: after an action the session waits for the page to settle (a navigation
to reach DOMContentLoaded, the network to go quiet) under a short cap, instead
of sleeping a fixed time. The events come from Playwright; nothing is polled.
"""

from __future__ import annotations

import asyncio
import time
from typing import Any

from playwright.async_api import Error as PlaywrightError

DOWNLOAD_GRACE_S = 1.0


class PageWatch:
    """Listens to one page's events; `settle(cap_s)` waits until it is quiet or the cap passes."""

    def __init__(self, page: Any) -> None:
        self.page = page
        self.inflight: set[Any] = set()
        self.nav_request: Any = None
        self.crashed = False
        self.closed = False
        self.refused: list[str] = []  # main-frame navigations the policy refused, since last read
        self.downloads: list[str] = []
        # a tab the site opened may have started loading before these listeners existed
        self.fresh = True
        self.nav_ends = 0  # main-frame navigations that ended (loaded, failed, became a download)
        self.aborted = False  # the last main-frame navigation was aborted (refused, replaced, or a download)
        self._changed = asyncio.Event()
        page.on("request", self._on_request)
        page.on("requestfinished", self._on_done)
        page.on("requestfailed", self._on_done)
        page.on("load", self._on_load)
        page.on("crash", self._on_crash)
        page.on("close", self._on_close)
        page.on("download", self._on_download)

    def _poke(self) -> None:
        self._changed.set()

    def _on_request(self, req: Any) -> None:
        self.inflight.add(req)
        try:
            if req.is_navigation_request() and req.frame == self.page.main_frame:
                self.nav_request = req
        except PlaywrightError:
            pass  # a service worker's request has no frame: it is no navigation of this page
        self._poke()

    def _on_done(self, req: Any) -> None:
        self.inflight.discard(req)
        if req is self.nav_request and req.failure is not None:
            self.nav_request = None
            self.nav_ends += 1
            # a navigation that became a download fails as aborted, and its download event may come after
            self.aborted = "ERR_ABORTED" in str(req.failure)
        self._poke()

    def _on_load(self, _page: Any = None) -> None:
        self.nav_request = None
        self.nav_ends += 1
        self._poke()

    def _on_crash(self, _page: Any = None) -> None:
        self.crashed = True
        self._poke()

    def _on_close(self, _page: Any = None) -> None:
        self.closed = True
        self._poke()

    def _on_download(self, download: Any) -> None:
        self.nav_request = None  # a navigation that turned into a download never loads
        self.nav_ends += 1
        self._poke()
        self.downloads.append(download.url)
        asyncio.ensure_future(download.cancel())

    def quiet(self) -> bool:
        return self.nav_request is None and not self.inflight

    async def settle(self, cap_s: float, leaving_since: int | None = None) -> bool:
        """Wait for no navigation pending and no request in flight; True if reached within cap_s.

        `leaving_since` (a `nav_ends` count taken before the action): the document said it was
        being left, so first wait for that navigation to end. Its request event may reach us after
        the page has answered, and the page would look quiet in between."""
        deadline = time.monotonic() + max(cap_s, 0.0)
        if leaving_since is not None and not await self._until(lambda: self.nav_ends > leaving_since, deadline):
            return False
        if leaving_since is not None and self.aborted and not self.refused:
            # aborted with no refusal of ours: give its download event a moment to arrive and be refused
            self.aborted = False
            # (unless another navigation replaced it: then that one is what to wait for)
            await self._until(lambda: bool(self.downloads) or self.nav_request is not None,
                              min(deadline, time.monotonic() + DOWNLOAD_GRACE_S))
        if self.fresh:
            self.fresh = False
            try:  # Playwright knows whether the load already happened
                await asyncio.wait_for(self.page.wait_for_load_state("load"), max(cap_s, 0.0))
            except (TimeoutError, PlaywrightError):  # closed before it loaded, or still loading
                return False
        return await self._until(self.quiet, deadline)

    async def _until(self, done: Any, deadline: float) -> bool:
        """Wait on the page's events until `done()` holds (or the page crashed or closed); False at the deadline."""
        while not (done() or self.crashed or self.closed):
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self._changed.clear()
            try:
                await asyncio.wait_for(self._changed.wait(), left)
            except TimeoutError:
                return False
        return True

    def take_refused(self) -> list[str]:
        out, self.refused = self.refused, []
        return out

    def take_downloads(self) -> list[str]:
        out, self.downloads = self.downloads, []
        return out
