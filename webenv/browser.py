"""One Chromium process, many sessions: `Browser.launch()` and `Browser.new_session()`.

Why one process: a browser per episode costs a second of start-up and a few
hundred MiB; a BrowserContext costs a few ms and isolates cookies and storage
just as well. `host_map` becomes Chromium's --host-resolver-rules, so the
offline sites keep their own origins while being served from 127.0.0.1.

`proxy` (a `SafeProxy`, or the URL of one already running) sends every request
through that proxy instead, loopback included (Chromium sends localhost and
127.0.0.1 past a proxy unless told `<-loopback>`): on the open web the proxy,
not Chromium, resolves names, and the names it serves locally are its
resolver's business, so a browser takes a host_map or a proxy, not both.

A session may carry a politeness gate (its page loads paced per host) and an
identifying user-agent suffix, appended to this Chromium's own user agent.
"""

from __future__ import annotations

import asyncio
import os
from collections.abc import Generator
from typing import Any

from playwright.async_api import Error as PlaywrightError

from webenv.errors import BrowserCrashed, UrlRefused, WebEnvError, first_line
from webenv.politeness import HostGate
from webenv.proxy import SafeProxy
from webenv.session import DEFAULT_MAX_TREE_CHARS, Session
from webenv.timeouts import Timeouts
from webenv.urlpolicy import UrlPolicy

CHROMIUM_FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
                  # WebRTC sends UDP (STUN) to any address a page names, past both the URL policy's routes and
                  # the proxy: no UDP but through a proxy, and ours carries none. The first is Chrome's
                  # preference, the second the content layer's switch (the headless shell has no preferences)
                  "--webrtc-ip-handling-policy=disable_non_proxied_udp",
                  "--force-webrtc-ip-handling-policy=disable_non_proxied_udp"]
# Debian's chromium-headless-shell package; its /usr/bin wrapper starts this without exec, so the browser's pid
# (Browser.pid) would be the wrapper's
HEADLESS_SHELL = "/usr/lib/chromium/chromium-headless-shell"


def find_chromium(headless: bool = False) -> str | None:
    """The Chromium to launch. Headless, the headless shell when one is installed ($ROLLWRIGHT_HEADLESS_SHELL,
    else Debian's /usr/lib/chromium/chromium-headless-shell; the variable set empty turns it off); otherwise,
    or without one, $ROLLWRIGHT_CHROMIUM, else /usr/bin/chromium, else None (Playwright's own browser).

    Why the shell: the same Blink and V8 (Debian builds both from one source), minus Chrome's browser
    window. Headless Chrome still lays out and paints a tab strip and a toolbar for every context's window
    and redraws them on every load; measured on the scripted teacher (bench/pipeline.py), that was most
    of the browser process's 80 ms of CPU per step, and a context with its first page cost 250 ms of it
    (65 ms in the shell)."""
    if headless:
        shell = os.environ.get("ROLLWRIGHT_HEADLESS_SHELL")
        if shell and not os.access(shell, os.X_OK):
            raise FileNotFoundError(f"ROLLWRIGHT_HEADLESS_SHELL={shell} is not an executable")
        if shell is None and os.access(HEADLESS_SHELL, os.X_OK):
            shell = HEADLESS_SHELL
        if shell:
            return shell
    env = os.environ.get("ROLLWRIGHT_CHROMIUM")
    if env:
        if not os.access(env, os.X_OK):
            raise FileNotFoundError(f"ROLLWRIGHT_CHROMIUM={env} is not an executable")
        return env
    return "/usr/bin/chromium" if os.access("/usr/bin/chromium", os.X_OK) else None


def _browser_pids() -> set[int]:
    """Top-level Chromium processes below this Python process (the Playwright driver's children)."""
    import psutil

    out = set()
    for p in psutil.Process().children(recursive=True):
        try:
            if "chrom" in p.name() and "chrom" not in p.parent().name():
                out.add(p.pid)
        except psutil.Error:
            continue
    return out


