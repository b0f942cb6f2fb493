"""Per-step costs of a collect, measured from its records: what `rollwright plan` multiplies out.

    costs = measure(trajectories, browser_cpu_s=..., wall_s=...)   # -> StepCosts
    save(costs, path); load(path)                                  # the JSON `rollwright bench costs` writes

From the records: steps per trajectory, and for every step the prompt the teacher would be sent
(policies.teacher_prompt, the whole tree, no budget cut) split into its shared part (the system
prompt: rules and demonstrations, the same on every step, so vLLM's prefix cache computes it once
per server) and the part that changes; the reply it would write (reasoning, the closing phrase,
the action); the llm judge's prompt on that step's page (judge.llm_judge). Tokens are counted by
`count` (default: characters / 4, `token_estimate` says which). The browser's CPU seconds come from
outside the records (the process that ran the episodes, with its Chromium).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from statistics import mean
from typing import Any

from pydantic import BaseModel, Field

DEFAULTS = Path(__file__).with_name("costs.json")


class StepCosts(BaseModel):
    """What one step costs; every field per step unless it says otherwise."""

    steps_per_trajectory: float = Field(description="steps (teacher calls) per trajectory")
    prompt_tokens: float = Field(description="teacher prompt, all of it")
    cached_prompt_tokens: float = Field(description="of which the shared system prompt (prefix-cached per server)")
    completion_tokens: float = Field(description="teacher reply: reasoning and action")
    judge_prompt_tokens: float = Field(description="one llm judge's prompt on the step's page")
    judge_cached_prompt_tokens: float = Field(0.0, description="of which the judge's rules (prefix-cached)")
    judge_completion_tokens: float = Field(description="one llm judge's reply (reasoning and JSON verdict)")
    browser_cpu_s: float = Field(description="CPU seconds of Chromium, its driver and the episode loop")
    browser_wall_s: float = Field(description="wall seconds of a step outside the LLM (act, settle, observe)")
    browser_mib_per_episode: float = Field(31.5, description="memory per concurrent episode (bench/RESULTS.md)")
    token_estimate: str = Field("chars/4", description="how tokens were counted")
    source: str = Field("", description="the run these were measured on")


def chars4(text: str) -> int:
    """Tokens estimated as characters / 4 (English text and tree lines; a tokenizer differs by ~20%)."""
    return max(1, len(text) // 4)


def _teacher(traj: Any, t: int) -> tuple[str, str, str]:
    from policies.base import tab_lines
    from policies.teacher_prompt import reply_text, teacher_messages

    steps = traj.steps
    s = steps[t]
    shown = [p.action + (f"  (failed: {' '.join(p.action_error.split())[:200]})" if p.action_error else "")
             for p in steps[:t] if p.action]
    system, user = teacher_messages(traj.task.intent, s.url, tab_lines(s), s.axtree, shown,
                                    [p.reasoning for p in steps[:t] if p.action])
    return system["content"], user["content"], reply_text(s.reasoning, s.action)


def _judge(traj: Any, t: int) -> str:
    from judge.base import TREE_URL
    from judge.llm_judge import judge_messages

    return "\n".join(m["content"] for m in judge_messages(traj.task, traj.steps[t], traj.steps[:t], TREE_URL))


def _judge_system() -> str:
    from judge.llm_judge import JUDGE_SYSTEM

    return JUDGE_SYSTEM


def judge_reply_tokens(n_constraints: float) -> float:
    """An llm judge's reply: a few sentences of reasoning (~80 tokens) and one JSON entry of ~30 tokens per
    constraint. An estimate from the prompt's format, not a measurement: override it with your model's."""
    return 80 + 30 * n_constraints


def measure(trajectories: list[Any], *, browser_cpu_s: float, wall_s: float, llm_s: float = 0.0,
            count: Callable[[str], int] = chars4, token_estimate: str = "chars/4", source: str = "") -> StepCosts:
    """StepCosts of these trajectories. `browser_cpu_s`: CPU seconds the browser side used for all of them;
    `wall_s`: the summed wall time of their steps; `llm_s`: of which in the policy (0 for the scripted one)."""
    calls = [(tr, t) for tr in trajectories for t, s in enumerate(tr.steps) if s.action]
    if not calls:
        raise ValueError("no step with an action in these trajectories")
    prompts, cached, replies, judged = [], [], [], []
    for tr, t in calls:
        system, user, reply = _teacher(tr, t)
        cached.append(count(system))
        prompts.append(count(system) + count(user))
        replies.append(count(reply))
        judged.append(count(_judge(tr, t)))
    n = len(calls)
    return StepCosts(steps_per_trajectory=n / len(trajectories), prompt_tokens=mean(prompts),
                     cached_prompt_tokens=mean(cached), completion_tokens=mean(replies),
                     judge_prompt_tokens=mean(judged), judge_cached_prompt_tokens=count(_judge_system()),
                     judge_completion_tokens=judge_reply_tokens(mean(len(tr.task.constraints) for tr, _ in calls)),
                     browser_cpu_s=browser_cpu_s / n, browser_wall_s=max(0.0, wall_s - llm_s) / n,
                     token_estimate=token_estimate, source=source)


def save(costs: StepCosts, path: Path = DEFAULTS) -> None:
    path.write_text(json.dumps(costs.model_dump(), indent=2) + "\n")


def load(path: Path | None = None) -> StepCosts:
    return StepCosts.model_validate_json((path or DEFAULTS).read_text())
