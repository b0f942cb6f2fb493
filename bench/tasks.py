"""Task-set benchmark: generator speed against its one-minute budget for 10,000 tasks, and the
benchmark's constraint means against the paper's, measured side by side in one run.

    .venv/bin/python -m bench.tasks [--n 10000] [--today 2027-01-10] [--no-write]

The quick size (what `make bench` runs) is already the full one: 10,000 tasks take well under a
minute. Writes the `## tasks` section of bench/RESULTS.md (only that section).
"""

from __future__ import annotations

import argparse
import datetime as dt
import sys
import time
from collections import Counter

from bench._entry import bench_main
from bench._machine import target

BUDGET_S = 60.0


def _means(tasks) -> dict[str, float]:
    out = {}
    for d in ("easy", "medium", "hard"):
        xs = [len(t.constraints) for t in tasks if t.difficulty == d]
        out[d] = sum(xs) / len(xs) if xs else float("nan")
    return out


def run(n: int, today: dt.date) -> str:
    from sites.inventory import Inventory, cached_inventory
    from tasks.bookingarena import INVENTORY_SEED, PAPER_MEANS, build
    from tasks.feasibility import is_feasible
    from tasks.generator import generate
    from tasks.refresh import refresh_tasks
    from tasks.webvoyager import load_webvoyager

    t0 = time.perf_counter()
    inv = Inventory(cached_inventory(seed=INVENTORY_SEED, today=today))
    t_inv = time.perf_counter() - t0

    t0 = time.perf_counter()
    bench = build(inv)
    t_bench = time.perf_counter() - t0
    t0 = time.perf_counter()
    feasible = sum(is_feasible(inv, t) for t in bench)
    t_feas = time.perf_counter() - t0

    t0, c0 = time.perf_counter(), time.process_time()
    generate(n // 10, seed=12, today=today, inventory=inv)  # the tenth-size draw: only its CPU time is reported
    c_small = time.process_time() - c0
    t0, c0 = time.perf_counter(), time.process_time()
    gen = generate(n, seed=11, today=today, inventory=inv)
    t_gen, c_gen = time.perf_counter() - t0, time.process_time() - c0
    t0 = time.perf_counter()
    wv = load_webvoyager()
    _, moved = refresh_tasks(wv, today)
    t_ref = time.perf_counter() - t0

    bm, gm = _means(bench), _means(gen)
    mix = Counter(t.difficulty for t in gen)
    bad = sum(not t.feasible for t in gen)
    lines = [
        f"- today {today.isoformat()}, inventory seed {INVENTORY_SEED} (open/build {t_inv:.1f}s, not counted below)",
        f"- bookingarena-local: 120 tasks built in {t_bench:.2f}s; {feasible} of 120 feasible through the inventory queries "
        f"(checked in {t_feas:.2f}s)",
        "- constraint means per difficulty (ours vs paper): " + ", ".join(
            f"{d} {bm[d]:.2f} vs {PAPER_MEANS[d]:.2f}" for d in ("easy", "medium", "hard")),
        f"- generator: {n:,} tasks in {t_gen:.1f}s wall ({c_gen:.1f}s CPU) = {n / t_gen:,.0f} tasks/s; budget 60 s "
        f"for 10,000 -> {BUDGET_S * n / 10000 / t_gen:.1f}x under budget (wall): "
        f"{target(t_gen <= BUDGET_S * n / 10000)}",
        f"- generator scaling (CPU time, the shared machine makes wall time noisy): {n // 10:,} tasks "
        f"{c_small:.2f}s, {n:,} tasks {c_gen:.2f}s -> {c_gen / max(c_small, 1e-9):.1f}x for 10x the tasks",
        f"- generated mix: easy {mix['easy']}, medium {mix['medium']}, hard {mix['hard']}; constraint means "
        f"{gm['easy']:.2f} / {gm['medium']:.2f} / {gm['hard']:.2f}; infeasible (flagged) {bad} = {100 * bad / n:.1f}%",
        f"- date refresh: {len(wv)} WebVoyager tasks in {1000 * t_ref:.0f} ms, {moved} moved",
    ]
    return "\n".join(lines)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--today", default="2027-01-10")


def main(argv: list[str] | None = None) -> int:
    return bench_main("tasks", __doc__, argv, _options, lambda a: run(a.n, dt.date.fromisoformat(a.today)),
                      full="the same size (kept for `python -m bench --full`)")


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
