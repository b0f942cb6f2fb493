"""Curation: judged trajectories -> training examples (METHOD.md, curation of partial trajectories).

For the default `partial` data set: C_max is the highest per-step CSR (from
the agreed verdicts of the chosen judges); the kept prefix ends at the first
step t' reaching it, and its actions 0..t'-1 become examples. The action at
t' is kept only if it is a stop: with CSR(t') = 1 as is; with 0 < CSR(t') < 1
the trajectory is hindsight-relabelled (the task rewritten for the met
constraints, every kept example trained on the new task, the stop's
reasoning rewritten). Any stop elsewhere is dropped. `success` keeps whole
trajectories whose final agreed CSR is 1; `all` keeps every trajectory
whole (the paper's ablations). Steps without a usable action (parse
errors) are never examples. Example ids are deterministic.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from typing import Literal

from judge.agreement import agree as agree_verdicts
from judge.relabel import TemplateRelabeller, template_reasoning, template_task
from judge.values import kind_of
from policies.student_prompt import student_target, student_user_text
from rollwright.schema import Constraint, Example, Step, Trajectory, Verdict

Dataset = Literal["partial", "success", "all"]


@dataclass
class Plan:
    """What curation keeps of one trajectory, before any text is written."""

    steps: list[int] = field(default_factory=list)  # indices into traj.steps
    c_max: float | None = None
    t_prime: int | None = None
    relabel: list[Constraint] | None = None  # the satisfied constraints when the stop is relabelled
    reason: str = ""


def _usable(s: Step) -> bool:
    return bool(s.action.strip()) and not s.parse_error


def _is_stop(s: Step) -> bool:
    return s.action.strip().startswith("stop")


def plan(traj: Trajectory, verdicts: list[Verdict], dataset: Dataset = "partial") -> Plan:
    """Which steps to keep; `verdicts` are one (possibly agreed) verdict per step."""
    idx = list(range(len(traj.steps)))
    if dataset == "all":
        return Plan(steps=[i for i in idx if _usable(traj.steps[i])], reason="all")
    by_t = {v.t: v for v in verdicts}
    if dataset == "success":
        last = by_t.get(traj.steps[-1].t) if traj.steps else None
        if last is None or last.status != "judged" or last.csr is None or last.csr < 1:
            return Plan(reason="not a success")
        return Plan(steps=[i for i in idx if _usable(traj.steps[i])], c_max=1.0, t_prime=traj.steps[-1].t,
                    reason="success")
    scored = [(i, by_t[s.t].csr) for i, s in enumerate(traj.steps)
              if s.t in by_t and by_t[s.t].status == "judged" and by_t[s.t].csr is not None]
    if not scored:
        return Plan(reason="no agreed verdicts")
    c_max = max(c for _, c in scored)
    if c_max <= 0:
        return Plan(c_max=c_max, reason="C_max is 0")
    ip = next(i for i, c in scored if c == c_max)
    keep = [i for i in range(ip) if _usable(traj.steps[i])]
    p = Plan(steps=keep, c_max=c_max, t_prime=traj.steps[ip].t, reason="prefix")
    last = traj.steps[ip]
    if _is_stop(last) and _usable(last):
        p.steps.append(ip)
        if c_max < 1:
            p.relabel = satisfied(traj, by_t[last.t])
            p.reason = "relabelled stop"
        else:
            p.reason = "success"
    return p


def satisfied(traj: Trajectory, v: Verdict) -> list[Constraint]:
    """The task's constraints met in `v` (from the verdict itself when the task carried none: extracted)."""
    met = {c.name for c in v.constraints if c.matching}
    if traj.task.constraints:
        return [c for c in traj.task.constraints if c.name in met]
    return [Constraint(name=c.name, value=c.ground_truth, kind=kind_of(c.name))  # type: ignore[arg-type]
            for c in v.constraints if c.matching]


def example_id(traj_id: str, dataset: str, t: int, task_text: str) -> str:
    key = json.dumps([traj_id, dataset, t, task_text], separators=(",", ":"))
    return hashlib.sha256(key.encode()).hexdigest()[:24]


def build_examples(traj: Trajectory, p: Plan, dataset: Dataset, task_text: str | None = None,
                   stop_reasoning: str | None = None) -> list[Example]:
    text = task_text or traj.task.intent
    out = []
    for i in p.steps:
        s = traj.steps[i]
        prev = [x.action for x in traj.steps[:i] if _usable(x)]
        reasoning = stop_reasoning if (stop_reasoning is not None and _is_stop(s) and i == p.steps[-1]) else s.reasoning
        out.append(Example(
            example_id=example_id(traj.traj_id, dataset, s.t, text), traj_id=traj.traj_id, task=text,
            prefix_len=len(p.steps), t=s.t, relabelled=p.relabel is not None, dataset=dataset,
            prompt=student_user_text(text, prev, s.url, s.axtree), target=student_target(reasoning, s.action)))
    return out


def _combined(verdicts_by_judge: dict[str, list[Verdict]], agree: list[str] | None) -> list[Verdict]:
    return agree_verdicts(verdicts_by_judge, agree or list(verdicts_by_judge))


def curate(traj: Trajectory, verdicts_by_judge: dict[str, list[Verdict]], agree: list[str] | None = None,
           dataset: Dataset = "partial") -> list[Example]:
    """Examples of one trajectory, relabelling stops with the deterministic template."""
    p = plan(traj, _combined(verdicts_by_judge, agree) if dataset != "all" else [], dataset)
    if p.relabel is not None:
        text = template_task(traj.task, p.relabel)
        return build_examples(traj, p, dataset, text, template_reasoning(text))
    return build_examples(traj, p, dataset)


async def curate_async(traj: Trajectory, verdicts_by_judge: dict[str, list[Verdict]], agree: list[str] | None = None,
                       dataset: Dataset = "partial", relabeller=None) -> tuple[list[Example], Plan]:
    """`curate` with any relabeller (`judge.relabel.LLMRelabeller` for the real web); also returns the plan."""
    p = plan(traj, _combined(verdicts_by_judge, agree) if dataset != "all" else [], dataset)
    if p.relabel is not None:
        stop = traj.steps[p.steps[-1]]
        text, why = await (relabeller or TemplateRelabeller()).relabel(traj.task, p.relabel, stop.reasoning)
        return build_examples(traj, p, dataset, text, why), p
    return build_examples(traj, p, dataset), p