class Browser:
    """Use as `async with Browser.launch(...) as browser:` (or `browser = await Browser.launch(...)`)."""

    def __init__(self, *, headless: bool = True, viewport: tuple[int, int] = (1280, 720),
                 host_map: dict[str, str] | None = None, executable_path: str | None = None,
                 extra_args: list[str] | None = None, timeouts: Timeouts | None = None,
                 proxy: SafeProxy | str | None = None) -> None:
        if proxy is not None and host_map:
            raise ValueError("Browser takes host_map or proxy, not both: with a proxy, name the local hosts "
                             "in the proxy's resolver (StaticResolver) and pin their ports (allow_addrs)")
        self.proxy = proxy  # a SafeProxy not yet started is started and closed with the browser
        self._owns_proxy = False
        self.headless = headless
        self.timeouts = timeouts or Timeouts()  # every session's deadlines unless new_session names its own
        self.viewport = viewport
        self.host_map = dict(host_map or {})
        self.executable_path = executable_path
        self.extra_args = list(extra_args or [])
        self._pw: Any = None
        self._browser: Any = None
        self._sessions: set[Session] = set()
        self._dead = False
        self._pid: int | None = None
        self._user_agent: str | None = None

    @classmethod
    def launch(cls, **kwargs: Any) -> Browser:
        """A browser to start with `async with` or `await` (kwargs: headless, viewport, host_map,
        executable_path, extra_args, timeouts: the default deadlines of its sessions, proxy)."""
        return cls(**kwargs)

    def __await__(self) -> Generator[Any, None, Browser]:
        return self.start().__await__()

    async def __aenter__(self) -> Browser:
        return await self.start()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    def args(self) -> list[str]:
        args = CHROMIUM_FLAGS + self.extra_args
        if self.host_map:
            rules = ", ".join(f"MAP {h} {ip}" for h, ip in self.host_map.items())
            args.append(f"--host-resolver-rules={rules}")
        return args

    async def start(self) -> Browser:
        if self._browser is not None:
            return self
        from playwright.async_api import async_playwright  # heavy: only when a browser starts

        exe = self.executable_path or find_chromium(self.headless)
        proxy = None
        if isinstance(self.proxy, SafeProxy) and not self.proxy.started:
            await self.proxy.start()
            self._owns_proxy = True
        if self.proxy is not None:
            server = self.proxy.url if isinstance(self.proxy, SafeProxy) else self.proxy
            proxy = {"server": server, "bypass": "<-loopback>"}  # becomes --proxy-bypass-list=<-loopback>
        self._pw = await async_playwright().start()
        before = _browser_pids()
        try:
            self._browser = await self._pw.chromium.launch(executable_path=exe, headless=self.headless,
                                                           args=self.args(), proxy=proxy)
        except PlaywrightError as e:  # no such executable, or it would not start
            await self._pw.stop()
            self._pw = None
            if self._owns_proxy and isinstance(self.proxy, SafeProxy):
                await self.proxy.close()
                self._owns_proxy = False
            where = exe or "Playwright's own Chromium"
            raise WebEnvError(f"could not start Chromium ({where}): {first_line(e, 300)}; "
                              f"install it or set ROLLWRIGHT_CHROMIUM=/path/to/chromium") from e
        self._dead = False
        self._user_agent = None
        new = _browser_pids() - before
        self._pid = min(new) if len(new) == 1 else None
        self._browser.on("disconnected", self._on_disconnected)
        return self

    def _on_disconnected(self, _b: Any = None) -> None:
        self._dead = True

    @property
    def alive(self) -> bool:
        return self._browser is not None and not self._dead and self._browser.is_connected()

    @property
    def pid(self) -> int | None:
        """The browser process id (memory accounting, tests that kill it), if known."""
        return self._pid

    async def user_agent(self) -> str:
        """This Chromium's own user agent (asked once per start)."""
        if self._user_agent is None:
            cdp = await self._browser.new_browser_cdp_session()
            try:
                self._user_agent = (await cdp.send("Browser.getVersion"))["userAgent"]
            finally:
                await cdp.detach()
        return self._user_agent

    async def new_session(self, url: str = "about:blank", *, policy: UrlPolicy | None = None,
                          extra_headers: dict[str, str] | None = None, timeouts: Timeouts | None = None,
                          max_tree_chars: int = DEFAULT_MAX_TREE_CHARS, clickables: bool = True,
                          gate: HostGate | None = None, user_agent_suffix: str | None = None) -> Session:
        """A fresh context with one tab at `url`, under `timeouts` (default: the browser's). Raises UrlRefused if the policy
        refuses `url`, BrowserCrashed if the browser is gone. A start page that fails to load is
        reported as the first observation's error. `gate`: paces its page loads per host (the start
        page's too); `user_agent_suffix`: appended to the user agent of its every request."""
        if not self.alive:
            raise BrowserCrashed("the browser process is gone; call restart()")
        policy = policy or UrlPolicy()
        reason = policy.check(url)
        if reason:
            raise UrlRefused(f"{url[:200]}: {reason}")
        try:
            ua = f"{await self.user_agent()} {user_agent_suffix.strip()}" if user_agent_suffix else None
            context = await self._browser.new_context(
                viewport={"width": self.viewport[0], "height": self.viewport[1]}, accept_downloads=False,
                service_workers="block", extra_http_headers=dict(extra_headers) if extra_headers else None,
                user_agent=ua)
        except PlaywrightError as e:
            if not self.alive:
                raise BrowserCrashed("the browser process is gone") from e
            raise
        session = Session(self, context, policy, timeouts=timeouts or self.timeouts, max_tree_chars=max_tree_chars,
                          clickables=clickables, gate=gate)
        self._sessions.add(session)
        try:
            await session.start(url)
        except BaseException as e:  # includes cancellation by a caller's deadline: never leak the context
            await asyncio.shield(session.close())
            if isinstance(e, Exception) and not self.alive:
                raise BrowserCrashed("the browser process is gone") from e
            raise
        return session

    def forget(self, session: Session) -> None:
        """Drop a session that closed itself from this browser's list (`Session.close` calls it)."""
        self._sessions.discard(session)

    @property
    def sessions(self) -> list[Session]:
        return list(self._sessions)

    async def close(self) -> None:
        for s in list(self._sessions):
            await s.close()
        if self._browser is not None:
            try:
                await asyncio.wait_for(self._browser.close(), 15.0)
            except (TimeoutError, PlaywrightError):
                pass  # already dead or hung: stopping the driver below ends its process either way
        if self._pw is not None:
            try:
                await self._pw.stop()
            except Exception:  # broad on purpose: the last step of close, on a driver whose pipe may have
                pass  # broken with a killed browser (it raises what its transport raises); nothing is left to stop
        self._browser = self._pw = None
        if self._owns_proxy and isinstance(self.proxy, SafeProxy):
            await self.proxy.close()
            self._owns_proxy = False

    async def restart(self) -> Browser:
        """Close whatever is left of this browser and start a new one (its sessions become unusable)."""
        for s in list(self._sessions):
            s.closed = True
        self._sessions.clear()
        await self.close()
        return await self.start()
