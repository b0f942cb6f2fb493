"""Fit an accessibility tree into a token budget; the same cut at inference and in training.

Why one function: a student trained on trees cut one way and served trees cut
another sees text it never saw in training. `train/` imports `fit_tree`.

What an agent most needs, in the order kept when something must go:
1. what is in front of it now: dialogs, alerts, focused or expanded elements
   and the options of an open list (a cookie banner, an autocomplete);
2. with a `query` (the task's text): the form's fields, and the elements
   whose text shares a word with the task (the hotel it names, the filter it
   asks for, the search button);
3. every other element it can act on (they carry the ids actions take), headings;
4. with a query: plain text that shares a word with the task;
5. plain text (prices, dates, descriptions), in page order.
Without a query, tiers 2 and 4 are empty and the cut is what it always was.
The query only ranks lines by what a person reads in the task and on the
page; it knows nothing of any site.
Whole lines are kept, in page order; a very long line (a page of text in one
node) is clipped rather than dropped. Where lines were dropped a visible
marker says how many, and cutting an already cut tree again merges its
markers, so the count stays right (train/ re-fits prompts that way).
"""

from __future__ import annotations

import re
from collections.abc import Callable

TRUNCATION_MARKER = "[... {n} lines cut ...]"
CLIP_MARK = " …[clipped]"
_MARKER = re.compile(r"^\[\.\.\. (\d+) lines cut \.\.\.\]$")
_ROLE = re.compile(r"^\s*\[[^\]]+\] \[([A-Za-z]+)\]")
_INTERACTIVE = {"button", "link", "textbox", "searchbox", "combobox", "checkbox", "radio", "option", "menuitem",
                "menuitemcheckbox", "menuitemradio", "tab", "switch", "spinbutton", "slider", "listbox",
                "gridcell", "heading", "select", "treeitem"}
_URGENT_ROLES = {"dialog", "alertdialog", "alert"}
_URGENT_PROPS = re.compile(r"\b(focused|expanded|modal): ?true\b", re.I)

Counter = Callable[[str], int]


def char_counter(chars_per_token: float = 3.5) -> Counter:
    """Token estimate when the model's tokenizer is unknown."""
    return lambda text: int(len(text) / chars_per_token) + 1


def tokenizer_counter(tokenizer) -> Counter:  # a transformers tokenizer
    return lambda text: len(tokenizer(text, add_special_tokens=False)["input_ids"])


def line_tier(line: str) -> int:
    """0: in front of the agent now; 1: actionable or a heading; 2: plain text."""
    m = _ROLE.match(line)
    role = m.group(1) if m else ""
    if role in _URGENT_ROLES or (role and _URGENT_PROPS.search(line)):
        return 0
    return 1 if role in _INTERACTIVE else 2


_FIELDS = {"textbox", "searchbox", "combobox", "spinbutton", "listbox", "select", "slider"}
_WORD = re.compile(r"[^\W_]{3,}|\d+", re.UNICODE)
_STOPWORDS = frozenset("""the and for with from that this than then into onto over under find book look search
show give what which where when who whose are was were has have had its his her their our your you one two any
all each per via not but only also about near more less most least please site page using within between""".split())


def query_words(text: str) -> frozenset[str]:
    """The words of a task worth finding on a page (lower case, no stop words, numbers kept)."""
    return frozenset(w for w in (m.group(0).lower() for m in _WORD.finditer(text or "")) if w not in _STOPWORDS)


# what moves a form or a list on, on any site: a person looks for these whatever the task says
_STEERING = re.compile(r"^\s*\[[^\]]+\] \[(?:button|link)\] \[(?:next|previous|prev|search|continue|apply|done|"
                       r"select|book|reserve|show|see|view|find|update|confirm|go|accept|close|dismiss|no thanks|got it|ok)\b", re.I)


def _name(line: str, m: re.Match | None) -> str:
    """The element's name (its first bracket after the role), without the properties."""
    rest = line[m.end():] if m else line
    end = rest.find("] [")
    return rest[: end if end >= 0 else len(rest)]


def _url_hits(line: str, words: frozenset[str]) -> int:
    at = line.find("url: ")
    return len({w.lower() for w in _WORD.findall(line[at:])} & words) if at >= 0 else 0


