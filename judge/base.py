"""The judge contract and the helpers every judge shares.

A judge is one `async judge(task, step, history) -> Verdict`: the task (with
its constraints), the step whose observation is judged, and the steps before
it (read only by judges whose inputs include the action history, or that say
in `history_key` what else of it they read). Judges
fill `Verdict.traj_id` with "" ; `judge.scoring` stamps the trajectory's id.

`JudgeInputs` is the paper's input ablation (screenshot only, + URL, +
action history, or the accessibility tree): what a judge may look at.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from judge.errors import BadJudgeConfig
from rollwright.schema import Constraint, ConstraintVerdict, Step, Task, Verdict

INPUT_PARTS = ("tree", "screenshot", "url", "history")


@dataclass(frozen=True)
class JudgeInputs:
    """Which parts of an observation a judge sees. `parse('screenshot+url')`."""

    tree: bool = True
    screenshot: bool = False
    url: bool = True
    history: bool = False

    @classmethod
    def parse(cls, spec: str) -> JudgeInputs:
        parts = {p.strip().lower() for p in spec.replace(",", "+").split("+") if p.strip()}
        bad = parts - set(INPUT_PARTS)
        if bad or not parts & {"tree", "screenshot"} and parts != {"url"}:
            raise BadJudgeConfig(
                f"bad --inputs {spec!r}: use parts of {'+'.join(INPUT_PARTS)}, e.g. tree+url or screenshot+url")
        return cls(**{p: p in parts for p in INPUT_PARTS})

    def spec(self) -> str:
        return "+".join(p for p in INPUT_PARTS if getattr(self, p))


TREE_URL = JudgeInputs()
SCREENSHOT_URL = JudgeInputs(tree=False, screenshot=True, url=True)


@runtime_checkable
class Judge(Protocol):
    """A name, what it sees (`inputs`), an async `judge`, and `history_key`. Subclass it to inherit the
    default `history_key` ("": the verdict depends on the history only as far as `inputs.history` shows it)."""

    name: str
    inputs: JudgeInputs

    async def judge(self, task: Task, step: Step, history: list[Step]) -> Verdict: ...

    def history_key(self, step: Step, history: list[Step]) -> str:
        """What of the earlier steps the verdict depends on beyond `inputs` ("" for nothing): `judge.scoring`
        adds it to the verdict cache's key, so one page reached after different histories is judged apart."""
        return ""


def csr_of(constraints: list[ConstraintVerdict]) -> float | None:
    """(1/n) * sum of matches; a constraint without a verdict counts as unmatched. None when n == 0."""
    if not constraints:
        return None
    return sum(1 for c in constraints if c.matching is True) / len(constraints)


def verdict(judge: str, step: Step, constraints: list[ConstraintVerdict]) -> Verdict:
    csr = csr_of(constraints)
    if csr is None:
        return unjudged(judge, step, "task has no constraints to judge")
    return Verdict(traj_id="", judge=judge, t=step.t, constraints=constraints, csr=csr)


def unjudged(judge: str, step: Step, error: str, constraints: list[Constraint] | None = None) -> Verdict:
    """The verdict of a judge that could not judge: no CSR, the reason recorded, never a silent 0 or 1."""
    cvs = [ConstraintVerdict(name=c.name, ground_truth=c.value, matching=None, flagged="unjudged")
           for c in constraints or []]
    return Verdict(traj_id="", judge=judge, t=step.t, constraints=cvs, csr=None, status="unjudged", error=error)
