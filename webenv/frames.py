"""Read a whole page as tree text: one in-page pass per process, every frame stitched in under its iframe.

Why in the page: the browser already knows roles, names, states and what is rendered, and the agent needs
a few kilobytes of text, not the megabyte of accessibility JSON that CDP's `getFullAXTree` sends for a
results page. `page_script.js` (a context init script, so it runs before the page's own scripts) walks
the DOM, shadow roots and same-origin iframes included, and returns the finished lines with ids.
Cross-origin iframes (another process, or only another origin) cannot be entered from their parent:
each is read with one more call, at the same time as the top frame, and its text replaces the
placeholder line its parent left under the iframe's line.

Ids are numbers the page script hands out (`12`), stable while the element lives; elements of any
frame but the top one carry that frame's key (`2.57`). Keys are ours, given to a frame the first time
it is seen and again, a new one, when it loads another document, so an id never names two elements.

A second read of a page where nothing that shows has changed (the script's mutation observer and
input, focus and hover events keep a version) returns the text kept from the last read. The first
change after a read is also told to the session through a binding (`__rwChanged`), so while no frame
has told of one, the read makes no call at all; otherwise each frame answers with its version, and
only a changed frame sends its text. A read that fails leaves the page to be asked again.
"""

from __future__ import annotations

import asyncio
import json
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from playwright.async_api import Error as PlaywrightError

from webenv.cdp import RawCDP
from webenv.errors import first_line

PAGE_SCRIPT = (Path(__file__).parent / "page_script.js").read_text(encoding="utf-8")
TRUNCATION_MARKER = "[... tree cut at {limit} characters: {n} more elements not shown ...]"
_PLACEHOLDER = "\0"


def _call(method: str) -> str:
    """A function for `frame.evaluate` calling `window.__rw.<method>(arg)`, installing the script first in a
    document that came up without it (a tab's first about:blank, a frame created before the context's
    init script was registered)."""
    return f"(arg) => {{ if (!window.__rw) {{ {PAGE_SCRIPT} }} return window.__rw.{method}(arg); }}"


READ_JS = "(arg) => window.__rw ? window.__rw.read(arg) : null"  # short: sent on every read
INSTALL_READ_JS = _call("read")
SET_KEY_JS = _call("setKey")
ID_OF_JS = _call("idOf")
TAKE_JS = "() => (window.__rw ? window.__rw.take() : [0, false])"


def _origin(url: str) -> str | None:
    """The origin a frame's document has; None for documents that take their parent's (about:blank, srcdoc)."""
    if not url or url.startswith(("about:", "javascript:")):
        return None
    try:
        u = urlsplit(url)
    except ValueError:
        return "?"
    return f"{u.scheme}://{u.netloc}"


def _same_process_read(frame: Any) -> bool:
    """Whether the parent's pass can enter this frame (same origin as its parent, or inheriting it)."""
    parent = frame.parent_frame
    if parent is None:
        return True
    mine = _origin(frame.url)
    return mine is None or mine == _origin(parent.url)


