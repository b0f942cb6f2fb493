"""Carry out element actions: resolve an id to its element, then click, type or hover.

An id is a number the page script gave the element (with the key of its frame for any frame but the
top one, `2.57`). The frame's `window.__rw.el(n)` hands back the element itself as a Playwright handle.
A pointer action first aims in the page (in view, still, enabled, not covered) and then uses the mouse
at the element's centre; an element that fails the aim goes through Playwright's actionability checks,
and one that fails those too gets the mouse at its centre, as a person would aim at what they see.
Agent mistakes raise ActionError with a message meant for the agent.
"""

from __future__ import annotations

import asyncio
import json
import re
from datetime import datetime
from typing import Any

from playwright.async_api import Error as PlaywrightError

from webenv import actions as A
from webenv.errors import ActionError, first_line
from webenv.frames import PageReader

# the element for an id, and what kind of element it is (the page script's target and describe: see there)
_TARGET_JS = "([n, pick]) => window.__rw ? window.__rw.target(n, pick) : null"
_INFO_JS = "(el, o) => window.__rw.describe(el, o)"
_NOT_TEXT = {"button", "checkbox", "radio", "submit", "reset", "file", "image", "hidden", "color", "range"}
_DATE_TYPES = {"date": "%Y-%m-%d", "datetime-local": "%Y-%m-%dT%H:%M", "month": "%Y-%m", "week": None, "time": "%H:%M"}
_DATE_IN = ("%Y-%m-%d", "%m/%d/%Y", "%d.%m.%Y", "%B %d, %Y", "%b %d, %Y", "%d %B %Y", "%d %b %Y", "%Y/%m/%d",
            "%Y-%m-%dT%H:%M", "%Y-%m-%d %H:%M", "%H:%M", "%I:%M %p", "%Y-%m")
_ID_RE = re.compile(r"^(?:(\d+)\.)?(\d+)$")
# what the page script's describe() needs to tell how an element takes text (the rule is written there, once)
_KINDS = {"notText": sorted(_NOT_TEXT), "dates": sorted(_DATE_TYPES)}


_PENDING: set[asyncio.Future] = set()


def _background(coro: Any) -> None:
    """Send a call whose answer nobody waits for (kept referenced until done)."""
    fut = asyncio.ensure_future(coro)
    _PENDING.add(fut)
    fut.add_done_callback(lambda f: (_PENDING.discard(f), f.cancelled() or f.exception()))


class Target:
    """A resolved element: its Playwright handle (None when resolving already did the action: an option
    chosen) and, for typing, what kind of element it is."""

    def __init__(self, handle: Any, info: dict, frame: Any) -> None:
        self.handle, self.info, self.frame = handle, info, frame

    async def release(self) -> None:
        """Drop the handle without waiting for the browser's answer: nothing depends on it."""
        if self.handle is not None:
            _background(self.handle.dispose())


async def act(reader: PageReader, page: Any, action: A.Click | A.Hover | A.Type, timeout_s: float) -> None:
    """Click, hover or type into the element an id names. In the top frame one call into the page resolves
    the id and aims (and, to type, tells what the element is and focuses it), and the mouse or the keyboard
    does the rest; an element that fails the aim, one in a frame, and a list or a date field go through an
    element handle (`resolve`) and Playwright's own actions."""
    key, n = _parse(action.id)
    if not key and await _in_top(reader, page, action, n):
        return
    target = await resolve(reader, action.id, pick=isinstance(action, A.Click), info=isinstance(action, A.Type))
    try:
        if isinstance(action, A.Click):
            await click(target, page, timeout_s)
        elif isinstance(action, A.Hover):
            await hover(target, page, timeout_s)
        else:
            await type_text(target, page, action.text, action.enter, timeout_s)
    finally:
        await target.release()


