"""BrowserPool: a Ray async actor holding one Chromium that runs up to K episodes at once.

Why an async actor: an episode mostly waits (for the page, for the LLM), so K
episodes as asyncio tasks share one Chromium and one process; the episode loop
runs next to the page and only the finished Trajectory leaves, as the second
return value, into the object store (the driver keeps just the reference and
the small summary). The actor is created with `max_restarts`, so a dead actor
comes back (with a fresh Chromium) and the driver resubmits its episodes.
On a cluster each node's sites host listens on a port of its own: a task on
the offline web loads from this pool's sites (`_here`), whatever port its
start URL names.
"""

from __future__ import annotations

import os
import time
from typing import Any

from actors.specs import EpisodeSpec, EpisodeSummary, PoolSpec


class BrowserPoolImpl:
    def __init__(self, spec: PoolSpec, gate: Any = None):
        self.spec = spec
        self.gate = gate  # the run's HostGate actor (politeness), one for every pool; None: none
        self.runner: Any = None
        self.started = 0
        self.finished = 0

    async def _ensure(self) -> Any:
        if self.runner is None:
            from actors.episode import EpisodeRunner
            from actors.host_gate import RayHostGate
            from actors.policy_factory import build_policy

            gate = RayHostGate(self.gate) if self.gate is not None else None
            runner = EpisodeRunner(self.spec, build_policy(self.spec.policy), gate=gate)
            await runner.start()
            self.runner = runner
        return self.runner

    async def ready(self) -> dict[str, Any]:
        """Launches Chromium; returns where this actor runs."""
        await self._ensure()
        import ray

        return {"pid": os.getpid(), "node": ray.get_runtime_context().get_node_id()}

    async def run(self, ep: EpisodeSpec) -> tuple[EpisodeSummary, Any]:
        import ray

        from actors.episode import summarize

        runner = await self._ensure()
        self.started += 1
        t0 = time.monotonic()
        traj, crashes = await runner.run(self._here(ep))
        self.finished += 1
        return summarize(traj, crashes, time.monotonic() - t0, ray.get_runtime_context().get_node_id()), traj

    def _here(self, ep: EpisodeSpec) -> EpisodeSpec:
        from urllib.parse import urlparse

        port, u = self.spec.port, urlparse(ep.task.start_url)
        if port is None or u.hostname not in set(self.spec.hosts) or u.port == port:
            return ep
        task = ep.task.model_copy(update={"start_url": u._replace(netloc=f"{u.hostname}:{port}").geturl()})
        return ep.model_copy(update={"task": task})

    async def pid(self) -> int:
        return os.getpid()

    async def chromium_pid(self) -> int | None:
        """The browser's process id, for fault tests that kill it."""
        runner = await self._ensure()
        return getattr(runner.browser, "pid", None)

    async def stats(self) -> dict[str, Any]:
        crashes = self.runner.crashes if self.runner else 0
        return {"started": self.started, "finished": self.finished, "crashes": crashes, "pid": os.getpid()}

    async def shutdown(self) -> None:
        if self.runner is not None:
            await self.runner.close()
            self.runner = None


def make_pool(spec: PoolSpec, *, per_pool: int, max_restarts: int, strategy: Any = None,
              num_cpus: float = 0.5, gate: Any = None) -> Any:
    import ray

    cls = ray.remote(BrowserPoolImpl)
    opts: dict[str, Any] = dict(max_concurrency=per_pool + 4, max_restarts=max_restarts, max_task_retries=0,
                                num_cpus=num_cpus)
    if strategy:
        opts["scheduling_strategy"] = strategy
    return cls.options(**opts).remote(spec, gate)

