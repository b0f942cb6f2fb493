"""SitesHost: the offline booking web, served from its own Ray actor process.

Why an actor: collect brings the offline sites up itself when its tasks need
them and none are given; in their own process they neither compete with the
driver's loop for the GIL nor outlive the run (the actor dies with the job).
Browsers reach them on 127.0.0.1, so the host must share the browser pools'
machine; on a multi-machine cluster pass `--sites` instead.
"""

from __future__ import annotations

from typing import Any


class SitesHostImpl:
    def __init__(self, seed: int = 0, today: str | None = None, bot_rate: float = 0.0, slow_rate: float = 0.0):
        from sites.server import SitesServer

        kw: dict[str, Any] = dict(port=0, oracle_port=0, seed=seed, bot_rate=bot_rate, slow_rate=slow_rate)
        if today:
            import datetime as dt

            kw["today"] = dt.date.fromisoformat(today)
        self.server = SitesServer(**kw)
        self.server.start()

    def info(self) -> dict[str, Any]:
        s = self.server
        return {"port": s.port, "host_map": dict(s.host_map()), "hosts": list(s.hosts()), "oracle_url": s.oracle_url}

    def stop(self) -> None:
        self.server.stop()


def start_sites(seed: int, today: str | None, bot_rate: float, slow_rate: float) -> tuple[Any, dict[str, Any]]:
    import ray

    node = ray.get_runtime_context().get_node_id()
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    actor = ray.remote(SitesHostImpl).options(
        num_cpus=0, max_restarts=3, scheduling_strategy=NodeAffinitySchedulingStrategy(node, soft=True),
    ).remote(seed, today, bot_rate, slow_rate)
    return actor, ray.get(actor.info.remote(), timeout=120)
