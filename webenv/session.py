"""One episode's browser: a fresh BrowserContext, its tabs, observe() and step().

Why a context per episode: no cookies, storage or cache leak from one episode
into the next. Every request the context makes goes through webenv.routing (the
URL policy, and the politeness gate for page loads), so a page cannot take the
agent where `goto` may not. Every observe and step runs under a deadline; agent
mistakes come back as `action_error`, page trouble as `error`, and only a dead
renderer or browser raises (BrowserCrashed).
"""

from __future__ import annotations

import asyncio
import time
import uuid
from typing import Any

from playwright.async_api import Error as PlaywrightError

from rollwright.schema import Tab
from webenv import actions as A
from webenv import execute
from webenv.errors import ActionError, BrowserCrashed, first_line
from webenv.frames import PAGE_SCRIPT, PageReader
from webenv.observation import Observation
from webenv.politeness import HostGate
from webenv.routing import Routing
from webenv.timeouts import Timeouts
from webenv.urlpolicy import UrlPolicy
from webenv.watch import PageWatch

DEFAULT_MAX_TREE_CHARS = 200_000


class Session:
    """A browsing episode. Create with `Browser.new_session`; `session.id` is a uuid4 hex."""

    def __init__(self, browser: Any, context: Any, policy: UrlPolicy, *, timeouts: Timeouts,
                 max_tree_chars: int, clickables: bool, gate: HostGate | None = None) -> None:
        self.id = uuid.uuid4().hex
        self.browser = browser
        self.context = context
        self.policy = policy
        self.timeouts = timeouts
        self.max_tree_chars = max_tree_chars
        self.clickables = clickables
        self.done = False
        self.answer: str | None = None
        self.closed = False
        self.pages: list[Any] = []
        self.active: Any = None
        self._watch: dict[Any, PageWatch] = {}
        self._reader: dict[Any, PageReader] = {}
        self._pending_error: str | None = None
        self._new_page = asyncio.Event()
        self.routing = Routing(policy, gate, timeouts.step_s, self._watch.get)
        self.last_settle_s = 0.0  # how long the last element action waited for the page to settle (bench.env)
        context.on("page", self._on_page)

    # ----- set-up -------------------------------------------------------------------------------
    async def start(self, url: str) -> None:
        """Put every request and socket of the context under the policy, then open the first tab at
        `url` (`Browser.new_session` calls it). A start page that fails to load does not raise: the
        first observation reports it as its error."""
        await self.routing.install(self.context)
        # before the page script, which keeps a reference to it: the page tells of its changes
        await self.context.expose_binding("__rwChanged", self._on_changed)
        await self.context.add_init_script(PAGE_SCRIPT)
        self.routing.deadline = time.monotonic() + self.timeouts.step_s
        try:
            await self._open(url)
        except ActionError as e:
            self._pending_error = str(e)
        finally:
            self.routing.deadline = None

    def _on_changed(self, source: dict, _version: Any = None) -> None:
        reader = self._reader.get(source.get("page"))
        if reader is not None:
            reader.changed(source.get("frame"))

    def _on_page(self, page: Any) -> None:
        if page in self._watch:
            return
        self._watch[page] = PageWatch(page)
        self._reader[page] = PageReader(page)
        self.pages.append(page)
        self._new_page.set()
        self.active = page  # a tab the site opens (target=_blank, window.open) comes to the front
        page.on("close", self._on_close)
        self.routing.watch_page(page)

    def _on_close(self, page: Any) -> None:
        if page in self.pages:
            self.pages.remove(page)
        if self.active is page:
            self.active = self.pages[-1] if self.pages else None

    async def _open(self, url: str) -> None:
        page = await self.context.new_page()
        self._on_page(page)
        if url and url != "about:blank":
            await self._navigate(page, url)

    async def _navigate(self, page: Any, url: str) -> None:
        try:
            await page.goto(url, wait_until="commit", timeout=self.timeouts.step_s * 1000)
        except PlaywrightError as e:
            if self._watch[page].crashed:
                raise
            refused = self._watch[page].take_refused()
            raise ActionError(refused[0] if refused else f"could not load {url[:200]}: {first_line(e)}") from None
        watch = self._watch[page]
        await watch.settle(self.timeouts.settle_s)
        # the load's own short timers and frame callbacks run too (a page that redirects itself 10 ms after
        # load): the first observation is of the page they leave, whatever the machine's load
        ends_before = watch.nav_ends
        _, leaving = await _after_action(page, self.timeouts.settle_s)
        if leaving:
            await watch.settle(self.timeouts.settle_s, leaving_since=ends_before)

    # ----- liveness -----------------------------------------------------------------------------
    def _check_alive(self) -> None:
        if self.closed:
            raise BrowserCrashed("the session is closed")
        if not self.browser.alive:
            raise BrowserCrashed("the browser process is gone")
        if self.active is not None and self._watch[self.active].crashed:
            raise BrowserCrashed("the page's renderer crashed")

    async def _ensure_tab(self) -> Any:
        if self.active is None or self.active.is_closed():
            await self._open("about:blank")
        return self.active

    # ----- observe ------------------------------------------------------------------------------
    async def observe(self, screenshot: str | None = None, quality: int = 80, *,
                      max_chars: int | None = None) -> Observation:
        """Look at the active tab: url, tabs, tree text, optional screenshot ("png" or "jpeg")."""
        self._check_alive()
        if screenshot is True:
            screenshot = "png"
        try:
            obs = await asyncio.wait_for(self._observe(screenshot, quality, max_chars), self.timeouts.observe_s)
        except TimeoutError:
            self._check_alive()
            page = self.active
            obs = Observation(url=page.url if page else "", title="", tabs=self._tabs_quick(),
                              error=f"the page did not respond within {self.timeouts.observe_s:g} s")
        except BrowserCrashed:
            raise
        except Exception as e:  # observe's contract: page trouble comes back as data, only a crash raises
            self._check_alive()
            if self.active is not None and self._watch[self.active].crashed:
                raise BrowserCrashed("the page's renderer crashed") from e
            obs = Observation(url=self.active.url if self.active else "", title="", tabs=self._tabs_quick(),
                              error=f"could not read the page: {first_line(e)}")
        if self._pending_error:
            obs.error = "; ".join(x for x in (self._pending_error, obs.error) if x)
            self._pending_error = None
        return obs

    async def _observe(self, screenshot: str | None, quality: int, max_chars: int | None) -> Observation:
        page = await self._ensure_tab()
        watch = self._watch[page]
        await watch.settle(min(self.timeouts.settle_s, self.timeouts.observe_s / 2))
        refused = watch.take_refused() + [f"download refused: {u[:200]}" for u in watch.take_downloads()]
        if refused:  # the page went somewhere refused on its own, between steps
            self._pending_error = "; ".join(x for x in (self._pending_error, *refused) if x)
        # the tree, the tab titles and the screenshot are independent: one round trip's wait, not three
        reader = self._reader[page]
        calls = [reader.read(max_chars=max_chars or self.max_tree_chars, clickables=self.clickables),
                 self._tabs(skip=page)]
        if screenshot:
            kind = "jpeg" if screenshot in ("jpeg", "jpg") else "png"
            calls.append(page.screenshot(type=kind, **({"quality": int(quality)} if kind == "jpeg" else {})))
        done = await asyncio.gather(*calls)
        (text, truncated, _), tabs = done[0], done[1]
        shot = done[2] if screenshot else None
        title = reader.title  # the tree's root is named by the title: no extra round trip
        for t in tabs:
            if t.active:
                t.title = title
        # the url the tree was read at, not the page's latest: a navigation committing meanwhile cannot pair
        # the new address with the old document's text
        main = page.main_frame
        return Observation(url=reader.url or page.url, title=title, tabs=tabs, axtree=text, screenshot=shot,
                           truncated=truncated, frames=[f.url for f in page.frames if f is not main],
                           status=self.routing.status(page))

    async def _tabs(self, skip: Any = None) -> list[Tab]:
        """Tabs in opening order; the title of `skip` is left empty for the caller to fill."""
        titles = await asyncio.gather(*(p.title() for p in self.pages if p is not skip), return_exceptions=True)
        it = iter(titles)
        titles = ["" if p is skip else next(it) for p in self.pages]
        return [Tab(title=t if isinstance(t, str) else "", url=p.url, active=p is self.active)
                for p, t in zip(self.pages, titles)]

    def _tabs_quick(self) -> list[Tab]:
        return [Tab(title="", url=p.url, active=p is self.active) for p in self.pages]

    # ----- step ---------------------------------------------------------------------------------
    async def step(self, action: A.Action, *, screenshot: str | None = None, quality: int = 80) -> Observation:
        """Do one action and return the next observation (with action_error if the action could not be done)."""
        self._check_alive()
        action_error: str | None = None
        page_error: str | None = None
        if self.done:
            action_error = "the episode has ended (stop was called)"
        else:
            self.routing.deadline = time.monotonic() + self.timeouts.step_s
            try:
                await asyncio.wait_for(self.act(action), self.timeouts.step_s)
            except ActionError as e:
                action_error = str(e)
            except TimeoutError:
                page_error = f"the action did not finish within {self.timeouts.step_s:g} s"
            except BrowserCrashed:
                raise
            except Exception as e:  # step's contract: a failed action is the agent's to read, only a crash raises
                self._check_alive()
                action_error = f"{action} failed: {first_line(e)}"
            finally:
                self.routing.deadline = None
        self._check_alive()
        refused = []
        if self.active is not None:
            w = self._watch[self.active]
            refused = w.take_refused() + [f"download refused: {u[:200]}" for u in w.take_downloads()]
        obs = await self.observe(screenshot=screenshot, quality=quality)
        if refused:
            action_error = "; ".join([*([action_error] if action_error else []), *refused])
        obs.action_error = action_error
        if page_error:
            obs.error = "; ".join(x for x in (page_error, obs.error) if x)
        return obs

    async def act(self, action: A.Action) -> None:
        """The action alone, without the look that `step` takes after it and without its deadline;
        raises ActionError for the agent's mistakes. For callers that time an action apart from
        the observation (bench.env); an agent's loop uses `step`."""
        if isinstance(action, A.Stop):
            self.done, self.answer = True, action.answer
            return
        if isinstance(action, A.NewTab):
            await self._open("about:blank")
            return
        if isinstance(action, A.TabFocus):
            if not 0 <= action.index < len(self.pages):
                raise ActionError(f"no tab {action.index}; tabs are numbered 0 to {len(self.pages) - 1}")
            self.active = self.pages[action.index]
            await self.active.bring_to_front()
            return
        if isinstance(action, A.CloseTab):
            page = await self._ensure_tab()
            await page.close()
            self._on_close(page)
            await self._ensure_tab()
            await self.active.bring_to_front()
            return
        page = await self._ensure_tab()
        watch = self._watch[page]
        deadline = time.monotonic() + self.timeouts.step_s
        if isinstance(action, A.Goto):
            reason = self.policy.check(action.url)
            if reason:
                raise ActionError(f"goto refused: {reason}")
            await self._navigate(page, action.url)
            return
        ends_before = watch.nav_ends
        if isinstance(action, (A.GoBack, A.GoForward)):
            go = page.go_back if isinstance(action, A.GoBack) else page.go_forward
            resp = await go(wait_until="commit", timeout=self.timeouts.step_s * 1000)
            if resp is None and isinstance(action, A.GoBack) and page.url in ("about:blank", ""):
                raise ActionError("there is no previous page in this tab")
        elif isinstance(action, (A.Click, A.Hover, A.Type)):
            await execute.act(self._reader[page], page, action, self.timeouts.action_s)
        else:
            raise ActionError(f"unsupported action {action!s}")
        n_pages = len(self.pages)
        settle_from = time.perf_counter()
        opened, leaving = await _after_action(page, min(self.timeouts.settle_s, deadline - time.monotonic()))
        cap = max(0.0, min(self.timeouts.settle_s, deadline - time.monotonic()))
        if opened and len(self.pages) == n_pages:
            # the page opened a tab (window.open, a link to another window): wait for it to arrive, not a fixed time
            self._new_page.clear()
            try:
                await asyncio.wait_for(self._new_page.wait(), cap)
            except TimeoutError:
                pass
        await watch.settle(max(0.0, min(self.timeouts.settle_s, deadline - time.monotonic())),
                           leaving_since=ends_before if leaving else None)
        self.last_settle_s = time.perf_counter() - settle_from

    # ----- close --------------------------------------------------------------------------------
    async def close(self) -> None:
        """Close the context (all its tabs); safe to call twice, and on a crashed session."""
        if self.closed:
            return
        self.closed = True
        self.browser.forget(self)
        self.routing.close()
        try:
            await asyncio.wait_for(self.context.close(), 10.0)
        except (TimeoutError, PlaywrightError):
            pass  # the browser is gone or hung: its contexts go with it (restart() or close() of the browser)


