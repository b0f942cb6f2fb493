"""The few-shot LLM teacher (METHOD.md, trajectory generation), served by any OpenAI-compatible server.

    teacher = LLMTeacher(ServerPool([ChatClient(url, model) for url in urls]), context_tokens=32768)
    decision = await teacher.act(task, observation, history)

It sees the task, URL, open tabs, every previous action (with the error it
caused, if any), the reasoning of the last `max_reasonings` steps, and the
tree cut to what is left of the context. A context too small for all of it
(a small model, a long history) drops demonstrations, then old reasonings,
before the tree goes below MIN_TREE_TOKENS. Demonstrations go as chat turns
before the step (policies.teacher_prompt says why).
"""

from __future__ import annotations

from typing import Any

from policies.base import previous, tab_lines
from policies.chat_policy import ChatPolicy
from policies.teacher_prompt import teacher_messages
from rollwright.schema import Step, Task


def set_request_timeout(llm: Any, timeout_s: float) -> None:
    """Give every client of `llm` (a ChatClient or a ServerPool) a longer HTTP timeout before its first call.

    Why a policy option: the collect builds the teacher's clients itself with ChatClient's 60 s, and on
    a CPU `transformers serve` one teacher step took 56-158 s (issue 22 item 5): every call timed out and
    was sent again, piling work onto the server. policy_options.request_timeout_s reaches it."""
    for client in getattr(llm, "clients", None) or [llm]:
        if hasattr(client, "timeout_s"):
            client.timeout_s = float(timeout_s)


class LLMTeacher(ChatPolicy):
    kind = "llm"

    def __init__(self, llm, *, max_reasonings: int = 3, request_timeout_s: float | None = None, **kwargs: Any):
        super().__init__(llm, **kwargs)
        self.max_reasonings = max_reasonings
        if request_timeout_s is not None:
            set_request_timeout(llm, request_timeout_s)

    def variants(self) -> list[dict[str, Any]]:
        """All three demonstrations first; a context too small for them and a tree drops them one by one."""
        full = [{"n_demos": n, "max_reasonings": self.max_reasonings} for n in (3, 2, 1, 0)]
        return full + [{"n_demos": 0, "max_reasonings": 0}]

    def messages(self, task: Task, observation: Any, history: list[Step], tree_budget: int, *, n_demos: int = 3,
                 max_reasonings: int | None = None) -> list[dict]:
        actions, reasonings = previous(history)
        errors = [s.action_error for s in history if s.action]
        shown = [a + (f"  (failed: {' '.join(e.split())[:200]})" if e else "") for a, e in zip(actions, errors)]
        last = history[-1] if history else None
        reply_error = (last.parse_error or "") if last is not None and not last.action else ""
        return teacher_messages(task.intent, observation.url, tab_lines(observation), observation.axtree or "",
                                shown, reasonings, tree_budget_tokens=tree_budget, n_demos=n_demos,
                                max_reasonings=self.max_reasonings if max_reasonings is None else max_reasonings,
                                count=self.count, turns=True, reply_error=reply_error)
