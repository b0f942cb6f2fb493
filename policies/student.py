"""The distilled student: the fine-tuning prompt (policies.student_prompt) on any OpenAI-compatible server.

    student = StudentPolicy(ChatClient(url, model="student"), tokenizer="smollm2-135m", prompt_tokens=896,
                            max_tokens=72, stop=["```\\n", "``` "])

What the student sees is exactly what train/ built its examples from: task,
previous actions, URL and the tree, first cut as the curator cut it (the
example's own prompt), then fit to `prompt_tokens` by `PromptFit`, the same
object the training encoder uses, counted by the base model's tokenizer on
the chat-template text. `rollwright train` writes the prompt_tokens and the
reply budget it used beside the adapter (rollwright-student.json) and eval
passes them here, so the served prompt is the trained one, string for string.

Without `prompt_tokens` the budget comes from the model: its context, less
the reply and a margin, counted with its tokenizer when one is given and by
characters otherwise. A `tree_budget_tokens` given instead keeps the older
contract: the tree alone cut to that many tokens, the rest as it comes. When
the server still says the context is exceeded (characters undercount a
byte-level tokenizer), the one retry ChatPolicy makes fits half the budget.
"""

from __future__ import annotations

from typing import Any

from policies.base import previous
from policies.chat_policy import ChatPolicy
from policies.student_prompt import PromptFit, chat_messages, student_messages, student_user_text
from rollwright.schema import Step, Task


class StudentPolicy(ChatPolicy):
    kind = "student"

    def __init__(self, llm, *, prompt_tokens: int | None = None, tree_budget_tokens: int | None = None,
                 **kwargs: Any):
        super().__init__(llm, **kwargs)
        self.tree_only = prompt_tokens is None and tree_budget_tokens is not None
        if prompt_tokens is None:
            prompt_tokens = self.context_tokens - self.max_tokens - (32 + self.context_tokens // 50)
        self.prompt_tokens = prompt_tokens
        self.fit = self._fit(prompt_tokens)
        self.tree_budget_tokens = tree_budget_tokens if self.tree_only else prompt_tokens  # plan() asks no budget

    def _fit(self, prompt_tokens: int) -> PromptFit:
        return (PromptFit.for_tokenizer(self.tokenizer, prompt_tokens) if self.tokenizer is not None
                else PromptFit.by_chars(prompt_tokens))

    def messages(self, task: Task, observation: Any, history: list[Step], tree_budget: int, **_: Any) -> list[dict]:
        actions, _ = previous(history)
        if self.tree_only:
            return student_messages(task.intent, actions, observation.url, observation.axtree or "",
                                    tree_budget_tokens=tree_budget, count=self.count)
        user = student_user_text(task.intent, actions, observation.url, observation.axtree or "")
        fit = self.fit if tree_budget >= self.prompt_tokens else self._fit(tree_budget)  # the context retry
        return chat_messages(fit.fit(user))
