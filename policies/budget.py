"""Fit an accessibility tree into a token budget; the same cut at inference and in training.

Why one function: a student trained on trees cut one way and served trees cut
another sees text it never saw in training. `train/` imports `fit_tree`.
The cut keeps whole lines, prefers interactive lines (they carry the ids an
action needs) over plain text when something must go, keeps page order, and
leaves a visible marker where lines were dropped.
"""

from __future__ import annotations

import re
from collections.abc import Callable

TRUNCATION_MARKER = "[... {n} lines cut to fit the context budget ...]"
_INTERACTIVE = re.compile(
    r"^\[[^\]]+\] \[(button|link|textbox|searchbox|combobox|checkbox|radio|option|menuitem|tab|switch|"
    r"spinbutton|slider|listbox|gridcell|heading)\]"
)

Counter = Callable[[str], int]


def char_counter(chars_per_token: float = 3.5) -> Counter:
    """Token estimate when the model's tokenizer is unknown."""
    return lambda text: int(len(text) / chars_per_token) + 1


def tokenizer_counter(tokenizer) -> Counter:  # a transformers tokenizer
    return lambda text: len(tokenizer(text, add_special_tokens=False)["input_ids"])


def fit_tree(tree: str, budget_tokens: int, count: Counter | None = None) -> str:
    """Return `tree` unchanged if it fits, else a cut of it that fits `budget_tokens`."""
    count = count or char_counter()
    if count(tree) <= budget_tokens:
        return tree
    lines = tree.splitlines()
    costs = [count(line) + 1 for line in lines]
    marker_cost = count(TRUNCATION_MARKER.format(n=len(lines))) + 1
    room = budget_tokens - marker_cost
    keep = [False] * len(lines)
    # interactive lines first, in page order, then text lines, in page order
    for wanted in (True, False):
        for i, line in enumerate(lines):
            if keep[i] or bool(_INTERACTIVE.match(line)) != wanted:
                continue
            if costs[i] <= room:
                keep[i] = True
                room -= costs[i]
    out: list[str] = []
    dropped = 0
    for i, line in enumerate(lines):
        if keep[i]:
            if dropped:
                out.append(TRUNCATION_MARKER.format(n=dropped))
                dropped = 0
            out.append(line)
        else:
            dropped += 1
    if dropped:
        out.append(TRUNCATION_MARKER.format(n=dropped))
    text = "\n".join(out)
    # several markers may overshoot slightly; drop trailing kept lines until it fits
    while count(text) > budget_tokens and len(out) > 1:
        out.pop(-2 if out[-1].startswith("[...") else -1)
        text = "\n".join(out)
    return text
