"""Per-step costs for `rollwright plan`: a small scripted collect, measured from its records.

    .venv/bin/python -m bench.costs [--tasks 16] [--concurrency 4] [--full] [--no-write]

The episodes run as a browser pool runs them (actors.episode.EpisodeRunner, the scripted teacher, one
Chromium) in a process of their own, against the offline web in another; the trajectories are
committed to a run folder (rollwright.store) and read back from it. From the records: steps per
trajectory, the teacher's prompt and reply per step and the llm judge's prompt per step (tokens as
characters / 4: cluster.costs). From the episode process: its CPU seconds (its own, and those of
Playwright's driver and Chromium, sampled while they run) per step, and the wall time of a step (no
LLM in it: the scripted teacher answers at once).

Writes cluster/costs.json (the plan's defaults) and the `## costs` section of bench/RESULTS.md.
Quick size: 16 generated tasks; `--full`: 60.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench._machine import Run, communicate_sampling
from bench._results import command, write_section

ROOT = Path(__file__).resolve().parent.parent


async def run_episodes(task_file: str, info: dict[str, Any], concurrency: int, max_steps: int, out: str) -> dict:
    """In the episode process: run every task once, commit the trajectories, report the wall time."""
    from actors.episode import EpisodeRunner
    from actors.policy_factory import build_policy
    from actors.specs import EpisodeSpec, PolicySpec, PoolSpec
    from rollwright.store import RunStore
    from tasks.files import load_task_file

    spec = PoolSpec(policy=PolicySpec(kind="scripted"), host_map=info["host_map"], hosts=info["hosts"],
                    port=info["port"], oracle_url=info["oracle_url"], max_steps=max_steps)
    runner = EpisodeRunner(spec, build_policy(spec.policy))
    await runner.start()
    sem, trajs, episode_s = asyncio.Semaphore(concurrency), [], 0.0

    async def one(task: Any) -> None:
        nonlocal episode_s
        async with sem:
            t0 = time.monotonic()
            traj, _ = await runner.run(EpisodeSpec(task=task))
            episode_s += time.monotonic() - t0
            trajs.append(traj)

    t0 = time.monotonic()
    await asyncio.gather(*(one(t) for t in load_task_file(task_file)))
    wall = time.monotonic() - t0
    me = resource.getrusage(resource.RUSAGE_SELF)
    await runner.close()
    RunStore(out).commit("trajectories", trajs)
    return {"episode_s": episode_s, "wall_s": wall, "episodes": len(trajs), "loop_cpu_s": me.ru_utime + me.ru_stime}


def _kind(name: str) -> str:
    return "chromium" if "chrom" in name or "headless" in name else "driver" if "node" in name else "other"


def _sample(root_pid: int, seen: dict[int, tuple[str, float]]) -> None:
    """CPU seconds so far of every process under `root_pid` (not itself), the largest seen per pid."""
    import psutil

    try:
        procs = psutil.Process(root_pid).children(recursive=True)
    except psutil.Error:
        return
    for p in procs:
        try:
            t = p.cpu_times()
            seen[p.pid] = (_kind(p.name()), max(seen.get(p.pid, ("", 0.0))[1], t.user + t.system))
        except psutil.Error:
            pass


def episode_process(task_file: str, info: dict[str, Any], concurrency: int, max_steps: int,
                    out: str) -> tuple[dict, dict[str, float]]:
    """(the child's report, CPU seconds by kind: the episode loop, Playwright's driver, Chromium).

    The loop's figure is the child's own (getrusage at its end); its descendants are sampled every
    0.25 s (Chromium's processes are not reaped through the child, so its rusage does not hold them)."""
    code = ("import asyncio,json,sys\nsys.path.insert(0,%r)\nfrom bench.costs import run_episodes\n"
            "r=asyncio.run(run_episodes(sys.argv[1],json.loads(sys.argv[2]),%d,%d,sys.argv[3]))\n"
            "print(json.dumps(r),flush=True)\n") % (str(ROOT), concurrency, max_steps)
    proc = subprocess.Popen([sys.executable, "-c", code, task_file, json.dumps(info), out], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen: dict[int, tuple[str, float]] = {}
    stdout, stderr = communicate_sampling(proc, lambda: _sample(proc.pid, seen), 0.25)
    if proc.returncode != 0:
        raise RuntimeError(f"episode process failed: {(stdout + stderr)[-2000:]}")
    report = json.loads(stdout.strip().splitlines()[-1])
    by_kind = {"episode loop": report["loop_cpu_s"], "driver": 0.0, "chromium": 0.0, "other": 0.0}
    for kind, cpu in seen.values():
        by_kind[kind] += cpu
    return report, by_kind


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.costs")
    ap.add_argument("--tasks", type=int, default=None)
    ap.add_argument("--concurrency", type=int, default=4)
    ap.add_argument("--max-steps", type=int, default=30)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    n = args.tasks or (60 if args.full else 16)
    run = Run()
    from bench._sites_process import start_sites, tasks_at
    from cluster.costs import measure, save
    from rollwright.store import RunStore
    from tasks.files import write_task_file

    sites, info = start_sites()
    try:
        with tempfile.TemporaryDirectory(prefix="rw-costs-") as tmp:
            task_file = f"{tmp}/tasks.jsonl"
            write_task_file(task_file, tasks_at(f"generated:{n}:{args.seed}", info["port"])[:n])
            out = f"{tmp}/run"
            report, by_kind = episode_process(task_file, info, args.concurrency, args.max_steps, out)
            trajs = list(RunStore(out).iter_records("trajectories"))
    finally:
        sites.stdin.close()
        sites.wait(timeout=30)
    cpu = sum(by_kind.values())
    costs = measure(trajs, browser_cpu_s=cpu, wall_s=report["episode_s"],
                    source=f"bench/costs.py: {len(trajs)} scripted episodes of generated:{n}:{args.seed}, "
                           f"concurrency {args.concurrency}, {run.started:%Y-%m-%d}")
    steps = round(costs.steps_per_trajectory * len(trajs))
    print(json.dumps(costs.model_dump(), indent=2))
    kinds = ", ".join(f"{k} {v:.1f}" for k, v in by_kind.items())
    print(f"CPU seconds: {cpu:.1f} ({kinds})")
    if not args.no_write:
        save(costs)
        body = f"""{len(trajs)} episodes of the scripted teacher on `generated:{n}:{args.seed}`, concurrency
{args.concurrency}, one Chromium, {steps} steps, {report['wall_s']:.1f} s. Written to `cluster/costs.json`, the
defaults of `rollwright plan`. Tokens are characters / 4 (no tokenizer of the teacher here).

| per step | value |
|---|---|
| steps per trajectory | {costs.steps_per_trajectory:.1f} |
| teacher prompt tokens (all) | {costs.prompt_tokens:,.0f} |
| of which the shared system prompt (prefix-cached) | {costs.cached_prompt_tokens:,.0f} |
| teacher reply tokens (the scripted teacher's short reasoning) | {costs.completion_tokens:,.0f} |
| llm judge prompt tokens | {costs.judge_prompt_tokens:,.0f} |
| llm judge reply tokens (estimated from its format, not measured) | {costs.judge_completion_tokens:,.0f} |
| browser CPU seconds (Chromium, Playwright's driver, the episode loop) | {costs.browser_cpu_s:.3f} |
| browser wall seconds (act, settle, observe) | {costs.browser_wall_s:.2f} |

CPU seconds in all: {cpu:.1f} ({kinds}): the episode process's own (getrusage at its end) and
its descendants' (sampled every 0.25 s while they ran; a process that ended between two samples loses at
most its last 0.25 s). The sites ran in another process and are not counted (on the live web they are
someone else's)."""
        write_section("costs", body, command("bench.costs", argv if argv is not None else sys.argv[1:]), run)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
