"""Pipeline benchmarks, measured side by side in one run.

1. steps/s of the scripted teacher through Ray (collect: browser-pool actor,
   sink) against the same episodes in a plain single-process asyncio loop
   (the same EpisodeRunner, no Ray, in a process of its own); all against
   one sites process, all timed after Chromium is up. Screenshots off. Both
   are warmed up first (plain on every task, so the sites' caches hold every
   search; Ray on a few, to start its workers), then run in alternating
   order, plain, Ray, Ray, plain (`--rounds` times): the ratio is reported
   for each pair and as their mean.
2. and 3. memory (bench.pipeline_memory): peak PSS of a whole collect's
   process tree over 1,000 tasks against 100, and Chromium's PSS with 8
   sessions open against 1.

    .venv/bin/python -m bench.pipeline [--tasks 12] [--concurrency 4,8] [--rounds 1] [--baseline REV]
                                       [--small 50] [--big 150] [--full] [--skip-memory] [--no-write]

--baseline REV times the plain loop of an older commit too (a temporary git worktree of it, the same
venv), first and last in each level's sequence, and reports this code's rate over it.

Quick size (`make bench`): 12 generated tasks per timed run, peak memory of 50 against 150 tasks;
`--full`: 24 tasks per run, two rounds, 100 against 1,000 tasks (the size the memory target is set for).
Writes the `## pipeline` section of bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench._entry import bench_main
from bench._machine import at_rest, target
from bench._sites_process import start_sites, tasks_at
from bench.pipeline_memory import peak_collect_pss, per_episode_pss

ROOT = Path(__file__).resolve().parent.parent


# ---------------------------------------------------------------- 1. Ray vs plain loop
async def plain_loop(tasks: list[Any], info: dict[str, Any], concurrency: int, max_steps: int) -> dict[str, Any]:
    from actors.episode import EpisodeRunner
    from actors.policy_factory import build_policy
    from actors.specs import EpisodeSpec, PolicySpec, PoolSpec

    spec = PoolSpec(policy=PolicySpec(kind="scripted"), host_map=info["host_map"], hosts=info["hosts"], port=info["port"],
                    oracle_url=info["oracle_url"], max_steps=max_steps)
    runner = EpisodeRunner(spec, build_policy(spec.policy))
    await runner.start()
    sem = asyncio.Semaphore(concurrency)
    steps = 0

    async def one(task: Any) -> None:
        nonlocal steps
        async with sem:
            traj, _ = await runner.run(EpisodeSpec(task=task))
            steps += len(traj.steps)

    t0 = time.monotonic()
    await asyncio.gather(*(one(t) for t in tasks))
    wall = time.monotonic() - t0
    await runner.close()
    return {"steps": steps, "wall_s": wall, "steps_per_s": steps / wall}


def ray_collect(tasks: list[Any], info: dict[str, Any], concurrency: int, max_steps: int, out: str) -> dict[str, Any]:
    from actors.pipeline import collect
    from rollwright.config import CollectConfig

    cfg = CollectConfig(tasks="bench", policy="scripted", out=out, concurrency=concurrency, per_pool=concurrency,
                        max_steps=max_steps, progress="off")
    s = collect(cfg, sites_info=info, tasks=tasks)
    return {"steps": s["steps"], "wall_s": s["wall_s"], "steps_per_s": s["steps"] / s["wall_s"]}


def plain_process(task_file: str, info: dict[str, Any], concurrency: int, max_steps: int,
                  root: Path = ROOT) -> dict[str, Any]:
    """The plain loop in a fresh process of its own: no Ray driver threads share its GIL, as for a user who
    runs episodes without Ray (the driver here has Ray up between the Ray runs). `root`: the checkout whose
    code runs it (a worktree of an older commit, for --baseline)."""
    code = ("import asyncio,json,sys\nsys.path.insert(0,%r)\nfrom bench.pipeline import plain_loop\n"
            "from tasks.files import load_task_file\n"
            "r=asyncio.run(plain_loop(load_task_file(sys.argv[1]),json.loads(sys.argv[2]),%d,%d))\n"
            "print(json.dumps(r),flush=True)\n") % (str(root), concurrency, max_steps)
    res = subprocess.run([sys.executable, "-c", code, task_file, json.dumps(info)], cwd=root, capture_output=True,
                         text=True, timeout=3600)
    if res.returncode != 0:
        raise RuntimeError(f"plain loop failed: {(res.stdout + res.stderr)[-2000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


class Baseline:
    """A worktree of an older commit, so its plain loop runs beside this one's in the same run."""

    def __init__(self, rev: str) -> None:
        self.rev = subprocess.run(["git", "rev-parse", "--short", rev], cwd=ROOT, capture_output=True, text=True,
                                  check=True).stdout.strip()
        self.path = Path(tempfile.mkdtemp(prefix="rw-baseline-")) / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", "-q", str(self.path), self.rev], cwd=ROOT, check=True)

    def close(self) -> None:
        subprocess.run(["git", "worktree", "remove", "--force", str(self.path)], cwd=ROOT, capture_output=True)


