"""The distilled student: the fine-tuning prompt (policies.student_prompt) on any OpenAI-compatible server.

    student = StudentPolicy(ChatClient(url, model="student"), tokenizer="/path/to/base", tree_budget_tokens=3000)

What the student sees is exactly what train/ built its examples from: task,
previous actions, URL and the tree cut by the same `fit_tree` with the same
budget and counter. So the default tree budget is student_prompt's (3000),
not one derived from the context; pass the value training used.
"""

from __future__ import annotations

from typing import Any

from policies.base import previous
from policies.chat_policy import ChatPolicy
from policies.student_prompt import student_messages
from rollwright.schema import Step, Task


class StudentPolicy(ChatPolicy):
    kind = "student"

    def __init__(self, llm, *, tree_budget_tokens: int | None = 3000, **kwargs: Any):
        super().__init__(llm, tree_budget_tokens=tree_budget_tokens, **kwargs)

    def messages(self, task: Task, observation: Any, history: list[Step], tree_budget: int, **_: Any) -> list[dict]:
        actions, _ = previous(history)
        return student_messages(task.intent, actions, observation.url, observation.axtree or "",
                                tree_budget_tokens=tree_budget, count=self.count)
