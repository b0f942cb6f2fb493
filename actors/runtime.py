"""Bringing up (or joining) Ray quietly.

Why a module: Ray prints progress bars, dedup notices and worker logs by
default; a collect run shows our own progress instead. `ROLLWRIGHT_RAY_VERBOSE=1`
brings Ray's output back for debugging.
"""

from __future__ import annotations

import logging
import os
from typing import Any

from rollwright.config import settings
from rollwright.ray_env import one_machine_env


def quiet_env() -> None:
    """Environment Ray reads at start-up; set before `import ray` takes effect for workers too."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    os.environ.setdefault("RAY_DATA_DISABLE_PROGRESS_BARS", "1")
    os.environ.setdefault("RAY_TQDM", "0")
    os.environ.setdefault("RAY_ENABLE_UV_RUN_RUNTIME_ENV", "0")
    # Ray's task-event telemetry (for `ray list tasks` and the dashboard) keeps a record per task in
    # the GCS and buffers in every worker: measured, it made memory grow with the number of episodes.
    os.environ.setdefault("RAY_task_events_report_interval_ms", "0")
    os.environ.setdefault("HF_HUB_DISABLE_PROGRESS_BARS", "1")
    os.environ.setdefault("TRANSFORMERS_VERBOSITY", "error")
    os.environ.setdefault("TRANSFORMERS_NO_ADVISORY_WARNINGS", "1")


def init_ray(address: str | None = None, *, num_cpus: int | None = None,
             object_store_mb: int = 400, spill_dir: str | None = None) -> Any:
    """Join `address` (ray://, host:port, auto) or start a local Ray sized for this machine.

    `spill_dir` (config `ray.spill_dir`, else $ROLLWRIGHT_RAY_SPILL): where a Ray started here spills its
    object store, a directory or s3:// (rollwright.spill); asking for it while joining a cluster is an error."""
    from rollwright.spill import spill_kwargs

    quiet_env()
    import ray

    if ray.is_initialized():
        return ray
    joining = bool(address or os.environ.get("RAY_ADDRESS"))
    spill = spill_kwargs(spill_dir, joining=joining) or ({} if joining else spill_kwargs(settings()["ray_spill"]))
    quiet = settings()["quiet"]
    kw: dict[str, Any] = dict(log_to_driver=not quiet, logging_level=logging.WARNING if quiet else logging.INFO,
                              configure_logging=True, ignore_reinit_error=True)
    if joining:
        ray.init(address=address or os.environ["RAY_ADDRESS"], **kw)  # inside a Ray job: its cluster
    else:
        one_machine_env()
        tmp = settings()["ray_tmp"]
        ray.init(num_cpus=num_cpus or max(2, os.cpu_count() or 2), include_dashboard=False,
                 object_store_memory=object_store_mb * 2**20, **({"_temp_dir": tmp} if tmp else {}), **spill, **kw)
    return ray


def pool_strategies(n_pools: int) -> list[Any]:
    """One scheduling strategy per browser pool: round-robin over the alive nodes (soft affinity, so a
    lost node does not strand its pools); the default placement when there is one pool or one node."""
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    nodes = sorted(n["NodeID"] for n in ray.nodes() if n.get("Alive") and n.get("Resources", {}).get("CPU", 0) > 0)
    if n_pools < 2 or len(nodes) < 2:
        return [None] * n_pools
    return [NodeAffinitySchedulingStrategy(nodes[i % len(nodes)], soft=True) for i in range(n_pools)]
