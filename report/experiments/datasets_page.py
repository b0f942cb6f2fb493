"""The data-set ablation's page: one table per split, the learning curve as a table and a plot, caveats.

Why apart from the experiment: datasets.py runs the stages; this turns their
figures into what a person reads, and says plainly what each figure rests on
(tasks behind it, a smaller task count where time forced one).
"""

from __future__ import annotations

import os
from typing import Any

from report.tables import Table, pct

COLUMNS = ["model", "training data", "examples trained on (curated)", "tasks", "SR", "CSR", "ended in error", "element", "operation",
           "step SR", "steps"]


def _errors(errors: dict[str, int] | None) -> str:
    if not errors:
        return "0"
    return ", ".join(f"{k} {v}" for k, v in sorted(errors.items()))


def figures_table(exp: Any, rows: list[dict[str, Any]], split: str) -> Table:
    t = Table(f"{split}: episodes (oracle SR / CSR %) and offline step accuracy (%)", COLUMNS, id=f"ds-{split}")
    for r in rows:
        if r["split"] != split:
            continue
        step = r.get("step") or {}
        rid = r.get("run")
        seen = "-" if r["examples"] is None else (f"{r['examples']} ({r['curated']})" if r.get("curated") else
                                                  str(r["examples"]))
        t.add(r["model"], r["dataset"] or "-", seen, r.get("n", 0),
              exp.cell(pct(r.get("sr")), rid), exp.cell(pct(r.get("csr")), rid), _errors(r.get("errors")),
              pct(step.get("element")), pct(step.get("op")), pct(step.get("step_sr")), step.get("n", "-"))
    t.note = ("Episodes: every task run to its end by the pipeline, scored by the oracle. Step accuracy: the "
              "model's next action on the scripted teacher's own held-out steps, greedy, from the prompt the "
              "served student builds (the teacher's row is 100 by construction).")
    return t


def curve_table(curve: list[dict[str, Any]]) -> Table:
    t = Table("Learning curve: the partial-success student's checkpoints on held-out steps (%)",
              ["optimizer step", "examples seen", "parsed", "element", "operation", "step SR"], id="ds-curve")
    for p in curve:
        t.add(p["step"], p["examples"], pct(p.get("parsed")), pct(p.get("element")), pct(p.get("op")),
              pct(p.get("step_sr")))
    return t


def curve_plot(exp: Any, curve: list[dict[str, Any]], rows: list[dict[str, Any]]) -> list[dict[str, str]]:
    """An SVG of step accuracy against examples seen, the base model's figure at 0."""
    if not curve:
        return []
    from report.plots import _figure, _save

    base = next((r.get("step") or {} for r in rows if r["model"] == "base" and r["split"] == "held-out-tasks"), {})
    xs = [0] + [p["examples"] for p in curve]
    fig = _figure()
    ax = fig.subplots()
    for key, label in (("element", "element"), ("op", "operation"), ("step_sr", "step SR"), ("parsed", "parsed")):
        ys = [base.get(key) or 0.0] + [p.get(key) or 0.0 for p in curve]
        ax.plot(xs, [100 * y for y in ys], marker="o", label=label)
    ax.set_xlabel("training examples seen (partial successes)")
    ax.set_ylabel("% of held-out teacher steps")
    ax.set_ylim(0, 100)
    ax.legend(loc="upper left", fontsize=8)
    d = os.path.join(exp.report_dir, "experiments")
    os.makedirs(d, exist_ok=True)
    return [{"src": _save(fig, d, "datasets-curve.svg"), "alt": "learning curve of the partial-success student"}]


def caveats(rows: list[dict[str, Any]], tiny: bool, train_steps: int, serving: dict[str, Any]) -> list[str]:
    out = [f"Each student: {train_steps} LoRA optimizer steps; prompts cut to {serving['prompt_tokens']} tokens by "
           f"the base's tokenizer, replies capped at {serving['max_new_tokens']} tokens, for training and serving "
           "alike. One task is 100/n SR points; the 'tasks' column gives n for each figure."]
    fewer = [r for r in rows if r.get("tasks_asked") and r.get("n", 0) and r["n"] < r["tasks_asked"]]
    if fewer:
        out.append(f"{len(fewer)} rows ran fewer episodes than asked (an interrupted or failed stage).")
    partial = {r["split"]: r for r in rows if r["dataset"] == "partial"}
    order = {s: [(ds, next((r.get("sr") for r in rows if r["dataset"] == ds and r["split"] == s), None))
                 for ds in ("partial", "all", "success")] for s in partial}
    for s, figs in order.items():
        out.append(f"{s}, as measured: " + ", ".join(f"{ds} SR {pct(sr)}" for ds, sr in figs) + ".")
    if tiny:
        out.append("The base is the tiny random model (no --base-model): its replies do not parse, so 0 is the "
                   "expected figure for every student here.")
    return out
