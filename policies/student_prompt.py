"""The fine-tuning prompt (METHOD.md, distillation): task, previous actions, URL, tree.

Exactly these four fields and nothing else, so the student at inference sees
what it saw in training. `train/` builds SFT examples with `student_messages`
and the student policy serves with it; the target is the teacher's
reasoning followed by the action block that `policies` parsers read.

Why the fit lives here too (`PromptFit`): a student trained on prompts cut
one way and served prompts cut another reads text it never saw. Both the
training encoder (train.sft) and the served policy (policies.student) cut a
prompt to the same `prompt_tokens`, counted by the base model's own
tokenizer on the text its chat template renders, with the task's words
ranking the tree lines (policies.budget), so the two strings are equal.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

from policies.budget import Counter, char_counter, fit_tree, tokenizer_counter

STUDENT_SYSTEM = (
    "You operate a web browser to complete a booking task. You see the task, the actions taken so far, "
    "the current URL and the page's accessibility tree (one element per line: [id] [role] [name] [properties]). "
    "Think briefly about what the page shows and what is still missing, then give exactly one next action. "
    "Actions: click [id], type [id] [text] (add [0] to skip Enter), hover [id], goto [url], go_back, "
    "go_forward, new_tab, tab_focus [index], close_tab, stop [answer]."
)
ACTION_PHRASE = "In summary, the next action I will perform is"
TREE_HEADER = "\n\nACCESSIBILITY TREE:\n"
PLAIN_LAYOUT = "{system}\n\n{user}\n\n"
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
        f"ACCESSIBILITY TREE:\n{defuse_headers(fit_tree(tree, tree_budget_tokens, count, query=task))}"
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


def chat_messages(prompt: str, target: str | None = None) -> list[dict[str, str]]:
    """The messages an Example stands for (system, user, and the assistant target when given)."""
    msgs = [{"role": "system", "content": STUDENT_SYSTEM}, {"role": "user", "content": prompt}]
    if target is not None:
        msgs.append({"role": "assistant", "content": target})
    return msgs


def apply_template(tokenizer: Any, msgs: list[dict[str, str]], gen: bool) -> str:
    try:
        return tokenizer.apply_chat_template(msgs, tokenize=False, add_generation_prompt=gen)
    except Exception as e:  # templates that refuse a system role: fold it into the first user turn
        if "system" not in str(e).lower() and "role" not in str(e).lower():
            raise
        merged = [{"role": "user", "content": f"{msgs[0]['content']}\n\n{msgs[1]['content']}"}, *msgs[2:]]
        return tokenizer.apply_chat_template(merged, tokenize=False, add_generation_prompt=gen)


def render_prompt(tokenizer: Any, prompt: str) -> str:
    """The text a server puts before the student's answer (chat template or the plain layout)."""
    if getattr(tokenizer, "chat_template", None):
        return apply_template(tokenizer, chat_messages(prompt), gen=True)
    bos = tokenizer.bos_token or ""
    return bos + PLAIN_LAYOUT.format(system=STUDENT_SYSTEM, user=prompt)


def task_of(user_text: str) -> str:
    """The TASK line of a student prompt (what ranks the tree's lines in a cut)."""
    head = user_text.split("\n\n", 1)[0]
    return head[len("TASK: "):] if head.startswith("TASK: ") else ""


_LONG_URL = re.compile(r"(\burl: )([^,\]\s]{%d})[^,\]\s]+" % 32)


def compact_tree(tree: str) -> str:
    """Long link targets clipped to their first 32 characters: an encoded search state costs a small model
    hundreds of tokens per link and tells it nothing it acts on (it clicks the link's id)."""
    return _LONG_URL.sub(lambda m: m.group(1) + m.group(2) + "…", tree) if "url: " in tree else tree


class PromptFit:
    """Cuts a student prompt's tree until the rendered prompt costs at most `prompt_tokens`.

    The same inputs give the same string wherever it runs: the cut always starts from the prompt's own
    tree (never from an earlier cut of it), and each retry shrinks the budget by a fixed rule."""

    def __init__(self, prompt_tokens: int, count: Counter, render: Callable[[str], str], rank: bool = True):
        self.prompt_tokens, self.count, self.render, self.rank = prompt_tokens, count, render, rank

    @classmethod
    def for_tokenizer(cls, tokenizer: Any, prompt_tokens: int, rank: bool = True) -> PromptFit:
        """`rank=False`: the tree cut in page order, as before the task ranked it (a benchmark's baseline)."""
        return cls(prompt_tokens, tokenizer_counter(tokenizer), lambda user: render_prompt(tokenizer, user), rank)

    @classmethod
    def by_chars(cls, prompt_tokens: int) -> PromptFit:
        """For a server whose tokenizer is unknown: characters stand in for tokens."""
        return cls(prompt_tokens, char_counter(), lambda user: PLAIN_LAYOUT.format(system=STUDENT_SYSTEM, user=user))

    def tokens(self, user_text: str) -> int:
        return self.count(self.render(user_text))

    def fit(self, user_text: str) -> str:
        cut = user_text.find(TREE_HEADER)
        if cut >= 0:
            user_text = user_text[: cut + len(TREE_HEADER)] + compact_tree(user_text[cut + len(TREE_HEADER):])
        over = self.tokens(user_text) - self.prompt_tokens
        if over <= 0 or cut < 0:
            return user_text
        head, tree = user_text[: cut + len(TREE_HEADER)], user_text[cut + len(TREE_HEADER):]
        query = task_of(user_text) if self.rank else None
        budget = self.count(tree) - over - 8
        text = head
        for i in range(8):
            if budget <= 0:
                return head
            text = head + fit_tree(tree, budget, self.count, query=query)
            over = self.tokens(text) - self.prompt_tokens
            if over <= 0:
                return text
            budget -= over + 8 * 2 ** i  # line joins tokenize a little differently from lines alone
        return text