def ranked_tier(line: str, words: frozenset[str]) -> float:
    """The five-tier rank of the module docstring: 0 urgent, 1 field, steering control or element whose
    name shares words with the task (two, or all of a short name), 2 other element, 3 task-named text,
    4 other text. With no words, 0, 2 and 4 only."""
    base = line_tier(line)
    if base == 0:
        return 0
    if words:
        m = _ROLE.match(line)
        if base == 1 and m and (m.group(1) in _FIELDS or _STEERING.match(line)):
            return 1
        name = [w.lower() for w in _WORD.findall(_name(line, m))]
        hits = len({w for w in name if w in words})
        if hits >= 3 or (hits and hits == len(set(name))):
            return 1 if base == 1 else 3
        if base == 1 and (hits == 2 or (m and m.group(1) == "link" and _url_hits(line, words) >= 2)):
            return 1.5  # two words, or a link whose target carries the task's words (a listing of its search)
    return 2 if base == 1 else 4


def _clip(line: str, limit: int, count: Counter) -> str:
    """The head of `line` that costs about `limit` tokens, marked as clipped."""
    lo, hi = 0, len(line)
    while lo < hi:  # the longest prefix that fits
        mid = (lo + hi + 1) // 2
        if count(line[:mid] + CLIP_MARK) <= limit:
            lo = mid
        else:
            hi = mid - 1
    return line[:lo] + CLIP_MARK


def fit_tree(tree: str, budget_tokens: int, count: Counter | None = None, query: str | None = None) -> str:
    """Return `tree` unchanged if it fits, else a cut of it that fits `budget_tokens` (`query`: the task's
    text, which ranks the lines that share its words first; see the module docstring)."""
    count = count or char_counter()
    if count(tree) <= budget_tokens:
        return tree
    words = query_words(query) if query else frozenset()
    # items: tree lines, and the marker lines of an earlier cut as fixed gaps (weight = lines they stand for)
    items: list[str] = []
    weight: list[int] = []
    for line in tree.splitlines():
        m = _MARKER.match(line.strip())
        items.append("" if m else line)
        weight.append(-int(m.group(1)) if m else 1)  # negative: an earlier cut's gap, never kept
    long_line = max(64, budget_tokens // 8)
    items = [_clip(ln, long_line, count) if w > 0 and line_tier(ln) and count(ln) > long_line else ln
             for ln, w in zip(items, weight)]
    costs = [count(ln) + 1 if w > 0 else 0 for ln, w in zip(items, weight)]
    tiers = [ranked_tier(ln, words) if w > 0 else 9 for ln, w in zip(items, weight)]
    marker = count(TRUNCATION_MARKER.format(n=sum(abs(w) for w in weight))) + 1
    room = budget_tokens
    text = TRUNCATION_MARKER.format(n=sum(abs(w) for w in weight))
    for _ in range(6):  # joins may tokenize a little differently from lines alone: shrink until it fits
        keep = _select(costs, tiers, marker, room)
        text = _render(items, weight, keep)
        over = count(text) - budget_tokens
        if over <= 0:
            return text
        room -= over + 4
    return text


def _select(costs: list[int], tiers: list[int], marker: int, room: int) -> list[bool]:
    """Greedy by tier, then page order; a line's price includes the marker it adds or saves."""
    n = len(costs)
    keep = [False] * n
    room -= marker  # all cut: one gap
    for tier in (0, 1, 1.5, 2, 3, 4, 1, 1.5, 2, 3, 4):  # the second rounds fill gaps that keeping a line now closes for free
        for i in range(n):
            if keep[i] or tiers[i] != tier:
                continue
            left = i > 0 and not keep[i - 1]
            right = i < n - 1 and not keep[i + 1]
            price = costs[i] + marker * ((left and right) - (not left and not right))
            if price <= room:
                keep[i] = True
                room -= price
    return keep


def _render(items: list[str], weight: list[int], keep: list[bool]) -> str:
    out: list[str] = []
    dropped = 0
    for line, w, kept in zip(items, weight, keep):
        if not kept:
            dropped += abs(w)
            continue
        if dropped:
            out.append(TRUNCATION_MARKER.format(n=dropped))
            dropped = 0
        out.append(line)
    if dropped:
        out.append(TRUNCATION_MARKER.format(n=dropped))
    return "\n".join(out)
