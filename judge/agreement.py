"""Agreement between judges, per constraint: the noise control of curation.

For each step, a constraint is kept only where every chosen judge gave the
same `matching`; the combined step verdict is usable (status judged, with a
CSR) only when all its constraints agree. A step where any judge is
unjudged, or any constraint disagrees, comes out `unjudged` with the reason,
so curation never builds on a verdict the judges dispute.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from judge.base import csr_of
from rollwright.schema import ConstraintVerdict, Verdict


def index(verdicts: Iterable[Verdict]) -> dict[str, dict[str, dict[int, Verdict]]]:
    """{traj_id: {judge: {t: verdict}}}"""
    out: dict[str, dict[str, dict[int, Verdict]]] = {}
    for v in verdicts:
        out.setdefault(v.traj_id, {}).setdefault(v.judge, {})[v.t] = v
    return out


def agree_step(verdicts: Sequence[Verdict], name: str | None = None) -> Verdict:
    """One combined verdict for one step from k judges' verdicts of it."""
    first = verdicts[0]
    name = name or "+".join(v.judge for v in verdicts)
    bad = [v for v in verdicts if v.status != "judged"]
    if bad:
        return Verdict(traj_id=first.traj_id, judge=name, t=first.t, csr=None, status="unjudged",
                       error=f"{bad[0].judge} did not judge this step: {bad[0].error}")
    by_name = [{c.name: c for c in v.constraints} for v in verdicts]
    out, disputed = [], []
    for c in first.constraints:
        ms = [d.get(c.name).matching if d.get(c.name) else None for d in by_name]
        if all(m is not None for m in ms) and len(set(ms)) == 1:
            out.append(ConstraintVerdict(name=c.name, ground_truth=c.ground_truth, agent_state=c.agent_state,
                                         matching=ms[0]))
        else:
            disputed.append(c.name)
            out.append(ConstraintVerdict(name=c.name, ground_truth=c.ground_truth, agent_state=c.agent_state,
                                         matching=None, flagged="judges disagree: " + ", ".join(
                                             f"{v.judge}={m}" for v, m in zip(verdicts, ms))))
    if disputed:
        return Verdict(traj_id=first.traj_id, judge=name, t=first.t, constraints=out, csr=None, status="unjudged",
                       error="judges disagree on " + ", ".join(disputed))
    return Verdict(traj_id=first.traj_id, judge=name, t=first.t, constraints=out, csr=csr_of(out))


def agree(verdicts_by_judge: dict[str, Sequence[Verdict]], judges: Sequence[str] | None = None) -> list[Verdict]:
    """Combined per-step verdicts of one trajectory from the chosen judges (all given ones by default).

    A step that some chosen judge never judged comes out unjudged."""
    judges = list(judges or verdicts_by_judge)
    steps: dict[int, dict[str, Verdict]] = {}
    for j in judges:
        for v in verdicts_by_judge.get(j, []):
            steps.setdefault(v.t, {})[j] = v
    name = "+".join(judges)
    out = []
    for t in sorted(steps):
        have = steps[t]
        if len(have) < len(judges):
            missing = [j for j in judges if j not in have]
            any_v = next(iter(have.values()))
            out.append(Verdict(traj_id=any_v.traj_id, judge=name, t=t, csr=None, status="unjudged",
                               error=f"no verdict from {', '.join(missing)}"))
            continue
        out.append(agree_step([have[j] for j in judges], name) if len(judges) > 1 else have[judges[0]])
    return out


def agreement_rate(verdicts_by_judge: dict[str, Sequence[Verdict]], judges: Sequence[str]) -> float | None:
    """Share of (step, constraint) pairs on which the chosen judges agree."""
    combined = agree(verdicts_by_judge, judges)
    cons = [c for v in combined for c in v.constraints]
    return sum(1 for c in cons if c.matching is not None) / len(cons) if cons else None
