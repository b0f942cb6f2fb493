"""How often the element an action names survives the prompt's cut: the ceiling on grounding.

Why measured: a student cannot click what its prompt no longer shows. A probe
with SmolLM2 found the teacher's element cut from 39% of prompts at 640
tokens; the tree budget, and which lines a cut keeps, decide this figure
before any training does. `element_recall` takes (prompt, action) pairs as
curated examples hold them and the fit the student uses.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from policies.student_prompt import TREE_HEADER, PromptFit

_ID = re.compile(r"^(?:click|type|hover)\s*\[([^\]]+)\]")


def acted_id(action: str) -> str | None:
    m = _ID.match(action.strip())
    return m.group(1).strip() if m else None


def shows(prompt: str, element: str) -> bool:
    tree = prompt.split(TREE_HEADER, 1)[-1]
    head = f"[{element}]"
    return any(line.lstrip().startswith(head) for line in tree.splitlines())


@dataclass(frozen=True)
class Recall:
    kept: int
    steps: int  # steps whose action names an element that the uncut prompt shows

    @property
    def rate(self) -> float | None:
        return self.kept / self.steps if self.steps else None


def element_recall(pairs: Iterable[tuple[str, str] | tuple[str, str, str]], fit: PromptFit) -> Recall:
    """Share of (prompt, action) pairs whose acted-on element is still in the prompt after `fit`.

    A triple (prompt, action, tree) counts a step when the page's own tree showed the element, so what
    the prompt's first cut (student_user_text's) dropped counts as lost too."""
    kept = steps = 0
    for prompt, action, *tree in pairs:
        element = acted_id(action)
        if element is None or not shows(TREE_HEADER + (tree[0] if tree else prompt), element):
            continue
        steps += 1
        kept += shows(fit.fit(prompt), element)
    return Recall(kept, steps)
