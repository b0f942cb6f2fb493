"""A run's one-screen summary (the demo, `eval` and `report` print it); the HTML report is report.build.

Why computed from the store (not from summary.json alone): a run may have been
collected in several resumed pieces, judged or curated later; the committed
records are the truth. Trajectories are read shard by shard with their steps
dropped after counting, so a large run does not sit in memory.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from rollwright.store import RunStore


def run_stats(run: str) -> dict[str, Any]:
    store = RunStore(run)
    metas, steps, statuses, curation_errors = [], 0, Counter(), 0
    for t in store.iter_records("trajectories"):
        steps += len(t.steps)
        statuses[t.status] += 1
        curation_errors += int(bool(t.curation_error))
        metas.append(t.model_copy(update={"steps": []}))
    verdicts = list(store.iter_records("verdicts")) if store.shards("verdicts") else []
    judged: dict[str, Any] = {}
    if verdicts:
        from judge.metrics import summarize

        judged = summarize(metas, verdicts)
    ex_trajs, examples, relabelled = set(), 0, 0
    for shard in store.shards("examples"):
        import pyarrow.parquet as pq

        tab = pq.read_table(shard, filesystem=store.fs, columns=["traj_id", "relabelled"])
        ex_trajs.update(tab.column("traj_id").to_pylist())
        examples += tab.num_rows
        relabelled += sum(1 for r in tab.column("relabelled").to_pylist() if r)
    return {"trajectories": len(metas), "steps": steps, "statuses": dict(statuses), "judged": judged,
            "examples": examples, "relabelled": relabelled, "usable_prefixes": len(ex_trajs),
            "curation_errors": curation_errors,
            "summary": store.summary()}


def _accuracy(judged: dict[str, Any]) -> dict[str, float | None]:
    out = {}
    for name, acc in (judged.get("accuracy_vs_oracle") or {}).items():
        out[name] = (acc.get("all") or {}).get("accuracy")
    return out


def format_stats(s: dict[str, Any], title: str = "") -> str:
    lines = [title] if title else []
    st = ", ".join(f"{k} {v}" for k, v in sorted(s["statuses"].items())) or "-"
    lines.append(f"trajectories     {s['trajectories']}  ({st})")
    lines.append(f"steps            {s['steps']}")
    for name, j in (s["judged"].get("judges") or {}).items():
        sr, csr = j.get("sr"), j.get("csr")
        lines.append(f"judge {name:<10} SR {_f(sr)}  CSR {_f(csr)}")
    for name, acc in _accuracy(s["judged"]).items():
        lines.append(f"judge accuracy   {name} vs oracle: {_f(acc)} (per constraint)")
    lines.append(f"usable prefixes  {s['usable_prefixes']} of {s['trajectories']} trajectories")
    lines.append(f"examples         {s['examples']} ({s['relabelled']} hindsight-relabelled)")
    if s.get("curation_errors"):
        lines.append(f"curation errors  {s['curation_errors']} trajectories (see their `curation_error`)")
    return "\n".join(lines)


def site_table(judged: dict[str, Any], judge: str, sites: dict[str, Any] | None = None) -> str:
    """One row per site; with an eval's `sites` section (actors.site_sets.eval_section) naming the train
    sites, a last column says whether the student saw the site in training."""
    by_site = ((judged.get("judges") or {}).get(judge) or {}).get("by_site") or {}
    seen = set((sites or {}).get("seen") or [])
    marked = bool(sites and sites.get("train_sites"))
    rows = [f"{'site':<22} {'n':>4} {'SR':>6} {'CSR':>6}" + ("  in training" if marked else "")]
    for site, r in by_site.items():
        mark = ("  seen" if site in seen else "  unseen") if marked else ""
        rows.append(f"{site:<22} {r.get('n', 0):>4} {_f(r.get('sr')):>6} {_f(r.get('csr')):>6}{mark}")
    return "\n".join(rows)


def _f(x: Any) -> str:
    return "-" if x is None else f"{x:.3f}"
