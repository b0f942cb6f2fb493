"""SR and CSR (macro-averaged over trajectories), their breakdowns, and judge accuracy against the oracle.

A trajectory's CSR is the CSR of its final observation (the last step's
verdict); SR is 1 when that CSR is 1. Both are averaged over trajectories,
overall and per site, per difficulty, per constraint name (the share of
trajectories whose final page met that constraint). A trajectory whose
final verdict is unjudged is counted apart, never as a 0.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Sequence
from typing import Any

from judge.values import kind_of
from rollwright.schema import Trajectory, Verdict


def mean(xs: Sequence[float]) -> float | None:
    return sum(xs) / len(xs) if xs else None


def final_verdicts(verdicts: Iterable[Verdict]) -> dict[tuple[str, str], Verdict]:
    """{(judge, traj_id): the verdict of the trajectory's last judged-or-not step}"""
    out: dict[tuple[str, str], Verdict] = {}
    for v in verdicts:
        k = (v.judge, v.traj_id)
        if k not in out or v.t > out[k].t:
            out[k] = v
    return out


def sr_csr(finals: Sequence[Verdict]) -> dict[str, Any]:
    judged = [v for v in finals if v.status == "judged" and v.csr is not None]
    csrs = [v.csr for v in judged]
    return {"n": len(finals), "judged": len(judged), "unjudged": len(finals) - len(judged),
            "sr": mean([1.0 if c >= 1.0 - 1e-9 else 0.0 for c in csrs]), "csr": mean(csrs)}


def summarize(trajs: Iterable[Trajectory], verdicts: Iterable[Verdict]) -> dict[str, Any]:
    """Per judge: SR/CSR overall, by site, by difficulty, by constraint; accuracy vs the oracle when present."""
    meta = {t.traj_id: t for t in trajs}
    verdicts = list(verdicts)
    finals = final_verdicts(verdicts)
    per_judge: dict[str, list[Verdict]] = defaultdict(list)
    for (j, tid), v in finals.items():
        if tid in meta:
            per_judge[j].append(v)
    out: dict[str, Any] = {"trajectories": len(meta), "judges": {}}
    for j, fs in sorted(per_judge.items()):
        res = sr_csr(fs)
        res["steps"] = sum(1 for v in verdicts if v.judge == j)
        res["steps_unjudged"] = sum(1 for v in verdicts if v.judge == j and v.status != "judged")
        for label, key in (("by_site", lambda t: t.task.site), ("by_difficulty", lambda t: t.task.difficulty or "-")):
            groups: dict[str, list[Verdict]] = defaultdict(list)
            for v in fs:
                groups[str(key(meta[v.traj_id]))].append(v)
            res[label] = {g: sr_csr(vs) for g, vs in sorted(groups.items())}
        by_c: dict[str, list[float]] = defaultdict(list)
        for v in fs:
            if v.status == "judged":
                for c in v.constraints:
                    by_c[c.name].append(1.0 if c.matching else 0.0)
        res["by_constraint"] = {n: {"n": len(xs), "success_rate": mean(xs)} for n, xs in sorted(by_c.items())}
        out["judges"][j] = res
    if "oracle" in per_judge:
        oracle = [v for v in verdicts if v.judge == "oracle"]
        out["accuracy_vs_oracle"] = {j: judge_accuracy([v for v in verdicts if v.judge == j], oracle)
                                     for j in sorted(per_judge) if j != "oracle"}
    return out


def _rates(tp: int, fp: int, fn: int, tn: int) -> dict[str, float | None]:
    n = tp + fp + fn + tn
    return {"accuracy": (tp + tn) / n if n else None, "precision": tp / (tp + fp) if tp + fp else None,
            "recall": tp / (tp + fn) if tp + fn else None}


def judge_accuracy(verdicts: Iterable[Verdict], oracle_verdicts: Iterable[Verdict],
                   kinds: dict[str, str] | None = None) -> dict[str, Any]:
    """A judge's per-constraint `matching` against the oracle's, on the steps both judged, by constraint kind.

    Positive class: matched. Per kind (and "all"): n, accuracy, precision, recall, the confusion
    {tp, fp, fn, tn} and `unjudged` (pairs the judge left without a verdict, kept out of the rates)."""
    oracle = {(v.traj_id, v.t): v for v in oracle_verdicts if v.status == "judged"}
    counts: dict[str, dict[str, int]] = defaultdict(lambda: {"tp": 0, "fp": 0, "fn": 0, "tn": 0, "unjudged": 0})
    mistakes: list[dict[str, Any]] = []
    for v in verdicts:
        o = oracle.get((v.traj_id, v.t))
        if o is None:
            continue
        same_order = [c.name for c in v.constraints] == [c.name for c in o.constraints]
        mine = {c.name: c for c in v.constraints}
        for i, oc in enumerate(o.constraints):
            kind = (kinds or {}).get(oc.name) or kind_of(oc.name)
            c = v.constraints[i] if same_order else mine.get(oc.name)
            for key in (kind, "all"):
                box = counts[key]
                if v.status != "judged" or c is None or c.matching is None:
                    box["unjudged"] += 1
                    continue
                cell = ("t" if c.matching == oc.matching else "f") + ("p" if c.matching else "n")
                box[cell] += 1
            if v.status == "judged" and c is not None and c.matching is not None and c.matching != oc.matching \
                    and len(mistakes) < 50:
                mistakes.append({"traj_id": v.traj_id, "t": v.t, "name": oc.name, "oracle": oc.agent_state,
                                 "judge": c.agent_state, "judge_matching": c.matching})
    out: dict[str, Any] = {}
    for kind, b in sorted(counts.items()):
        n = b["tp"] + b["fp"] + b["fn"] + b["tn"]
        out[kind] = {"n": n, **_rates(b["tp"], b["fp"], b["fn"], b["tn"]), "confusion": dict(b)}
    out["mistakes"] = mistakes
    return out
