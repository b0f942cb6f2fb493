"""`rollwright report RUN`: the whole static report, written under RUN/report/.

Layout of the folder (everything relative, so it opens from disk or any server):

    index.html            summary, per-judge, per-site/difficulty/constraint tables, confusion, plots; for a
                          run of the student (or a demo holding one in RUN/eval) the student's section
    viewer.html           the trajectory list with filters (our viewer.js, data as inert JSON)
    list/page-NNNN.html   the same list in static pages of 100
    traj/<id>.html        one page per trajectory; traj/<id>/ its screenshots and CSR curve
    plots/*.svg           matplotlib figures
    style.css, viewer.js  our static files (the CSP allows nothing else)

The figures it shows are written to RUN/summary.json under `report`, so a
script reads what a person sees.
"""

from __future__ import annotations

import datetime as dt
import os
import time
from collections import defaultdict
from dataclasses import dataclass
from typing import Any

from report import plots, student, tables
from report.figures import Figures, TrajFigures
from report.html import copy_static, file_name, render, write
from report.load import LightTraj, VerdictSpill, kept_prefixes, light_rows, shard_records
from report.trajectory import write_trajectory
from report.viewer import ListRow, write_lists
from rollwright.schema import Verdict
from rollwright.store import RunStore

DIFFICULTIES = ["easy", "medium", "hard", "-"]


@dataclass
class Report:
    dir: str
    index: str
    viewer: str
    counts: dict[str, Any]
    judged: dict[str, Any]
    wall_s: float
    student: dict[str, Any] | None = None


def _local_out(run: str, out: str | None) -> str:
    if out:
        return os.path.abspath(out)
    if "://" in run:
        return os.path.abspath(f"report-{run.rstrip('/').rsplit('/', 1)[-1]}")
    return os.path.join(os.path.abspath(run), "report")


def experiment_links(out_dir: str) -> list[tuple[str, str]]:
    """Experiment pages already written into this report folder (by `rollwright experiment`)."""
    d = os.path.join(out_dir, "experiments")
    if not os.path.isdir(d):
        return []
    return [(n[: -len(".html")], f"experiments/{n}") for n in sorted(os.listdir(d)) if n.endswith(".html")]


def build_report(run: str, out: str | None = None, usd_per_mtok: float | None = None,
                 pages: bool = True, nested: bool = True) -> Report:
    """Reads RUN shard by shard and writes the report; `pages=False` computes the figures only. A run with no
    student episodes of its own but an eval run inside (the demo's RUN/eval) gets that run's report built
    first and its student section shown, so the demo's one page answers how its student did; `nested=False`
    stops there (one level only)."""
    t0 = time.monotonic()
    if "://" not in run and not os.path.isdir(run):
        raise FileNotFoundError(f"no run folder at {run}")
    store = RunStore(run)
    out_dir = _local_out(run, out)
    label = run.rstrip("/")
    lights = list(light_rows(store))
    kept = kept_prefixes(store)
    figs = Figures()
    by_shard: dict[int, dict[str, LightTraj]] = defaultdict(dict)
    for lt in lights:
        figs.add_light(lt, kept.get(lt.traj_id))
        by_shard[lt.shard][lt.traj_id] = lt
    order = [lt.traj_id for lt in lights]
    pos = {tid: i for i, tid in enumerate(order)}
    per_traj: dict[str, TrajFigures] = {}
    with VerdictSpill(store, {lt.traj_id: lt.shard for lt in lights}) as spill:
        judges = sorted(spill.judges, key=lambda n: (n != "oracle", n))
        for k, trajs, verdicts in shard_records(store, spill):
            tf = figs.add_shard(by_shard.get(k, {}), verdicts)
            if pages:
                mine: dict[str, list[Verdict]] = defaultdict(list)
                for v in verdicts:
                    mine[v.traj_id].append(v)
                for tr in trajs:
                    i = pos[tr.traj_id]
                    write_trajectory(out_dir, tr, mine.get(tr.traj_id, []), tf[tr.traj_id], kept.get(tr.traj_id, {}),
                                     judges, order[i - 1] if i else None, order[i + 1] if i + 1 < len(order) else None,
                                     label)
            per_traj.update({tid: TrajFigures(f.final_csr, f.disagree_steps, {}) for tid, f in tf.items()})
        figs.add_shard({}, spill.verdicts(-1))  # verdicts of trajectories no shard holds: steps and accuracy only
    judged = figs.judged()
    counts = figs.counts()
    summary = store.summary()
    stu = student.figures(lights, {tid: f.final_csr for tid, f in per_traj.items()}, summary,
                          lambda tid: f"traj/{file_name(tid)}.html")
    child = student.eval_child(run, summary) if stu is None and nested else None
    if child:
        sub = build_report(child, usd_per_mtok=usd_per_mtok, pages=pages, nested=False)
        stu = student.moved(sub.student, child, sub.dir, out_dir) if sub.student else None
    if store.shards("verdicts") and "oracle" not in judged.get("judges", {}) and len(judged.get("judges", {})) > 1:
        from judge.crossjudge import agreement

        judged["agreement"] = agreement(store.iter_records("verdicts"))  # no oracle: the judges against each other
    index = os.path.join(out_dir, "index.html")
    viewer = os.path.join(out_dir, "viewer.html")
    if pages:
        rows = [ListRow(lt, per_traj.get(lt.traj_id, TrajFigures({}, [], {})).final_csr,
                        len(per_traj.get(lt.traj_id, TrajFigures({}, [], {})).disagree_steps),
                        _kept_last(kept.get(lt.traj_id, {}))) for lt in lights]
        copy_static(out_dir)
        write_lists(out_dir, rows, judges, label)
        _write_index(out_dir, figs, judged, counts, summary, usd_per_mtok, label, stu)
    wall = time.monotonic() - t0
    store.update_summary("report", {**counts, "judged": judged, "student": stu, "index": index if pages else None,
                                    "written": dt.datetime.now().isoformat(timespec="seconds"),
                                    "wall_s": round(wall, 2)})
    return Report(out_dir, index, viewer, counts, judged, wall, stu)


