"""What the teacher and the student share: ask an LLM for one step, parse the reply into a Decision.

Subclasses only build messages (`messages(task, observation, history, tree_budget)`).
Here: the tree budget from the model's context (counted with its tokenizer
when given, characters otherwise), routing through a ServerPool with the
episode's trajectory id as stickiness key, one retry with half the tree when
the server still says the context is exceeded, and parse errors turned into
data on the Decision.

A reply that did not parse is not asked for again the same way: under greedy
decoding the same prompt on an unchanged page gives the same words, so the
step after a parse error samples (`retry_temperature`, a seed of its own per
step). A real small model's first greedy reply repeated three times cost a
step each and could not help.
"""

from __future__ import annotations

from typing import Any

from policies.base import Decision, current_episode
from policies.budget import Counter, char_counter, tokenizer_counter
from policies.client import ChatClient, ChatResult
from policies.errors import ContextExceeded, ParseError
from policies.parsing import parse_reply
from policies.pool import ServerPool
from rollwright.schema import Step, Task

MIN_TREE_TOKENS = 256


def load_tokenizer(tokenizer: Any = None) -> Any:
    """A tokenizer object from an object, a directory, a fetched model's name (loaded offline), or None."""
    if isinstance(tokenizer, str) or hasattr(tokenizer, "__fspath__"):
        from transformers import AutoTokenizer  # heavy: only when a path is given

        from rollwright.models import resolve_model

        tokenizer = AutoTokenizer.from_pretrained(resolve_model(str(tokenizer)))
        tokenizer.model_max_length = 10**9  # we count long texts on purpose; no "sequence too long" warning
    return tokenizer


def make_counter(tokenizer: Any = None) -> Counter:
    """A token counter from a tokenizer object, a tokenizer directory/name (loaded offline), or None (chars)."""
    tokenizer = load_tokenizer(tokenizer)
    return char_counter() if tokenizer is None else tokenizer_counter(tokenizer)


class ChatPolicy:
    """Base of LLMTeacher and StudentPolicy; not used directly."""

    kind = "llm"

    def __init__(self, llm: ChatClient | ServerPool, *, name: str | None = None, context_tokens: int = 8192,
                 max_tokens: int = 512, temperature: float = 0.0, top_p: float = 1.0, seed: int | None = None,
                 stop: list[str] | None = None, tokenizer: Any = None, tree_budget_tokens: int | None = None,
                 retry_temperature: float = 0.7):
        self.llm = llm
        self.name = name or f"{self.kind}:{llm.model}"
        self.context_tokens, self.max_tokens = context_tokens, max_tokens
        self.sampling: dict[str, Any] = {"temperature": temperature, "top_p": top_p, "max_tokens": max_tokens}
        if stop:
            self.sampling["stop"] = stop
        self.seed = seed
        self.retry_temperature = retry_temperature
        self.tokenizer = load_tokenizer(tokenizer)
        self.count = make_counter(self.tokenizer)
        self.tree_budget_tokens = tree_budget_tokens
        self._system_counts: dict[str, int] = {}

    # ---- subclasses
    def messages(self, task: Task, observation: Any, history: list[Step], tree_budget: int,
                 **variant: Any) -> list[dict]:
        raise NotImplementedError

    def variants(self) -> list[dict[str, Any]]:
        """Prompt variants from the fullest to the leanest, tried in order until the tree gets its minimum."""
        return [{}]

    # ---- shared
    def plan(self, task: Task, observation: Any, history: list[Step]) -> list[tuple[int, dict[str, Any]]]:
        """(tree budget, variant) pairs to try: the first that leaves the tree MIN_TREE_TOKENS, then leaner ones.

        The budget is the context minus the answer, the rest of the prompt and a margin."""
        if self.tree_budget_tokens is not None:
            return [(self.tree_budget_tokens, v) for v in self.variants()[:1]]
        out: list[tuple[int, dict[str, Any]]] = []
        for variant in self.variants():
            bare = self.messages(task, _without_tree(observation), history, 10**9, **variant)
            rest = sum(self._count_message(m) + 8 for m in bare)
            margin = 32 + self.context_tokens // 20
            out.append((self.context_tokens - self.max_tokens - rest - margin, variant))
            if len(out) >= 2 and out[-2][0] >= MIN_TREE_TOKENS:
                break  # the first that fits, and one leaner to fall back on
        first = next((i for i, (b, _) in enumerate(out) if b >= MIN_TREE_TOKENS), len(out) - 1)
        return [(max(MIN_TREE_TOKENS, b), v) for b, v in out[first:]]

    def _count_message(self, message: dict) -> int:
        """Token count of one message; system prompts repeat every step, so theirs are remembered."""
        text = message["content"]
        if message.get("role") != "system":
            return self.count(text)
        if text not in self._system_counts:
            self._system_counts[text] = self.count(text)
        return self._system_counts[text]

    async def act(self, task: Task, observation: Any, history: list[Step]) -> Decision:
        plan = self.plan(task, observation, history)
        budget, variant = plan[0]
        retry = bool(history) and history[-1].parse_error is not None and not history[-1].action
        try:
            result = await self._ask(task, self.messages(task, observation, history, budget, **variant), retry)
        except ContextExceeded:  # our count was off (characters, or another tokenizer): once more, leaner
            if len(plan) == 1 and budget <= MIN_TREE_TOKENS:
                raise
            variant = plan[1][1] if len(plan) > 1 else variant
            result = await self._ask(task, self.messages(task, observation, history, max(64, budget // 2), **variant),
                                     retry)
        tokens = result.prompt_tokens + result.completion_tokens
        try:
            parsed = parse_reply(result.text)
        except ParseError as e:
            return Decision(reasoning=result.text.strip(), action=None, parse_error=str(e), llm_tokens=tokens,
                            latency_ms=result.latency_ms, raw=result.text)
        return Decision(reasoning=parsed.reasoning, action=parsed.action_text, llm_tokens=tokens,
                        latency_ms=result.latency_ms, raw=result.text)

    async def _ask(self, task: Task, messages: list[dict], retry: bool = False) -> ChatResult:
        ctx = current_episode.get()
        sampling = dict(self.sampling)
        if self.seed is not None:
            sampling["seed"] = self.seed
        elif ctx is not None:
            sampling["seed"] = ctx.seed * 1000 + ctx.t
        if retry and sampling["temperature"] < self.retry_temperature:  # the greedy reply did not parse: sample
            sampling["temperature"] = self.retry_temperature
            sampling["top_p"] = min(sampling["top_p"], 0.95)
            sampling["seed"] = sampling.get("seed", 0) + 7919 * (ctx.t + 1 if ctx else 1)
        if isinstance(self.llm, ServerPool):
            return await self.llm.chat(ctx.traj_id if ctx else task.task_id, messages, **sampling)
        return await self.llm.chat(messages, **sampling)


class _Bare:
    """An observation's fields with an empty tree, to measure the rest of the prompt."""

    def __init__(self, obs: Any):
        self._obs = obs
        self.axtree = ""

    def __getattr__(self, name: str) -> Any:
        return getattr(self._obs, name)


def _without_tree(observation: Any) -> Any:
    return _Bare(observation)
