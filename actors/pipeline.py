"""One collect: its tasks and run folder, everything it needs brought up, the driver loop run, a summary.

Why apart from the loop (actors.driver): what a collect checks and starts before its first episode
(the live web's rules, the task set, the teacher's prompt against its server, a resume's repair, Ray,
the pools, judges, sink and sites: actors.resources) fails early and in one message, and the loop itself
only moves episodes.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from typing import Any

from actors.driver import AllPoolsDead, Driver
from actors.resources import bring_up
from actors.run_stats import RunStats, finish_summary
from actors.sink import committed_keys, repair
from actors.specs import EpisodeSpec
from rollwright.config import CollectConfig
from rollwright.progress import Progress
from rollwright.store import RunStore

__all__ = ["AllPoolsDead", "Driver", "collect", "open_run"]


def _todo(tasks: list[Any], cfg: CollectConfig, done: set[tuple[str, int]]) -> int:
    """How many episodes are left to run (those a resume has not found committed)."""
    return sum(1 for task in tasks for k in range(cfg.episodes_per_task) if (task.task_id, cfg.seed + k) not in done)


def _specs(tasks: list[Any], cfg: CollectConfig, done: set[tuple[str, int]]) -> Iterator[EpisodeSpec]:
    """The episodes left to run, made one at a time as the driver has room: a run of many episodes per
    task never holds all its specs at once (150,000 of them, and their copies on the run's tasks, held 140 MiB
    of the driver's memory for the whole run)."""
    for task in tasks:
        for k in range(cfg.episodes_per_task):
            seed = cfg.seed + k
            if (task.task_id, seed) not in done:
                yield EpisodeSpec(task=task, seed=seed)


def open_run(cfg: CollectConfig) -> tuple[RunStore, set[tuple[str, int]], dict[str, int]]:
    from actors.errors import RunExists

    store = RunStore(cfg.out)
    if not cfg.resume:
        if store.shards("trajectories"):
            raise RunExists(f"{cfg.out} already holds trajectories; pass --resume to continue it or choose a new --out")
        return store, set(), {}
    repaired = repair(store)
    return store, committed_keys(store), repaired


def collect(cfg: CollectConfig, progress_stream: Any = None, *, sites_info: dict[str, Any] | None = None,
            tasks: list[Any] | None = None, pool_factory: Any = None) -> dict[str, Any]:
    """Run one collect: returns the `collect` section it wrote to RUN/summary.json.

    `sites_info` and `tasks` let a caller (the demo, tests) hand over sites it
    runs and tasks it built instead of cfg.sites / cfg.tasks; `pool_factory` replaces the browser
    pools (actors.resources.bring_up), for the control-plane benchmark's simulated ones."""
    from actors.resources import load_tasks_for
    from actors.runtime import init_ray

    if cfg.live:  # the open web (actors.live): refused settings fail here, before anything starts
        from actors.live import check_live, live_config

        check_live(cfg)
        cfg = live_config(cfg)
    elif tasks is None:
        from actors.live import check_offline

        check_offline(cfg)
    if tasks is None:
        tasks = load_tasks_for(cfg, None)  # before Ray starts: a bad spec fails in a second
        if not tasks:
            from actors.errors import PipelineError

            raise PipelineError(f"task set {cfg.tasks!r} holds no tasks")
    elif cfg.limit:
        tasks = tasks[: cfg.limit]
    if cfg.live:
        from actors.live import prepare_tasks

        tasks = prepare_tasks(cfg, tasks)
    if cfg.policy == "llm":  # the teacher prompt against the server's context, before anything starts
        from policies.preflight import check_teacher

        pre = check_teacher(cfg.teacher, cfg.model, cfg.policy_options, tasks)
        if pre.note:
            print(pre.note, file=sys.stderr, flush=True)
        cfg = cfg.model_copy(update={"policy_options": pre.options})
    store, done, repaired = open_run(cfg)
    stats = RunStats(repaired=repaired)
    todo = _todo(tasks, cfg, done)
    stats.skipped = len(tasks) * cfg.episodes_per_task - todo
    if not todo:  # a resume of a finished run: nothing to start (no Ray, no browsers)
        out = stats.as_summary()
        out.update(tasks=len(tasks), policy=_label(cfg), out=cfg.out)
        return finish_summary(store, out)
    init_ray(cfg.address, object_store_mb=cfg.ray.object_store_mb, spill_dir=cfg.ray.spill_dir)
    res = bring_up(cfg, sites_info=sites_info, tasks=tasks, pool_factory=pool_factory)
    try:
        started = {t.task_id: t for t in res.tasks}  # the same tasks, start URLs on this run's sites
        specs = _specs([started[t.task_id] for t in tasks], cfg, done)
        with Progress(total=todo, mode=cfg.progress, stream=progress_stream) as progress:
            driver = Driver(cfg, res, store, progress)
            driver.stats.skipped, driver.stats.repaired = stats.skipped, repaired
            out = driver.run(specs).as_summary()
    finally:
        politeness = res.politeness_summary()  # before the gate goes with the rest
        res.shutdown()
    if politeness:
        out["politeness"] = politeness
    out.update(tasks=len(res.tasks), policy=res.policy_label, out=cfg.out)
    if cfg.live:
        _live_summary(store, out)
    return finish_summary(store, out)


def _live_summary(store: RunStore, out: dict[str, Any]) -> None:
    """No oracle on the live web: the judges graded against each other over the run's committed verdicts."""
    from judge.crossjudge import agreement

    out["live"] = True
    if store.shards("verdicts"):
        out["agreement"] = agreement(store.iter_records("verdicts"))


def _label(cfg: CollectConfig) -> str:
    from actors.policy_factory import policy_label
    from actors.resources import policy_spec

    return policy_label(policy_spec(cfg, []))