def report_line(run: str) -> str:
    """Writes RUN/report/ and names it: the demo's last line."""
    rep = build_report(run)
    return f"report           {rep.index} (open it in a browser; trajectories in viewer.html)"


def _trained_on(summary: dict[str, Any]) -> set[str] | None:
    """The sites the run's student trained on, when its summary's `eval` section names them (demo, eval)."""
    names = (summary.get("eval") or {}).get("train_site_names")
    return set(names) if names else None


def _kept_last(kept: dict[str, Any]) -> int:
    main = next((kept[d] for d in ("partial", "success", "all") if d in kept), None)
    return main.last_t if main else -1


def _write_index(out_dir: str, figs: Figures, judged: dict[str, Any], counts: dict[str, Any],
                 summary: dict[str, Any], usd_per_mtok: float | None, label: str,
                 stu: dict[str, Any] | None = None) -> None:
    pdir = os.path.join(out_dir, "plots")
    os.makedirs(pdir, exist_ok=True)
    names = tables.judge_names(judged)
    made = [
        (plots.csr_histogram({n: figs.judges[n].final_csr for n in names}, pdir), "Final CSR per trajectory"),
        (plots.csr_over_steps({n: figs.csr_over_steps(n) for n in names}, pdir), "CSR over steps: mean and quartiles"),
        (plots.steps_per_trajectory(figs.steps_hist, pdir), "Steps per trajectory"),
        (plots.end_reasons(figs.end_reasons, pdir), "End reasons"),
    ]
    page = render(
        "index.html.j2", title="rollwright report", root="", run_label=label, counts=counts,
        written=dt.datetime.now().strftime("%Y-%m-%d %H:%M"),
        summary=tables.summary_table(counts, judged, summary, usd_per_mtok), judges=tables.judges_table(judged),
        plots=made, student=student.tables(stu) if stu else [],
        breakdowns=[tables.breakdown_table(judged, "by_site", "site", trained_on=_trained_on(summary)),
                    tables.breakdown_table(judged, "by_difficulty", "difficulty", DIFFICULTIES),
                    tables.constraint_table(judged)],
        agreement=tables.agreement_table(judged.get("agreement") or {}),
        confusions=tables.confusion_tables(judged),
        mistakes=tables.mistakes_table(judged, lambda tid: f"traj/{file_name(tid)}.html"),
        experiments=experiment_links(out_dir))
    write(os.path.join(out_dir, "index.html"), page)
