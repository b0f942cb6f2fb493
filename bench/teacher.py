"""The scripted teacher on all 120 bookingarena-local tasks: success with errors off, and the CSR spread
of the default error profile, scored by the oracle on the final page (real Chromium, real sites).

    .venv/bin/python -m bench.teacher                      # both profiles, all 120 tasks
    .venv/bin/python -m bench.teacher --profiles off --limit 20 --verbose

Prints per profile: SR, mean CSR, the histogram of final CSR (at 1.0 / in (0,1) / at 0), steps per
episode and steps/s, and with --verbose each failed task with its unmet constraints.
"""

from __future__ import annotations

import argparse
import asyncio
import datetime as dt
import time
from collections import Counter
from dataclasses import dataclass, field

from judge.oracle import oracle_constraints
from rollwright.schema import Task, Trajectory

TODAY = dt.date(2027, 1, 10)


@dataclass
class Outcome:
    task: Task
    traj: Trajectory
    csr: float
    unmet: list[str] = field(default_factory=list)


def final_csr(task: Task, traj: Trajectory) -> tuple[float, list[str]]:
    """CSR of the final observation by the oracle's facts (METHOD.md); 0 when the page has no state."""
    state = traj.steps[-1].oracle if traj.steps else None
    if state is None or not task.constraints:
        return 0.0, [c.name for c in task.constraints]
    verdicts = oracle_constraints(task, state.facts)
    unmet = [f"{v.name}={v.ground_truth!r} (page: {v.agent_state!r})" for v in verdicts if not v.matching]
    return sum(bool(v.matching) for v in verdicts) / len(verdicts), unmet


async def run_tasks(server, browser, tasks: list[Task], teacher, *, seed: int = 0, concurrency: int = 3,
                    max_steps: int = 40) -> list[Outcome]:
    """Run each task once through policies.episode.run_episode with the in-process oracle."""
    from policies.episode import run_episode
    from rollwright.schema import traj_id
    from webenv import UrlPolicy

    sem = asyncio.Semaphore(concurrency)

    async def oracle(key):
        return server.oracle.get(key)

    async def one(task: Task) -> Outcome:
        async with sem:
            tid = traj_id(task.task_id, teacher.name, seed, 0)
            session = await browser.new_session(task.start_url, policy=UrlPolicy.offline(server.hosts()),
                                                extra_headers={"X-Rollwright-Session": tid})
            try:
                traj = await run_episode(session, teacher, task, max_steps=max_steps, seed=seed, oracle=oracle)
            finally:
                await session.close()
        csr, unmet = final_csr(task, traj)
        return Outcome(task, traj, csr, unmet)

    return list(await asyncio.gather(*(one(t) for t in tasks)))


def for_port(tasks: list[Task], port: int) -> list[Task]:
    from urllib.parse import urlparse

    out = []
    for t in tasks:
        u = urlparse(t.start_url)
        out.append(t.model_copy(update={"start_url": u._replace(netloc=f"{u.hostname}:{port}").geturl()}))
    return out


def summary(name: str, outs: list[Outcome], wall: float) -> str:
    n = len(outs) or 1
    full = sum(o.csr == 1.0 for o in outs)
    zero = sum(o.csr == 0.0 for o in outs)
    steps = sum(len(o.traj.steps) for o in outs)
    ends = Counter(o.traj.end_reason for o in outs)
    return (f"{name}: {len(outs)} tasks, SR {full / n:.1%}, mean CSR {sum(o.csr for o in outs) / n:.3f}; "
            f"final CSR at 1.0: {full}, in (0,1): {len(outs) - full - zero}, at 0: {zero}; "
            f"{steps / n:.1f} steps/episode, {steps / wall:.2f} steps/s ({wall:.0f}s wall); ends {dict(ends)}")


async def main(args: argparse.Namespace) -> None:
    from policies.scripted import ScriptedTeacher
    from sites.server import SitesServer
    from tasks.sets import load_tasks
    from webenv import Browser

    with SitesServer(port=0, oracle_port=0, today=TODAY, seed=0) as server:
        tasks = for_port(load_tasks(args.tasks, today=TODAY), server.port)
        if args.sites:
            tasks = [t for t in tasks if t.site in args.sites.split(",")]
        tasks = tasks[:args.limit] if args.limit else tasks
        async with Browser.launch(host_map=server.host_map()) as browser:
            lines = []
            for profile in args.profiles.split(","):
                teacher = ScriptedTeacher(errors=profile)
                t0 = time.perf_counter()
                outs = await run_tasks(server, browser, tasks, teacher, concurrency=args.concurrency)
                line = summary(f"profile {profile} ({teacher.name})", outs, time.perf_counter() - t0)
                lines.append(line)
                print(line, flush=True)
                if args.verbose:
                    for o in outs:
                        if o.csr < 1.0:
                            print(f"  {o.task.task_id} {o.task.site} csr={o.csr:.2f} end={o.traj.end_reason} "
                                  f"steps={len(o.traj.steps)} unmet={o.unmet}")
                            if args.verbose > 1:
                                for s in o.traj.steps:
                                    print(f"     {s.t} {s.action!r} err={s.action_error} | {s.reasoning[:90]}")
    print("\n".join(lines))


def cli() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--profiles", default="off,default", help="comma-separated error profiles")
    p.add_argument("--tasks", default="bookingarena-local", help="a task-set spec (tasks.sets.load_tasks)")
    p.add_argument("--limit", type=int, default=0)
    p.add_argument("--sites", default="", help="comma-separated site names")
    p.add_argument("--concurrency", type=int, default=3)
    p.add_argument("--verbose", "-v", action="count", default=0)
    asyncio.run(main(p.parse_args()))


if __name__ == "__main__":
    cli()