async def _in_top(reader: PageReader, page: Any, action: A.Click | A.Hover | A.Type, n: int) -> bool:
    """The action on an element of the top frame without an element handle; False when it needs one."""
    typing = isinstance(action, A.Type)
    opts = {"pick": isinstance(action, A.Click), "info": typing, "focus": typing, **_KINDS}
    try:
        got = await reader.main_eval(f"window.__rw ? window.__rw.point({n}, {json.dumps(opts)}) : null")
    except PlaywrightError:
        raise ActionError(f"element [{action.id}] could not be reached (its frame is navigating or gone)") from None
    if got == "selected":
        return True
    if got == "disabled":
        raise ActionError("the option or its list is disabled")
    if got == "gone":
        raise _no_element(action.id)
    if not isinstance(got, dict):  # a document without the page script: the handle's way says what is wrong
        return False
    if not typing:
        if "x" not in got:
            return False
        x, y = float(got["x"]), float(got["y"])
        await (page.mouse.click(x, y) if isinstance(action, A.Click) else page.mouse.move(x, y))
        return True
    info = got["info"]
    _check_typable(info)
    if info["entry"] != "keys" or "x" not in got:  # a list, a date, or a field the aim could not focus
        return False
    await _keys(page, action.text, action.enter)
    return True


def _parse(ident: str) -> tuple[str, int]:
    m = _ID_RE.match(ident)
    if not m:
        raise ActionError(f"[{ident}] is not an element id of this page")
    return m.group(1) or "", int(m.group(2))


def _no_element(ident: str) -> ActionError:
    return ActionError(f"no element [{ident}] on this page (ids change when the page changes; "
                       f"use an id from the latest observation)")


async def resolve(reader: PageReader, ident: str, *, pick: bool = False, info: bool = False) -> Target:
    """Map an observation id to a live element of the page, or raise ActionError. `pick`: an option of a
    select is chosen on the spot (a click on it); `info`: also read what kind of element it is (typing)."""
    key, n = _parse(ident)
    frame = reader.frame_of(key)
    if frame is None:
        raise ActionError(f"element [{ident}] is not on the page any more (its frame is gone)")
    try:
        handle = await frame.evaluate_handle(_TARGET_JS, [n, pick])
        el = handle.as_element()
        if el is None:
            done = await handle.json_value()
            _background(handle.dispose())
            if done == "selected":
                return Target(None, {"tag": "OPTION"}, frame)
            if done == "disabled":
                raise ActionError("the option or its list is disabled")
            raise _no_element(ident)
        kind = await el.evaluate(_INFO_JS, _KINDS) if info else {}
    except PlaywrightError:
        raise ActionError(f"element [{ident}] could not be reached (its frame is navigating or gone)") from None
    return Target(el, kind, frame)


_AIM_JS = "(el, focus) => window.__rw ? window.__rw.aim(el, focus) : {why: 'no script'}"


async def _aim(target: Target, page: Any, focus: bool = False) -> tuple[float, float] | None:
    """The point to click when nothing is in the way, in page coordinates; None when Playwright's
    actionability waits should decide (covered, moving, disabled, out of view). One round trip for an
    element of the top frame, two in a frame (its box in page coordinates comes from Playwright)."""
    try:
        got = await target.handle.evaluate(_AIM_JS, focus)
    except PlaywrightError:
        return None
    if not isinstance(got, dict) or "x" not in got:
        return None
    if target.frame is page.main_frame:
        return float(got["x"]), float(got["y"])
    try:
        b = await target.handle.bounding_box()
    except PlaywrightError:
        return None
    return (b["x"] + b["width"] / 2, b["y"] + b["height"] / 2) if b else None


async def click(target: Target, page: Any, timeout_s: float) -> None:
    if target.handle is None:
        return  # an option, chosen when it was resolved
    point = await _aim(target, page)
    if point is not None:  # in view, still and not covered: a person's click, without Playwright's waits
        await page.mouse.click(*point)
        return
    await _pointer(target, timeout_s, target.handle.click, page.mouse.click, "not visible or not clickable")


