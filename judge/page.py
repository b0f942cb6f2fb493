"""One observation as the rule judge reads it: the decoded URL and the tree text, parsed lazily.

Why lazy: the rule judge must keep up with thousands of steps a second, so
nothing is parsed that the task's constraints never ask about (a task
without amenities never looks for checked filters). All lookups are a few
compiled regexes over the whole text, not a loop over every line.
"""

from __future__ import annotations

import re
from functools import cached_property
from urllib.parse import parse_qsl, unquote_plus, urlsplit

from judge.places import fold

_LINE = re.compile(r"^\[([^\]]*)\] \[([^\]]*)\] \[(.*?)\](?: \[((?:[\w-]+(?:: [^\]]*)?(?:, )?)+)\])?$")
_STATE_LINE = re.compile(r"^.*(?:checked: true|pressed: true|selected|value: |valuetext: ).*$", re.M)
_BUTTON_LINE = re.compile(r"^\[[^\]]*\] \[button\] .*$", re.M)
_NONCONTENT_ROLES = {"link", "button", "option", "menuitem", "gridcell", "tab", "checkbox", "radio", "switch",
                     "menuitemcheckbox", "menuitemradio", "clickable", "listbox", "combobox", "textbox",
                     "searchbox", "spinbutton", "slider"}


def _key(k: str) -> str:
    return re.sub(r"[^a-z0-9]", "", k.lower())


class Line:
    """One tree line: role, name, props (a dict), and the raw text."""

    __slots__ = ("raw", "role", "name", "props")

    def __init__(self, raw: str):
        self.raw = raw
        m = _LINE.match(raw)
        if m:
            self.role, self.name = m.group(2), m.group(3)
            self.props = dict(_prop(p) for p in m.group(4).split(", ")) if m.group(4) else {}
        else:
            self.role, self.name, self.props = "", raw, {}

    @property
    def value(self) -> str | None:
        return self.props.get("value") or self.props.get("valuetext")

    @property
    def on(self) -> bool:
        return self.props.get("checked") == "true" or self.props.get("pressed") == "true" or "selected" in self.props


def _prop(p: str) -> tuple[str, str]:
    k, _, v = p.partition(": ")
    return k.strip(), v.strip() if v else "true"


class PageView:
    def __init__(self, url: str, tree: str, use_url: bool = True, use_tree: bool = True):
        self.url = url if use_url else ""
        self.tree = tree if use_tree else ""

    # ------------------------------------------------------------ URL
    @cached_property
    def _split(self):
        return urlsplit(self.url)

    @cached_property
    def params(self) -> list[tuple[str, str]]:
        """(folded key, decoded value) pairs of query and fragment; 'leg1=from:NYC,to:LAX' also yields (from, NYC)."""
        out = []
        for part in (self._split.query, self._split.fragment):
            for k, v in parse_qsl(part, keep_blank_values=False):
                out.append((_key(k), v))
                if ":" in v and "," in v or re.fullmatch(r"[\w]+:[^,]+", v or ""):
                    for sub in v.split(","):
                        sk, _, sv = sub.partition(":")
                        if sv:
                            out.append((_key(sk), sv))
        return out

    def param_values(self, keys: frozenset[str] | set[str]) -> list[str]:
        return [v for k, v in self.params if k in keys]

    @cached_property
    def path(self) -> str:
        return unquote_plus(self._split.path)

    @cached_property
    def path_segments(self) -> list[str]:
        return [s for s in self.path.split("/") if s]

    @cached_property
    def url_text(self) -> str:
        """Decoded path and query values, for lookups that need no key."""
        return " ".join([self.path.replace("-", " ").replace("/", " ")] + [v for _, v in self.params])

    @cached_property
    def url_fold(self) -> str:
        return fold(self.url_text)

    # ------------------------------------------------------------ tree
    @cached_property
    def lines(self) -> list[str]:
        return self.tree.splitlines()

    @cached_property
    def state_lines(self) -> list[Line]:
        """Lines of widgets that hold a state: checked, pressed, selected, or a value."""
        return [Line(m.group()) for m in _STATE_LINE.finditer(self.tree)]

    @cached_property
    def on_lines(self) -> list[Line]:
        return [ln for ln in self.state_lines if ln.on]

    @cached_property
    def valued_lines(self) -> list[Line]:
        return [ln for ln in self.state_lines if ln.value]

    @cached_property
    def lower(self) -> str:
        return self.tree.lower()

    @cached_property
    def content_lines(self) -> list[Line]:
        """Lines that state something (headings, text, summaries), not controls one could still pick."""
        out = []
        for raw in self.lines:
            ln = Line(raw)
            if ln.role not in _NONCONTENT_ROLES:
                out.append(ln)
        return out

    @cached_property
    def button_lines(self) -> list[Line]:
        """Buttons often summarise a state ('3 guests, 1 room', 'Feb 8 - Feb 10')."""
        return [Line(m.group()) for m in _BUTTON_LINE.finditer(self.tree)]

    @cached_property
    def content_fold(self) -> str:
        return "\n".join(fold(ln.name) for ln in self.content_lines)