def speed(tasks: list[Any], info: dict[str, Any], concurrency: int, max_steps: int, warm: int,
          baseline: Baseline | None = None, rounds: int = 1) -> dict[str, Any]:
    """Warm both loops up, then `rounds` times plain, Ray, Ray, plain over all the tasks; with a baseline,
    its plain loop runs first and last, so the old code's rate brackets the new one's in time. Each round
    gives two ratios (Ray after plain, Ray before plain); more rounds, more pairs to average the noise over.

    The plain warm-up runs every task, so each search the timed runs make is already in the sites'
    caches; the Ray warm-up (the first `warm` tasks) starts Ray's workers and their imports."""
    from actors.runtime import init_ray

    init_ray(None)
    out: dict[str, Any] = {"runs": [], "base": [], "concurrency": concurrency}
    from tasks.files import write_task_file

    with tempfile.TemporaryDirectory(prefix="rw-bench-") as tmp:
        task_file = os.path.join(tmp, "tasks.jsonl")
        write_task_file(task_file, tasks)

        def go(kind: str, ts: list[Any]) -> dict[str, Any]:
            rest = at_rest()  # what the run before left behind lands in no run's timed window
            if kind == "plain":
                r = plain_process(task_file, info, concurrency, max_steps)
            elif kind == "base":
                r = plain_process(task_file, info, concurrency, max_steps, root=baseline.path)
            else:
                r = ray_collect(ts, info, concurrency, max_steps, os.path.join(tmp, f"run{len(out['runs'])}"))
            r["kind"], r["rest_s"] = kind, rest
            print(f"  {kind:5} {r['steps']} steps in {r['wall_s']:.1f}s = {r['steps_per_s']:.2f} steps/s "
                  f"(after {rest:.1f}s waiting for the machine to rest)", flush=True)
            return r

        out["warm"] = [go("plain", tasks), go("ray", tasks[:warm])]  # plain: every task, as timed
        if baseline is not None:
            out["base"].append(go("base", tasks))
        for _ in range(rounds):
            for kind in ("plain", "ray", "ray", "plain"):
                out["runs"].append(go(kind, tasks))
        if baseline is not None:
            out["base"].append(go("base", tasks))
    plain = [r["steps_per_s"] for r in out["runs"] if r["kind"] == "plain"]
    if out["base"]:
        base = sum(b["steps_per_s"] for b in out["base"]) / len(out["base"])
        out["over_base"] = sum(plain) / len(plain) / base
    out["pairs"] = []  # per round: (plain, Ray) with plain first, then (plain, Ray) with Ray first
    for i in range(0, len(out["runs"]), 4):
        p1, r1, r2, p2 = out["runs"][i:i + 4]
        out["pairs"] += [("plain first", p1["steps_per_s"], r1["steps_per_s"]),
                         ("Ray first", p2["steps_per_s"], r2["steps_per_s"])]
    ratios = [r / p for _, p, r in out["pairs"]]
    out["ratio"] = sum(ratios) / len(ratios)
    out["spread"] = max(ratios) - min(ratios)
    out["load"] = os.getloadavg()[0]
    return out


