"""One observation as the rule judge reads it: the decoded URL and the tree text, parsed lazily.

Why lazy and regex-first: the rule judge must keep up with thousands of
steps a second on one core, so nothing is parsed that the constraints never
ask about, and lookups are compiled regexes over the whole text (C speed)
rather than Python loops over every line. Lines are parsed only where a
regex hit lands (a checked box, a field's value).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import lru_cache
from typing import Any
from urllib.parse import unquote, unquote_plus, urlsplit

from judge.query_roles import key_role
from judge.scan import any_word, folded, page_bytes


class cached_property:  # noqa: N801 - named after functools' own, which it replaces here
    """functools.cached_property without its lock (Python 3.11 takes an RLock on every first read, and a page view
    has a dozen of them per judged step): a page view belongs to one judge call, never to two threads."""

    def __init__(self, fn: Callable[[Any], Any]):
        self.fn, self.name, self.__doc__ = fn, fn.__name__, fn.__doc__

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return self
        value = obj.__dict__[self.name] = self.fn(obj)
        return value


_LINE = re.compile(r"^\[([^\]]*)\] \[([^\]]*)\] \[(.*?)\](?: \[((?:[\w-]+(?:: [^\]]*)?(?:, )?)+)\])?$")
_ON_MARKS = ("checked: true", "pressed: true", "selected")
_ED_TRUE = "ed: true"  # the common tail of the first two marks: one pass finds both
_VALUE_MARKS = ("value: ",)
CONTROL_ROLES = ("link", "button", "option", "menuitem", "gridcell", "tab", "checkbox", "radio", "switch",
                 "menuitemcheckbox", "menuitemradio", "clickable", "listbox", "combobox", "textbox", "searchbox",
                 "spinbutton", "slider")
_CONTROL_LINE = re.compile(r"^\[[^\]\n]*\] \[(?:" + "|".join(CONTROL_ROLES) + r")\][^\n]*\n?", re.M)


_KEY_DROP = re.compile(r"[^a-z0-9]")


_LINK = re.compile(r"^\[[^\]]*\] \[link\] \[(.*?)\] \[(?:.*?, )?url: (.*?)(?:, [a-z_-]+: [^\]]*)?\]$")
_SUBPAIRS = re.compile(r"[,;&]")  # 'leg1=from:NYC,to:LAX'
_SUBPAIRS_EQ = re.compile(r"[;&]")  # 'fs=stops=0;price=1000'


def query_pairs(qs: str) -> list[tuple[str, str]]:
    """`urllib.parse.parse_qsl(qs)` for a str query (pairs without a value dropped), without its argument coercion
    and checks: it ran once per judged page and was the judge's largest single cost."""
    out = []
    for part in qs.split("&"):
        name, eq, value = part.partition("=")
        if eq and value:
            name, value = name.replace("+", " "), value.replace("+", " ")
            out.append((unquote(name) if "%" in name else name, unquote(value) if "%" in value else value))
    return out


@lru_cache(maxsize=8192)
def _pair_entries(pair: str) -> tuple[tuple[str, str], ...]:
    """The (folded key, value) entries one 'name=value' of a query gives (`PageView.raw_params`). Remembered:
    a site's URLs repeat most of their pairs from step to step."""
    out = []
    for k, v in query_pairs(pair):
        out.append((key(k), v))
        if ":" in v and not v.startswith(("http:", "https:")):
            for sub in _SUBPAIRS.split(v):
                sk, _, sv = sub.partition(":")
                if sv:
                    out.append((key(sk), sv))
                    if "=" in sv:
                        sk2, _, sv2 = sv.partition("=")
                        out.append((key(sk2), sv2))
        elif "=" in v:  # fs=stops=0 or fs=stops=1;price=1000
            for sub in _SUBPAIRS_EQ.split(v):
                sk, _, sv = sub.partition("=")
                if sv:
                    out.append((key(sk), sv))
    return tuple(out)


@lru_cache(maxsize=4096)
def key(k: str) -> str:
    k = k.lower()
    return k if k.isalnum() else _KEY_DROP.sub("", k)


class Line:
    """One tree line: role, name, props (a dict), and the raw text. Never changed once made: `parse_line` hands
    one object to every page that shows the same line (filters, fields and headers repeat from step to step)."""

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
        p = self.props
        return p.get("checked") == "true" or p.get("pressed") == "true" or "selected" in p


parse_line = lru_cache(maxsize=8192)(Line)


_LINK_STATE = re.compile(r"[\[ ](pressed|current|selected): (\w+)[,\]]")


def _link_state(line: str) -> bool | None:
    """On or off as the link's own state says (`pressed: true`, `current: page`, `selected: false`);
    None when it states none, and only its URL can tell."""
    m = _LINK_STATE.search(line)
    if m is None:
        return None
    return m.group(2) not in ("false", "mixed") if m.group(1) != "pressed" else m.group(2) == "true"


def _prop(p: str) -> tuple[str, str]:
    k, _, v = p.partition(": ")
    return k.strip(), v.strip() if v else "true"