_SETTLE_JS = """window.__rw ? window.__rw.settled() : new Promise(r => {
  requestAnimationFrame(() => r([0, false])); setTimeout(() => r([0, false]), 50);
})"""


async def _after_action(page: Any, wait_s: float) -> tuple[int, bool]:
    """Let the work the action left for later run (frame callbacks, short timers: the page script
    knows which are pending), so navigations and requests it starts are seen by the watch before it
    waits for quiet. Returns how many window.open calls (and links to other windows) the page
    made since the last action, and whether the document is being left (its beforeunload fired, a
    form submission or link click went uncancelled, or the document was gone before it could
    answer). `wait_s`: how long a busy page may take to answer.

    Asked through Playwright's page, not the page reader's own CDP session (webenv.frames): its answer then comes after the
    page's events of the same moments, so a request the action started (a suggestion list's fetch on
    each keystroke) is in the watch before the watch is asked for quiet. Over the other session the
    answer could overtake that request's event, and the step end before the list arrived."""
    try:
        n, leaving = await asyncio.wait_for(page.evaluate(_SETTLE_JS), max(wait_s, 0.05))
        return int(n or 0), bool(leaving)
    except PlaywrightError:  # the document went away under the call: a navigation is under way
        return 0, True
    except (TimeoutError, TypeError, ValueError):  # busy, or a page that overwrote the counter
        return 0, False