def report(a: argparse.Namespace, sps: list[dict[str, Any]], per: dict[str, Any] | None,
           mem: dict[str, Any] | None) -> str:
    lines = []
    for sp in sps:
        best = max(r["steps_per_s"] for r in sp["runs"])
        rounds = len(sp["runs"]) // 4
        lines += [
            f"steps/s of the scripted teacher, screenshots off, {a.tasks} generated tasks "
            f"({sp['runs'][0]['steps']} steps) per run, **concurrency {sp['concurrency']}**, one sites process for "
            f"every run; both loops warmed up first (plain on every task, so the sites' caches hold every search; "
            f"Ray on {a.warm}, to start its workers), then run " + ("baseline, " if sp["base"] else "")
            + ("plain, Ray, Ray, plain" if rounds == 1 else f"{rounds} times plain, Ray, Ray, plain")
            + (", baseline" if sp["base"] else "") + ":", "",
            "| round | order | plain asyncio loop | through Ray | Ray / plain (target >= 0.9) |", "|---|---|---|---|---|",
            *[f"| {i // 2 + 1} | {order} | {p:.2f} | {r:.2f} | {r / p:.2f}: {target(r / p >= 0.9)} |"
              for i, (order, p, r) in enumerate(sp["pairs"])], "",
            f"- mean of the {len(sp['pairs'])} ratios: **{sp['ratio']:.2f}** ({target(sp['ratio'] >= 0.9)}); "
            f"absolute rate, best run {best:.2f} steps/s (target >= 20 steps/s: {target(best >= 20)})."
            + (" Both loops run the same EpisodeRunner and keep pace, so the rate they share is the page work "
               "(observe/act settle waits in webenv, the sites), not Ray; it moves with the machine's load."
               if sp["ratio"] >= 0.9 else ""),
        ]
        if sp["base"]:
            b = " and ".join(f"{r['steps_per_s']:.2f}" for r in sp["base"])
            lines.append(f"- the same plain loop on the code of commit {a.baseline_rev} (a worktree of it, run first "
                         f"and last in this sequence): {b} steps/s; this code's plain runs over it: "
                         f"**{sp['over_base']:.2f}x** (target >= 2x: {target(sp['over_base'] >= 2)})")
        if sp["load"] > (os.cpu_count() or 1):
            lines.append(f"- the load average ({sp['load']:.0f} when these runs ended) was above the core count, so "
                         f"each run competed with other work for the CPU: the ratios differ by up to "
                         f"{sp['spread']:.2f}, which bounds how far one ratio can be trusted here; their mean is the "
                         "figure to read.")
    if per:
        lines.append(f"- memory per concurrent episode: Chromium tree PSS {per['pss_1_mib']:.0f} MiB with 1 session, "
                     f"{per['pss_8_mib']:.0f} MiB with 8: **{per['per_episode_mib']:.1f} MiB PSS per concurrent "
                     f"episode** (target <= 80 MiB: {target(per['per_episode_mib'] <= 80)})")
    if mem:
        small, big = mem["small"], mem["big"]
        scaled = "" if big["tasks"] >= 1000 else (f"; the target is set for 1,000 tasks against 100, this run "
                                                  f"measures {big['tasks']:,} against {small['tasks']:,}: "
                                                  "--full for 1,000")
        top = ", ".join(f"{k} {v:,.0f}" for k, v in list(big["at_peak_mib"].items())[:4])
        lines.append(f"- peak PSS of the whole collect tree (driver, raylet, GCS, actors, Chromium), a stop-at-once "
                     f"policy, concurrency 8: {small['tasks']:,} tasks {small['peak_pss_mib']:,.0f} MiB "
                     f"({small['wall_s']:.0f} s), {big['tasks']:,} tasks {big['peak_pss_mib']:,.0f} MiB "
                     f"({big['wall_s']:.0f} s): **ratio {mem['ratio']:.3f}** "
                     f"(target <= 1.10: {target(mem['ratio'] <= 1.10)}{scaled}); at the bigger run's peak, MiB: {top}")
    return "\n".join(lines)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--tasks", type=int, default=None, help="generated tasks per timed run (12; --full: 24)")
    ap.add_argument("--warm", type=int, default=None, help="tasks in Ray's warm-up run (default: --concurrency)")
    ap.add_argument("--concurrency", default="4,8", help="concurrency levels, comma-separated (4,8)")
    ap.add_argument("--baseline", default=None, metavar="REV",
                    help="also time the plain loop on the code of this commit (a temporary git worktree)")
    ap.add_argument("--max-steps", type=int, default=30)
    ap.add_argument("--rounds", type=int, default=1,
                    help="times the plain, Ray, Ray, plain sequence runs per level (1; --full: 2)")
    ap.add_argument("--big", type=int, default=None, help="tasks in the bigger memory run (150; --full: 1000)")
    ap.add_argument("--small", type=int, default=None, help="tasks in the smaller memory run (50; --full: 100)")
    ap.add_argument("--skip-memory", action="store_true")
    ap.add_argument("--memory-only", action="store_true")


def _measure(a: argparse.Namespace) -> str:
    a.tasks = a.tasks or (24 if a.full else 12)
    a.rounds = max(a.rounds, 2 if a.full else 1)
    a.big = a.big or (1000 if a.full else 150)
    a.small = a.small or (100 if a.full else 50)
    levels = [int(x) for x in str(a.concurrency).split(",") if x.strip()]
    a.warm = a.warm or max(levels)
    os.chdir(ROOT)
    baseline = Baseline(a.baseline) if a.baseline else None
    a.baseline_rev = baseline.rev if baseline else None
    sites, info = start_sites()
    sps: list[dict[str, Any]] = []
    per = mem = None
    try:
        tasks = tasks_at(f"generated:{a.tasks}:3", info["port"])
        if not a.memory_only:
            for c in levels:
                sps.append(speed(tasks, info, c, a.max_steps, a.warm, baseline, a.rounds))
            import ray

            ray.shutdown()
        if not a.skip_memory:
            per = asyncio.run(per_episode_pss(info, [t.start_url for t in tasks_at("generated:8:3", info["port"])], 8))
            small = peak_collect_pss(a.small, info, 8)
            big = peak_collect_pss(a.big, info, 8)
            mem = {"small": small, "big": big, "ratio": big["peak_pss_mib"] / small["peak_pss_mib"]}
    finally:
        sites.stdin.close()
        sites.terminate()
        sites.wait(timeout=10)
        if baseline is not None:
            baseline.close()
    return report(a, sps, per, mem)


def main(argv: list[str] | None = None) -> int:
    return bench_main("pipeline", __doc__, argv, _options, _measure)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
