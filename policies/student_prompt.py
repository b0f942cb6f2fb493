"""The fine-tuning prompt (METHOD.md, distillation): task, previous actions, URL, tree.

Exactly these four fields and nothing else, so the student at inference sees
what it saw in training. `train/` builds SFT examples with `student_messages`
and the student policy serves with it; the target is the teacher's
reasoning followed by the action block that `policies` parsers read.
"""

from __future__ import annotations

from policies.budget import Counter, fit_tree

STUDENT_SYSTEM = (
    "You operate a web browser to complete a booking task. You see the task, the actions taken so far, "
    "the current URL and the page's accessibility tree (one element per line: [id] [role] [name] [properties]). "
    "Think briefly about what the page shows and what is still missing, then give exactly one next action. "
    "Actions: click [id], type [id] [text] (add [0] to skip Enter), hover [id], goto [url], go_back, "
    "go_forward, new_tab, tab_focus [index], close_tab, stop [answer]."
)
ACTION_PHRASE = "In summary, the next action I will perform is"
_HEADERS = ("TASK:", "PREVIOUS ACTIONS:", "URL:", "OPEN TABS:", "ACCESSIBILITY TREE:", "REPLY:", "===")


def defuse_headers(tree: str) -> str:
    """Indent page lines that start like one of our section headers, so a page cannot fake a section."""
    if not any(h in tree.upper() for h in _HEADERS):
        return tree
    return "\n".join("  " + ln if ln.lstrip().upper().startswith(_HEADERS) else ln for ln in tree.splitlines())


def student_user_text(task: str, previous_actions: list[str], url: str, tree: str,
                      tree_budget_tokens: int = 3000, count: Counter | None = None) -> str:
    history = "\n".join(f"{i + 1}. {a}" for i, a in enumerate(previous_actions)) or "None"
    return (
        f"TASK: {task}\n\n"
        f"PREVIOUS ACTIONS:\n{history}\n\n"
        f"URL: {url}\n\n"
        f"ACCESSIBILITY TREE:\n{defuse_headers(fit_tree(tree, tree_budget_tokens, count))}"
    )


def student_messages(task: str, previous_actions: list[str], url: str, tree: str,
                     tree_budget_tokens: int = 3000, count: Counter | None = None) -> list[dict[str, str]]:
    return [
        {"role": "system", "content": STUDENT_SYSTEM},
        {"role": "user", "content": student_user_text(task, previous_actions, url, tree, tree_budget_tokens, count)},
    ]


def student_target(reasoning: str, action: str) -> str:
    """What the student learns to write: the reasoning, the phrase, the action in backticks."""
    return f"{reasoning.strip()}\n{ACTION_PHRASE}:\n```{action}```"
