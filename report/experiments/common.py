"""What every experiment shares: its folder, the runs behind its numbers, and its page.

Why a run id in every cell: a table of figures is only as good as the runs it
came from; each number names its run, and the page links each run's own
report (built here when the run has none).
"""

from __future__ import annotations

import datetime as dt
import json
import os
from dataclasses import dataclass, field
from typing import Any

from report.html import copy_static, render, write
from report.tables import Cell, Table

CPU_CAVEAT = ("Run here on CPU, the teacher is the scripted policy (a hand-written program that knows the offline "
              "sites' forms, not a language model) and the student is a tiny randomly initialised model trained "
              "for a handful of steps on a few dozen examples. Such numbers show that every stage ran end to end "
              "and that the table is filled from real runs; they say nothing about which data set, judge input or "
              "teacher is better. Given real models (--base-model, --teacher, --llm-url) the same command "
              "produces the paper's comparison.")


@dataclass
class RunRef:
    id: str
    path: str
    role: str
    href: str | None = None


@dataclass
class Experiment:
    name: str
    out: str
    runs: list[RunRef] = field(default_factory=list)

    @property
    def report_dir(self) -> str:
        return os.path.join(self.out, "report")

    def run_dir(self, rid: str) -> str:
        return os.path.join(self.out, "runs", rid)

    def add_run(self, rid: str, path: str, role: str, build: bool = True) -> RunRef:
        """Names a run behind the numbers, building its report when it has none (so the id links somewhere)."""
        index = os.path.join(path, "report", "index.html")
        if build and not os.path.exists(index) and os.path.isdir(os.path.join(path, "trajectories")):
            from report.build import build_report

            build_report(path)
        href = os.path.relpath(index, os.path.join(self.report_dir, "experiments")) if os.path.exists(index) else None
        ref = RunRef(rid, os.path.abspath(path), role, href)
        self.runs = [r for r in self.runs if r.id != rid] + [ref]
        return ref

    def cell(self, text: str, rid: str | None) -> Cell:
        """A figure with the run it came from: `29.9 [run eval-partial]`, linked to that run's report."""
        ref = next((r for r in self.runs if r.id == rid), None)
        if ref is None:
            return Cell(text)
        return Cell(f"{text} [{rid}]", href=ref.href)

    def write_page(self, what: str, tables: list[Table], caveats: list[str], figures: dict[str, Any],
                   plots: list[dict[str, str]] | None = None) -> str:
        """`plots`: {src, alt} of SVGs already written under OUT/report/experiments/ (src relative to it)."""
        d = self.report_dir
        copy_static(d)
        json_name = f"{self.name}.json"
        write(os.path.join(self.out, json_name),
              json.dumps({"experiment": self.name, "figures": figures,
                          "runs": [r.__dict__ for r in self.runs]}, indent=2, default=str))
        page = render("experiment.html.j2", title=f"experiment {self.name}", root="../", run_label=self.out,
                      has_viewer=os.path.exists(os.path.join(d, "viewer.html")),
                      name=self.name, what=what, tables=tables, caveats=caveats, runs=self.runs, plots=plots,
                      written=dt.datetime.now().strftime("%Y-%m-%d %H:%M"), json_name=json_name)
        path = os.path.join(d, "experiments", f"{self.name}.html")
        write(path, page)
        _write_index(d, self.out)
        return path


def _write_index(report_dir: str, out: str) -> None:
    """OUT/report/index.html when OUT is no run of its own: a list of the experiments written there."""
    index = os.path.join(report_dir, "index.html")
    if os.path.isdir(os.path.join(out, "trajectories")):
        from report.build import build_report

        build_report(out)  # OUT is itself a run: its report links the experiment pages
        return
    names = sorted(n[:-5] for n in os.listdir(os.path.join(report_dir, "experiments")) if n.endswith(".html"))
    t = Table("Experiments in this folder", ["experiment"], id="experiments")
    for n in names:
        t.add(Cell(n, href=f"experiments/{n}.html"))
    write(index, render("experiment.html.j2", title="experiments", root="", run_label=out, name="index",
                        has_viewer=False, plots=[],
                        what="The experiments written into this folder.", tables=[t], caveats=[CPU_CAVEAT], runs=[],
                        written=dt.datetime.now().strftime("%Y-%m-%d %H:%M"), json_name="*.json"))


@dataclass
class Result:
    text: str
    page: str
    figures: dict[str, Any]


def check_run(run: str) -> str:
    if "://" not in run and not os.path.isdir(os.path.join(run, "trajectories")):
        raise FileNotFoundError(f"no run folder with trajectories at {run}")
    return run