async def hover(target: Target, page: Any, timeout_s: float) -> None:
    point = await _aim(target, page)
    if point is not None:
        await page.mouse.move(*point)
        return
    await _pointer(target, timeout_s, target.handle.hover, page.mouse.move, "not visible")


async def _pointer(target: Target, timeout_s: float, checked: Any, at_centre: Any, why_not: str) -> None:
    """Act through Playwright's actionability checks; an element that fails them (covered, animating) but
    has a box on screen gets the mouse at its centre instead, as a person would aim at what they see."""
    try:
        await checked(timeout=timeout_s * 1000)
        return
    except PlaywrightError as first:
        box = await _box(target)
        if box is None:
            raise ActionError(f"element is {why_not} ({first_line(first)})") from None
    await at_centre(box[0], box[1])


def _check_typable(info: dict) -> None:
    """Refuse what the page script's describe() found refused (its `entry`: the rule is written there)."""
    if info["entry"] == "password":
        raise ActionError("typing into password fields is refused (episodes never use credentials)")
    if info["entry"] == "locked":
        raise ActionError("the element is disabled or read-only")


async def type_text(target: Target, page: Any, text: str, enter: bool, timeout_s: float) -> None:
    info = target.info
    kind, tag, entry = info["type"], info["tag"], info["entry"]
    _check_typable(info)
    if entry == "list":
        await _select(target, text)
        return
    if entry == "date":
        await target.handle.fill(_as_date(text, kind), timeout=timeout_s * 1000)
    elif entry == "keys":
        # focused with its text selected, the first keystroke replaces what the field held
        if await _aim(target, page, focus=True) is None:
            await target.handle.fill("", timeout=timeout_s * 1000)
            await page.keyboard.type(text)
        else:
            await _keys(page, text, False)
    else:
        raise ActionError(f"the element ({tag.lower()}{' ' + kind if kind else ''}) is not editable; "
                          f"type into a textbox, combobox or select")
    if enter:
        await page.keyboard.press("Enter")


async def _keys(page: Any, text: str, enter: bool) -> None:
    """Type into the focused field whose text is selected: the first keystroke replaces it (no text: Delete)."""
    if not text:
        await page.keyboard.press("Delete")
    await page.keyboard.type(text)
    if enter:
        await page.keyboard.press("Enter")


async def _select(target: Target, text: str) -> None:
    options = target.info["options"] or []
    want = " ".join(text.split()).casefold()
    norm = [(" ".join(label.split()).casefold(), value.casefold()) for label, value in options]
    index = next((i for i, (lab, val) in enumerate(norm) if want in (lab, val)), None)
    if index is None:
        hits = [i for i, (lab, _) in enumerate(norm) if lab.startswith(want) or want in lab]
        index = hits[0] if len(hits) == 1 else None
    if index is None:
        shown = ", ".join(label for label, _ in options[:20])
        raise ActionError(f"no option matching {text!r}; options: {shown}")
    await target.handle.select_option(index=index)


def _as_date(text: str, kind: str) -> str:
    out_fmt = _DATE_TYPES.get(kind)
    t = " ".join(text.split())
    if out_fmt is None:
        return t
    for fmt in _DATE_IN:
        try:
            return datetime.strptime(t, fmt).strftime(out_fmt)
        except ValueError:
            continue
    raise ActionError(f"{text!r} is not a {kind} this field accepts (e.g. "
                      f"{datetime(2027, 1, 8, 14, 30).strftime(out_fmt)})")


async def _box(target: Target) -> tuple[float, float] | None:
    try:
        await target.handle.scroll_into_view_if_needed(timeout=1000)
    except PlaywrightError:
        pass  # not scrollable into view (hidden, fixed): its box, if any, still tells where to click
    try:
        b = await target.handle.bounding_box()
    except PlaywrightError:
        return None
    if not b or b["width"] <= 0 or b["height"] <= 0:
        return None
    return b["x"] + b["width"] / 2, b["y"] + b["height"] / 2