def line_at(text: str, pos: int) -> tuple[int, int]:
    """(start, end) of the line holding position `pos`."""
    s = text.rfind("\n", 0, pos) + 1
    e = text.find("\n", pos)
    return s, (len(text) if e < 0 else e)


_UNSAFE = ("\t", "\r", "\n", "[", "]")  # what urlsplit strips or checks: such URLs take its own road


def split_url(url: str) -> tuple[str, str, str]:
    """(path, query, fragment) as `urllib.parse.urlsplit` gives them. An http(s) URL of plain ASCII is cut
    by hand (urlsplit's cleaning and checks change nothing there, and it ran once per judged page)."""
    if url.startswith(("http://", "https://")) and url.isascii() and not any(c in url for c in _UNSAFE):
        rest = url[url.index("//") + 2:]
        cut = len(rest)
        for c in "/?#":
            i = rest.find(c)
            if 0 <= i < cut:
                cut = i
        rest = rest[cut:]
        rest, _, fragment = rest.partition("#")
        path, _, query = rest.partition("?")
        return path, query, fragment
    u = urlsplit(url)
    return u.path, u.query, u.fragment


class PageView:
    def __init__(self, url: str, tree: str, use_url: bool = True, use_tree: bool = True):
        self.url = url if use_url else ""
        self.tree = tree if use_tree else ""

    # ------------------------------------------------------------ URL
    @cached_property
    def _split(self) -> tuple[str, str, str]:
        return split_url(self.url)

    @cached_property
    def params(self) -> list[tuple[str, str]]:
        """Query pairs as the URL spells them (an opaque token stays opaque: the page says what it holds)."""
        return self.raw_params

    @cached_property
    def raw_params(self) -> list[tuple[str, str]]:
        """(folded key, value) of query and fragment; 'leg1=from:NYC,to:LAX' also yields (from, NYC)."""
        out: list[tuple[str, str]] = []
        for part in self._split[1:]:
            if part:
                for pair in part.split("&"):
                    out += _pair_entries(pair)
        return out

    @cached_property
    def state_pairs(self) -> frozenset[tuple[str, str]]:
        return frozenset(self.params)

    def active_links(self, name_rx: re.Pattern) -> list[str]:
        """Names (lower case) of links matching `name_rx` that show an applied filter.

        A link that states its state (aria-pressed on a chip, aria-current on the chosen option) is
        taken at its word. Many link-style filters state none; then the sign of an active one is that
        its URL is the current search minus something (a toggle that removes it) or the current search
        itself (the chosen option of a single-choice group such as stops)."""
        t = self.tree
        if not self.has_urls:
            return []
        out = []
        i = t.find("] [link] [")
        while i >= 0:
            e = t.find("\n", i)
            e = len(t) if e < 0 else e
            j = i + 10
            name = t[j:t.find("]", j, e)]
            line_start = t.rfind("\n", 0, i) + 1
            i = t.find("] [link] [", e)
            if not name_rx.search(name.lower()) or t.find("url: ", j, e) < 0:
                continue
            line = t[line_start:e]
            state = _link_state(t[j + len(name):e])  # the properties after the name, never the name itself
            if state is not None:  # the page says whether it is on (aria-pressed, aria-current): believe it
                if state:
                    out.append(name.lower())
                continue
            m = _LINK.match(line)
            if not m:
                continue
            target = urlsplit(m.group(2))
            if target.path and unquote_plus(target.path) != self.path:
                continue
            pairs = frozenset((key(k), v) for k, v in query_pairs(target.query))
            if pairs <= self.state_pairs:  # removes state (a toggle), or is the current choice of a single-choice group
                out.append(m.group(1).lower())
        return out

    @cached_property
    def has_urls(self) -> bool:
        return "url: " in self.tree

    def param_values(self, keys: frozenset[str] | set[str]) -> list[str]:
        return [v for k, v in self.params if k in keys]

    @cached_property
    def _by_role(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for k, v in self.params:
            r = key_role(k)
            if r is not None:
                out.setdefault(r, []).append(v)
        return out

    def role_values(self, role: str) -> list[str]:
        """Values of the query keys whose words name `role` (`judge.query_roles`), in URL order."""
        return self._by_role.get(role, [])

    @cached_property
    def path(self) -> str:
        return unquote_plus(self._split[0])

    @cached_property
    def path_segments(self) -> list[str]:
        return [s for s in self.path.split("/") if s]

    # ------------------------------------------------------------ tree
    @cached_property
    def lines(self) -> list[str]:
        return self.tree.splitlines()

    def _lines_marked(self, marks: tuple[str, ...], starts: set[int] | None = None) -> list[Line]:
        t = self.tree  # webenv writes properties in lower case: no need to lower the page
        starts = set() if starts is None else starts
        for mark in marks:
            i = t.find(mark)
            while i >= 0:
                starts.add(t.rfind("\n", 0, i) + 1)
                i = t.find(mark, i + len(mark))
        out = []
        for s in sorted(starts):
            e = t.find("\n", s)
            out.append(parse_line(t[s:] if e < 0 else t[s:e]))
        return out

    @cached_property
    def on_lines(self) -> list[Line]:
        """Checked, pressed or selected widgets (found by str.find: fast). 'checked: true' and 'pressed: true'
        share one pass: each hit of their common tail is kept where one of them ends there."""
        t, starts = self.tree, set()
        i = t.find(_ED_TRUE)
        while i >= 0:
            if i >= 5 and (t.startswith("checked: true", i - 5) or t.startswith("pressed: true", i - 5)):
                starts.add(t.rfind("\n", 0, i) + 1)
            i = t.find(_ED_TRUE, i + 1)
        return [ln for ln in self._lines_marked(_ON_MARKS[2:], starts) if ln.on]

    @cached_property
    def valued_lines(self) -> list[Line]:
        """Widgets holding a value (a field, a select, a slider)."""
        return [ln for ln in self._lines_marked(_VALUE_MARKS) if ln.value]

    @cached_property
    def lower(self) -> str:
        return self.tree.lower()

    @cached_property
    def _lowered(self) -> tuple[bytes, bool]:
        return page_bytes(self.tree)

    @property
    def lower_bytes(self) -> bytes:
        """The page as bytes, ASCII-lowered (Latin-1 where it can be, else UTF-8: `judge.scan.page_bytes`):
        substring tests on bytes are several times faster than on str once a page holds one non-ASCII character
        (·, ×, €), which real pages always do."""
        return self._lowered[0]

    def has(self, words: tuple[str, ...]) -> bool:
        """Whether any of `words` is on the page, case aside (judge.scan plans the passes)."""
        got = self.__dict__.get("_lowered")
        if got is None:
            return any_word(self.tree, None, words, lambda: self._lowered)
        return any_word(self.tree, got[0], words, latin=got[1])

    def count_words(self, words: tuple[str, ...]) -> int:
        """How many of `words` are on the page, case aside."""
        low, latin = self._lowered
        return sum(any_word(self.tree, low, (w,), latin=latin) for w in words)

    @cached_property
    def _value_tails(self) -> list[int]:
        t, out = self.tree, []
        i = t.find("value: ")
        while i >= 0:
            out.append(i + 7)
            i = t.find("value: ", i + 7)
        return out

    @cached_property
    def _value_firsts(self) -> frozenset[str]:
        t = self.tree
        return frozenset(t[i] for i in self._value_tails if i < len(t))

    def has_value_text(self, x: str) -> bool:
        """`f"value: {x}" in tree`, from one pass over the page however many `x` are asked about."""
        if x and x[0] not in self._value_firsts:
            return False
        t = self.tree
        return any(t.startswith(x, i) for i in self._value_tails)

    @cached_property
    def head_lower(self) -> str:
        """The first 2,000 characters, lower case: where interstitials and page titles say what they are."""
        return self.tree[:2000].lower()

    @cached_property
    def content(self) -> str:
        """The tree without controls one could still pick (links, buttons, options, fields): what the page states."""
        return _CONTROL_LINE.sub("", self.tree)

    @cached_property
    def button_lines(self) -> list[str]:
        """Button lines: they often summarise a state ('3 guests, 1 room', 'Pool ×'). Found by str.find."""
        t, out = self.tree, []
        i = t.find("] [button] [")
        while i >= 0:
            s = t.rfind("\n", 0, i) + 1
            e = t.find("\n", i)
            e = len(t) if e < 0 else e
            out.append(t[s:e])
            i = t.find("] [button] [", e)
        return out

    @cached_property
    def button_bytes(self) -> bytes:
        """The lowered bytes of every line with a button marker (more, never fewer, than `button_lines`): a word
        missing here is on no button. Split in bytes: several times faster than collecting the lines."""
        parts = self.lower_bytes.split(b"] [button] [")
        return b"\n".join(parts[i - 1].rpartition(b"\n")[2] + b"] [button] [" + parts[i].partition(b"\n")[0]
                          for i in range(1, len(parts)))

    @cached_property
    def buttons(self) -> str:
        return "\n".join(self.button_lines)

    def buttons_with(self, words: tuple[str, ...]) -> list[str]:
        """Button lines (lower case) holding any of `words`."""
        if _k_or_i(words):
            if not self.has(words):  # 'k' and 'i' can come of lowering a non-ASCII letter (K, İ): the whole page
                return []
        elif not any_word(self.tree, self.button_bytes, words, latin=self._lowered[1]):
            return []  # cheap test on the buttons' bytes before any button line is made
        low = self.buttons_lower
        if not any(w in low for w in words):
            return []
        return [b for b in low.split("\n") if any(w in b for w in words)]

    @cached_property
    def content_lower(self) -> str:
        return self.content.lower()

    @cached_property
    def buttons_lower(self) -> str:
        return self.buttons.lower()

    @cached_property
    def path_lower(self) -> str:
        return self.path.lower()


@lru_cache(maxsize=256)
def _k_or_i(words: tuple[str, ...]) -> bool:
    return any(b"k" in folded(w) or b"i" in folded(w) for w in words)
