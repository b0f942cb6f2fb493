"""Report benchmark: `rollwright report` on a 10,000-trajectory run, its memory against a run a tenth the
size (the report reads shard by shard, so memory must not grow with the run), and how fast its pages
open in headless Chromium from disk (target: the first page under 2 s).

    .venv/bin/python -m bench.report [--n 10000] [--small 1000] [--tree-lines 120] [--no-write]

The run is synthetic (report.synthetic: written through the real store writer, trees of
--tree-lines lines, a small PNG at the first and last step, two judges per step, curated examples),
because collecting 10,000 episodes here would take hours; the report reads it exactly as it reads a
collected one. Each build runs in a fresh process, so its peak RSS is its own. The quick size (what
`make bench` runs) is the full one. Writes the `## report` section of bench/RESULTS.md only.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench._entry import bench_main
from bench._machine import target

OPEN_BUDGET_S = 2.0

_BUILD = """
import json, resource, sys, time
t0 = time.perf_counter()
from report.build import build_report
r = build_report(sys.argv[1])
print(json.dumps({"wall_s": time.perf_counter() - t0, "report_s": r.wall_s,
                  "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "trajectories": r.counts["trajectories"], "steps": r.counts["steps"]}))
"""
_BASELINE = """
import json, resource
import report.build, report.plots, matplotlib.figure, pyarrow.parquet, jinja2  # what a build imports, nothing read
print(json.dumps({"maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def _py(code: str, *args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _size(path: Path) -> tuple[int, int]:
    files = [p for p in path.rglob("*") if p.is_file()]
    return sum(p.stat().st_size for p in files), len(files)


def _uncompressed(run: Path) -> int:
    import pyarrow.parquet as pq

    total = 0
    for p in (run / "trajectories").glob("part-*.parquet"):
        md = pq.read_metadata(p)
        total += sum(md.row_group(i).total_byte_size for i in range(md.num_row_groups))
    return total


async def _open_times(report: Path, reps: int = 3) -> dict[str, float]:
    """Median seconds from navigation start until each page is ready (the viewer: its script has rendered)."""
    from playwright.async_api import async_playwright

    from webenv.browser import find_chromium

    traj = next((report / "traj").glob("*.html"))
    pages = {"index.html (summary, 4 plots)": (report / "index.html", "load"),
             "viewer.html (filters over every trajectory)": (report / "viewer.html", "body[data-viewer='ready']"),
             "list/page-0001.html (static list page)": (report / "list" / "page-0001.html", "load"),
             "a trajectory page": (traj, "load")}
    out = {}
    async with async_playwright() as pw:
        browser = await pw.chromium.launch(executable_path=find_chromium(), args=["--no-sandbox", "--disable-gpu"])
        for name, (path, ready) in pages.items():
            times = []
            for _ in range(reps):
                ctx = await browser.new_context()
                page = await ctx.new_page()
                t0 = time.perf_counter()
                await page.goto(path.as_uri(), wait_until="load")
                if ready != "load":
                    await page.wait_for_selector(ready)
                times.append(time.perf_counter() - t0)
                await ctx.close()
            out[name] = statistics.median(times)
        await browser.close()
    return out


def run(n: int, small: int, tree_lines: int) -> str:
    from report.synthetic import write_run

    tmp = Path(tempfile.mkdtemp(prefix="rw-bench-report-"))
    try:
        builds = {}
        for size in sorted({small, n}):
            path = tmp / f"run-{size}"
            t0 = time.perf_counter()
            write_run(str(path), size, shard=64, tree_lines=tree_lines)
            write_s = time.perf_counter() - t0
            on_disk, _ = _size(path)
            raw = _uncompressed(path)
            builds[size] = {**_py(_BUILD, str(path)), "write_s": write_s, "run_mb": on_disk / 2**20,
                            "raw_mb": raw / 2**20}
            rep_bytes, rep_files = _size(path / "report")
            builds[size].update(report_mb=rep_bytes / 2**20, report_files=rep_files,
                                viewer_kb=(path / "report" / "viewer.html").stat().st_size / 1024)
            if size != n:
                shutil.rmtree(path)
        base = _py(_BASELINE)["maxrss_mb"]
        opens = asyncio.run(_open_times(tmp / f"run-{n}" / "report"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    big, little = builds[n], builds[small]
    grow = (big["maxrss_mb"] - base) / max(little["maxrss_mb"] - base, 1e-9)
    lines = [f"- synthetic runs (report.synthetic, trees of {tree_lines} lines, shards of 64 trajectories); "
             f"a build's imports alone peak at {base:.0f} MB RSS"]
    for size, b in sorted(builds.items()):
        lines.append(
            f"- {size:,} trajectories, {b['steps']:,} steps: run {b['run_mb']:.0f} MB on disk "
            f"({b['raw_mb']:.0f} MB of trajectories uncompressed; written in {b['write_s']:.0f}s, not counted); "
            f"report built in {b['report_s']:.1f}s ({b['wall_s']:.1f}s with imports) = "
            f"{b['trajectories'] / b['report_s']:,.0f} trajectories/s, peak RSS {b['maxrss_mb']:.0f} MB; "
            f"{b['report_files']:,} files, {b['report_mb']:.0f} MB; viewer.html {b['viewer_kb']:,.0f} KB")
    lines.append(f"- memory: {n // small}x the trajectories -> {grow:.1f}x the peak RSS above the imports' "
                 f"({little['maxrss_mb'] - base:.0f} -> {big['maxrss_mb'] - base:.0f} MB, against "
                 f"{big['raw_mb']:.0f} MB of trajectories in the run); the run is not held in memory "
                 f"(under 2x for 10x): {target(grow < 2)}")
    for name, s in opens.items():
        lines.append(f"- opens from disk in headless Chromium, {n:,}-trajectory report, {name}: {s:.2f}s (median of 3)"
                     + (f"; first page under {OPEN_BUDGET_S:.0f} s: {target(s < OPEN_BUDGET_S)}"
                        if name.startswith(("index", "viewer")) else ""))
    return "\n".join(lines)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--small", type=int, default=1000)
    ap.add_argument("--tree-lines", type=int, default=120)


def _measure(a: argparse.Namespace) -> str:
    os.environ.setdefault("MPLBACKEND", "Agg")
    return run(a.n, a.small, a.tree_lines)


def main(argv: list[str] | None = None) -> int:
    return bench_main("report", __doc__, argv, _options, _measure,
                      full="the same size (kept for `python -m bench --full`)")


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