class PageReader:
    """Tree text for one Playwright page; knows which frame holds which ids."""

    def __init__(self, page: Any) -> None:
        self.page = page
        self._keys: dict[Any, str] = {}  # frame (not the top one) -> its key
        self._by_key: dict[str, Any] = {}
        self._next_key = 2
        self._owner: dict[Any, str] = {}  # frame read apart -> the id of its iframe in its parent's text
        self._last: dict[Any, tuple[str, str]] = {}  # frame -> (stamp, text) of its last read
        self.title = ""
        self.url = ""
        self._cdp: RawCDP | None = None
        # the last read: (what it was read for, its answer, whether every frame of it tells its changes)
        self._final: tuple[tuple, tuple[str, bool, int], bool] | None = None
        self._dirty = True
        self.reused = 0  # reads answered with "nothing changed" (figures for tests and bench)
        self.unasked = 0  # of those, the ones answered without a call into the page
        page.on("framenavigated", self._navigated)
        page.on("framedetached", self._detached)

    def _forget(self, frame: Any) -> None:
        """A frame's document is gone: nothing read before stands, and its key goes (a new document gets a
        new key, so its ids cannot alias the old ones)."""
        self._last.clear()
        self._final = None
        self._dirty = True
        key = self._keys.pop(frame, None)
        if key is not None:
            self._by_key.pop(key, None)

    def _navigated(self, frame: Any) -> None:
        self._forget(frame)

    def _detached(self, frame: Any) -> None:
        self._forget(frame)
        self._owner.pop(frame, None)

    def frame_of(self, key: str) -> Any | None:
        """The frame whose ids carry `key` ("" for the top frame)."""
        if not key:
            return self.page.main_frame
        fr = self._by_key.get(key)
        return None if fr is None or fr.is_detached() else fr

    async def _give_keys(self, frames: list[Any]) -> None:
        async def give(fr: Any, key: str) -> None:
            try:
                await fr.evaluate(SET_KEY_JS, key)
            except PlaywrightError:  # detached or navigating: it gets a key on the next read
                self._keys.pop(fr, None)
                self._by_key.pop(key, None)

        todo = []
        for fr in frames:
            if fr not in self._keys:
                key = str(self._next_key)
                self._next_key += 1
                self._keys[fr] = key
                self._by_key[key] = fr
                todo.append(give(fr, key))
        if todo:
            await asyncio.gather(*todo)

    async def _owner_id(self, frame: Any) -> str | None:
        got = self._owner.get(frame)
        if got is not None:
            return got
        parent = frame.parent_frame
        pkey = "" if parent is self.page.main_frame else self._keys.get(parent)
        if parent is None or pkey is None:
            return None
        try:
            handle = await frame.frame_element()
            try:
                n = await parent.evaluate(ID_OF_JS, handle)
            finally:
                await handle.dispose()
        except PlaywrightError:
            return None
        got = self._owner[frame] = f"{pkey}.{n}" if pkey else str(n)
        return got

    async def main_eval(self, expression: str) -> Any:
        """`expression`'s value in the top frame's document, over the page's own CDP session: one hop fewer
        than `frame.evaluate`, and Playwright's helper scripts (its utility script, and its injected script,
        a third of a megabyte compiled in every document where an element handle is made) never enter the
        page. Raises PlaywrightError when the page throws or its document is gone (a navigation)."""
        if self._cdp is None:
            self._cdp = RawCDP(await self.page.context.new_cdp_session(self.page))
        res = await self._cdp.send("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in res:
            raise PlaywrightError(first_line(str(res["exceptionDetails"].get("exception", {}).get("description")
                                                 or res["exceptionDetails"].get("text"))))
        return res.get("result", {}).get("value")

    async def _main_eval(self, arg: dict) -> Any:
        return await self.main_eval(f"window.__rw ? window.__rw.read({json.dumps(arg)}) : null")

    async def _read_frame(self, frame: Any, clickables: bool) -> dict | None:
        last = self._last.get(frame)
        main = frame is self.page.main_frame
        try:
            arg = {"clickables": clickables, "since": last[0] if last else None}
            res = await (self._main_eval(arg) if main else frame.evaluate(READ_JS, arg))
            if res is None:  # a document that came up without the init script
                res = await frame.evaluate(INSTALL_READ_JS, arg)
        except PlaywrightError:
            if main:
                raise
            return None  # a frame that went away mid-read
        if res.get("same") and last is not None:
            res["text"] = last[1]
            if main:
                self.reused += 1
        else:
            self._last[frame] = (res["stamp"], res.get("text", ""))
        return res

    async def _read_apart(self, frame: Any, clickables: bool) -> tuple[str | None, dict | None]:
        owner, res = await asyncio.gather(self._owner_id(frame), self._read_frame(frame, clickables))
        return owner, res

    def changed(self, _frame: Any = None) -> None:
        """The page told us something that shows may have changed (the page script's binding)."""
        self._dirty = True

    async def read(self, *, max_chars: int, clickables: bool = True) -> tuple[str, bool, int]:
        """(tree text, truncated, line count) of the whole page."""
        key = (max_chars, clickables, len(self.page.frames))
        if not self._dirty and self._final is not None and self._final[0] == key and self._final[2]:
            self.reused += 1  # no frame has told of a change since the last read: its answer stands
            self.unasked += 1
            return self._final[1]
        # cleared before asking: a change told from here on, before or after the page answers, reads again
        self._dirty = False
        try:
            return await self._read(key, max_chars, clickables)
        except BaseException:  # a page that did not answer (or a read cut short) is asked again next time
            self._dirty = True
            raise

    async def _read(self, key: tuple, max_chars: int, clickables: bool) -> tuple[str, bool, int]:
        main = self.page.main_frame
        frames = [f for f in self.page.frames if f is not main and not f.is_detached()]
        await self._give_keys(frames)
        apart = [f for f in frames if not _same_process_read(f)]
        results = await asyncio.gather(self._read_frame(main, clickables),
                                       *(self._read_apart(f, clickables) for f in apart))
        top, texts = results[0], {}
        self.title, self.url = top.get("title") or "", top.get("url") or ""
        pushed = bool(top.get("push")) and all(res is not None and res.get("push") for _, res in results[1:])
        unchanged = bool(top.get("same")) and all(res is not None and res.get("same") for _, res in results[1:])
        if unchanged and self._final is not None and self._final[0] == key:
            self._final = (key, self._final[1], pushed)
            return self._final[1]
        for owner, res in results[1:]:
            if owner is not None and res is not None:
                texts[owner] = res["text"]
        lines = await self._stitch(top["text"], texts, frames, clickables)
        out = _cut(lines, max_chars)
        self._final = (key, out, pushed and len(self.page.frames) == 1 + len(frames))
        return out

    async def _stitch(self, text: str, texts: dict[str, str], frames: list[Any], clickables: bool) -> list[str]:
        """Put each frame read apart under its iframe's line; a placeholder no read answered (a frame
        judged same-origin that was not, or one that arrived meanwhile) gets its frame read now."""
        out: list[str] = []
        stack = [iter(text.split("\n"))]
        tried = False
        while stack:
            line = next(stack[-1], None)
            if line is None:
                stack.pop()
                continue
            if not line.startswith(_PLACEHOLDER):
                if line:
                    out.append(line)
                continue
            owner = line[1:]
            if owner not in texts and not tried:
                tried = True
                more = [f for f in frames if f not in self._owner or self._owner[f] not in texts]
                got = await asyncio.gather(*(self._read_apart(f, clickables) for f in more))
                for o, res in got:
                    if o is not None and res is not None:
                        texts.setdefault(o, res["text"])
            sub = texts.pop(owner, None)  # each frame once, even if a page repeats an id
            if sub is not None and len(stack) < 8:
                stack.append(iter(sub.split("\n")))
        return out


def _cut(lines: list[str], max_chars: int) -> tuple[str, bool, int]:
    size, kept = 0, 0
    for line in lines:
        if size + len(line) + 1 > max_chars:
            break
        size += len(line) + 1
        kept += 1
    if kept == len(lines):
        return "\n".join(lines), False, len(lines)
    out = lines[:kept] + [TRUNCATION_MARKER.format(limit=max_chars, n=len(lines) - kept)]
    return "\n".join(out), True, len(out)
