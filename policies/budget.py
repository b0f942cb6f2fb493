"""Fit an accessibility tree into a token budget; the same cut at inference and in training.

Why one function: a student trained on trees cut one way and served trees cut
another sees text it never saw in training. `train/` imports `fit_tree`.

What an agent most needs, in the order kept when something must go:
1. what is in front of it now: dialogs, alerts, focused or expanded elements
   and the options of an open list (a cookie banner, an autocomplete);
2. every element it can act on (they carry the ids actions take), headings;
3. plain text (prices, dates, descriptions), in page order.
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


def fit_tree(tree: str, budget_tokens: int, count: Counter | None = None) -> str:
    """Return `tree` unchanged if it fits, else a cut of it that fits `budget_tokens`."""
    count = count or char_counter()
    if count(tree) <= budget_tokens:
        return tree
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
    tiers = [line_tier(ln) if w > 0 else 9 for ln, w in zip(items, weight)]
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
    for tier in (0, 1, 2, 1, 2):  # the second rounds fill gaps that keeping a line now closes for free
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
