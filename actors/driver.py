"""The driver loop: streams episodes through browser pools, judges, the curator and the sink.

Why bounded windows: the driver never holds more than `concurrency` episodes
in flight, `judge_window` trajectories between the pools and the sink, and
`sink_window` rows the sink has not committed; new episodes wait for room.
Trajectories (screenshots and all) move between actors by object reference;
the driver sees only small summaries, so its memory does not grow with the
run. Exactly-once: an episode counts as done when its trajectory is committed
(actors.sink); a resume skips those and repairs what a kill left half done.

Dead pools: when a pool's process dies, Ray restarts it up to `max_restarts`
times. The driver stops sending it episodes until a probe (`ready`, which
also relaunches Chromium) answers; a pool whose probe fails is past its
restarts and gets nothing more. The episodes it lost are resubmitted to the
pools still alive; when none is left the run stops with one PipelineError,
after committing what it holds, so `--resume` goes on from there.

Nodes (actors.placement): a lost node takes its pools (pinned there) with it,
and their episodes go to the rest as above; a trajectory its node took down
before the judges read it is run again. A node that joins mid-run gets pools
of its own, started off the loop, and takes episodes once they are ready.
"""

from __future__ import annotations

import sys
import time
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from actors.errors import PipelineError
from actors.resources import Resources
from actors.run_stats import JudgeTally, RunStats
from actors.specs import EpisodeSpec, EpisodeSummary
from rollwright.config import CollectConfig
from rollwright.progress import Progress
from rollwright.schema import Trajectory, traj_id
from rollwright.store import RunStore


@dataclass
class _Episode:
    spec: EpisodeSpec
    pool: int
    traj_ref: Any
    retries: int = 0
    started: float = field(default_factory=time.monotonic)


class AllPoolsDead(PipelineError):
    """Every browser pool is past its restarts: no episode can run any more."""


@dataclass
class _Probe:
    pool: int
    started: float = field(default_factory=time.monotonic)
    tries: int = 0


class Driver:
    def __init__(self, cfg: CollectConfig, res: Resources, store: RunStore, progress: Progress):
        self.cfg, self.res, self.store, self.progress = cfg, res, store, progress
        self.stats = RunStats()
        self.episodes: dict[Any, _Episode] = {}  # summary ref -> episode
        self.adds: dict[Any, str] = {}  # sink.add ref -> traj_id
        self.flushes: list[Any] = []
        self.load = [0] * len(res.pools)
        self.sent = [0] * len(res.pools)  # episodes each pool was given: ties go to the one given fewest
        self.sinking: dict[Any, tuple[_Episode, EpisodeSummary]] = {}  # sink.add ref -> what to rerun if lost
        self.grower = None
        if res.layout is not None:
            from actors.placement import Grower

            self.grower = Grower(res.layout)
        self.routable = [True] * len(res.pools)  # alive and not waiting on a probe
        self.dead: set[int] = set()
        self.probes: dict[Any, _Probe] = {}  # `ready` ref -> the pool it checks
        self.waiting: deque[tuple[EpisodeSpec, int]] = deque()  # lost episodes, waiting for a live pool
        self.buffered = 0
        self.primary = self._primary_judge()

    def _primary_judge(self) -> str | None:
        for name in ("oracle", "rule", "llm", "vlm", "webvoyager"):
            if name in self.cfg.judges:
                return name
        return None

    # ---------------------------------------------------------------- submit
    def _submit(self, spec: EpisodeSpec, retries: int = 0) -> None:
        """To the least-loaded routable pool; with none routable (all probing), the episode waits."""
        live = [i for i, ok in enumerate(self.routable) if ok]
        if not live:
            self.waiting.append((spec, retries))
            return
        pool = min(live, key=lambda i: (self.load[i], self.sent[i]))
        self.sent[pool] += 1
        summary_ref, traj_ref = self.res.pools[pool].run.options(num_returns=2).remote(spec)
        self.episodes[summary_ref] = _Episode(spec, pool, traj_ref, retries)
        self.load[pool] += 1

    def _room(self) -> bool:
        w = self.cfg.windows
        return (any(self.routable) and len(self.episodes) + len(self.waiting) < self.cfg.concurrency
                and len(self.adds) < w.judge_window and self.buffered < w.sink_window)

    # ---------------------------------------------------------------- dead pools
    def _suspect(self, pool: int) -> None:
        """The pool's process died: send it nothing until a probe shows it restarted."""
        if self.routable[pool]:
            self.routable[pool] = False
            self.probes[self.res.pools[pool].ready.remote()] = _Probe(pool)

    def _probe_done(self, ref: Any) -> None:
        import ray
        from ray.exceptions import ActorUnavailableError, ActorUnschedulableError, RayActorError

        probe = self.probes.pop(ref)
        try:
            ray.get(ref)
        except ActorUnavailableError:  # it reached the dying process: ask the restarted one
            if probe.tries < 20:
                self.probes[self.res.pools[probe.pool].ready.remote()] = _Probe(probe.pool, probe.started,
                                                                                  probe.tries + 1)
            else:
                self._bury(probe.pool)
            return
        except (RayActorError, ActorUnschedulableError):  # past its restarts, or its node is gone
            self._bury(probe.pool)
            return
        self.routable[probe.pool] = True
        while self.waiting and any(self.routable):
            self._submit(*self.waiting.popleft())

    def _bury(self, pool: int) -> None:
        self.dead.add(pool)
        self.stats.dead_pools = len(self.dead)
        if len(self.dead) == len(self.res.pools):
            lost = len(self.waiting) + len(self.episodes)
            raise AllPoolsDead(
                f"all {len(self.res.pools)} browser pools died (each restarted up to "
                f"{self.cfg.faults.actor_restarts} times); {lost} episodes unfinished. What was collected is "
                f"committed: rerun with --resume once the cause is fixed")

    def _to_sink(self, traj_ref: Any, tid: str, ep: _Episode | None = None,
                 summary: EpisodeSummary | None = None) -> None:
        res = self.res
        vrefs = [j.score.remote(traj_ref) for j in res.judges]
        parts = list(vrefs)
        if res.curator is not None:
            parts.append(res.curator.curate.remote(traj_ref, *vrefs))
        ref = res.sink.add.remote(traj_ref, res.curator is not None, *parts)
        self.adds[ref] = tid
        if ep is not None and summary is not None:
            self.sinking[ref] = (ep, summary)

    # ---------------------------------------------------------------- results
    def _episode_done(self, ref: Any) -> None:
        import ray
        from ray.exceptions import ActorUnschedulableError, ObjectLostError, RayActorError, RayTaskError

        ep = self.episodes.pop(ref)
        self.load[ep.pool] -= 1
        try:
            summary: EpisodeSummary = ray.get(ref)
        except (RayActorError, ActorUnschedulableError, ObjectLostError) as e:
            self._suspect(ep.pool)
            if ep.retries < self.cfg.faults.actor_retries:
                self.stats.actor_retries += 1
                self._submit(ep.spec, ep.retries + 1)
                return
            summary, ep.traj_ref = self._record_lost(ep, f"browser actor died {ep.retries + 1} times: "
                                                         f"{type(e).__name__}", "actor_died")
        except RayTaskError as e:  # the actor raised outside the episode boundary: record it, keep going
            cause = getattr(e, "cause", e)
            summary, ep.traj_ref = self._record_lost(ep, f"{type(cause).__name__}: {cause}"[:2000], "actor_error")
        self._count(summary)
        self._to_sink(ep.traj_ref, summary.traj_id, ep, summary)

    def _count(self, summary: EpisodeSummary, k: int = 1) -> None:
        """Count a finished episode in (k=1), or back out (k=-1: its trajectory was lost, it runs again)."""
        s = self.stats
        s.episodes += k
        s.steps += k * summary.steps
        s.crashes += k * summary.crashes
        s.statuses[summary.status] = s.statuses.get(summary.status, 0) + k
        if summary.node:
            s.nodes[summary.node] = s.nodes.get(summary.node, 0) + k

    def _overdue(self) -> None:
        """The driver's own deadline: an episode whose actor never answers (a hung process) is
        cancelled and recorded as an error, so the run cannot wait forever."""
        import ray

        f = self.cfg.faults
        limit = f.episode_timeout_s * f.max_attempts + 120.0
        now = time.monotonic()
        for ref, ep in list(self.episodes.items()):
            if now - ep.started > limit:
                self.episodes.pop(ref)
                self.load[ep.pool] -= 1
                ray.cancel(ref, force=False)
                summary, traj_ref = self._record_lost(ep, f"no result from the browser actor within {limit:.0f}s",
                                                      "driver_deadline")
                self._count(summary)
                self._to_sink(traj_ref, summary.traj_id)
        for ref, probe in list(self.probes.items()):  # a restart that never comes back counts as dead
            if now - probe.started > limit:
                self.probes.pop(ref)
                self._bury(probe.pool)

    def _record_lost(self, ep: _Episode, error: str, reason: str) -> tuple[EpisodeSummary, Any]:
        """An episode no actor could finish still gets its record (status error): its summary and
        the object reference of its trajectory."""
        import ray

        from actors.episode import summarize

        label = self.res.policy_label
        traj = Trajectory(traj_id=traj_id(ep.spec.task.task_id, label, ep.spec.seed, ep.spec.attempt),
                          task=ep.spec.task, policy=label, seed=ep.spec.seed, attempt=ep.spec.attempt,
                          status="error", end_reason=reason, error=error)
        return summarize(traj, 0, 0.0), ray.put(traj)

    def _add_done(self, ref: Any) -> None:
        import ray

        self.adds.pop(ref)
        again = self.sinking.pop(ref, None)
        try:
            out = ray.get(ref)
        except Exception as e:
            if again is None or not _lost_object(e) or again[0].retries >= self.cfg.faults.actor_retries:
                raise
            # the trajectory was on a node that died before the judges read it: nothing was added, run it again
            self._count(again[1], -1)
            self.stats.actor_retries += 1
            self._submit(again[0].spec, again[0].retries + 1)
            return
        self.buffered += 1 - len(out["committed"])
        self.stats.committed += len(out["committed"])
        self.stats.examples += out["examples"]
        self.stats.curation_errors += int(out.get("curation_error", False))
        for name, csr in out["csr"].items():
            self.stats.csr.setdefault(name, JudgeTally()).add(csr)

    def _flush_done(self, ref: Any) -> None:
        import ray

        self.flushes.remove(ref)
        n = len(ray.get(ref))
        self.buffered -= n
        self.stats.committed += n

    # ---------------------------------------------------------------- loop
    def _report(self) -> None:
        s = self.stats
        tally = s.csr.get(self.primary) if self.primary else None
        csr = tally.csr() if tally else None
        self.progress.update(done=s.episodes, inflight=len(self.episodes), steps=s.steps, csr=csr,
                             errors=s.statuses.get("error", 0), committed=s.committed)

    def run(self, specs: Iterator[EpisodeSpec]) -> RunStats:
        import ray

        t0, last_flush = time.monotonic(), time.monotonic()
        pending = iter(specs)
        exhausted = False
        try:
            while True:
                while not exhausted and self._room():
                    spec = next(pending, None)
                    if spec is None:
                        exhausted = True
                        break
                    self._submit(spec)
                refs = [*self.episodes, *self.adds, *self.flushes, *self.probes]
                if not refs:
                    break
                ready, _ = ray.wait(refs, num_returns=1, timeout=1.0)
                for ref in ready:
                    if ref in self.episodes:
                        self._episode_done(ref)
                    elif ref in self.adds:
                        self._add_done(ref)
                    elif ref in self.probes:
                        self._probe_done(ref)
                    else:
                        self._flush_done(ref)
                self._overdue()
                self._adopt()
                stalled = self.buffered >= self.cfg.windows.sink_window or (exhausted and not self.episodes
                                                                             and not self.adds)
                if self.buffered > 0 and not self.flushes and (
                        stalled or time.monotonic() - last_flush >= self.cfg.windows.sink_flush_s):
                    self.flushes.append(self.res.sink.flush.remote())
                    last_flush = time.monotonic()
                self._report()
        except AllPoolsDead:
            self._drain()  # commit what was collected before the run stops
            raise
        finally:
            self.stats.wall_s = time.monotonic() - t0
            if self.grower is not None:
                self.grower.close()
        if self.buffered:
            self._flush_done_sync()
        self._report()
        return self.stats

    def _adopt(self) -> None:
        """Pools of nodes that joined mid-run: routable from now on, and handed the episodes waiting."""
        for node, pools in self.grower.poll() if self.grower is not None else []:
            for pool in pools:
                self.res.pools.append(pool)
                self.load.append(0)
                self.sent.append(0)
                self.routable.append(True)
            print(f"rollwright: node {node.ip} joined the run with {len(pools)} browser pool(s)", file=sys.stderr,
                  flush=True)
        while self.waiting and any(self.routable):
            self._submit(*self.waiting.popleft())

    def _drain(self) -> None:
        """Wait for what is on its way to the sink (judges, curator) and commit it."""
        import ray

        for ref in list(self.adds):
            try:
                ray.wait([ref], timeout=120)
                self._add_done(ref)
            except Exception:  # its judge or the sink died too: nothing more to save of it
                self.adds.pop(ref, None)
        for ref in list(self.flushes):
            ray.wait([ref], timeout=120)
            self._flush_done(ref)
        if self.buffered:
            self._flush_done_sync()

    def _flush_done_sync(self) -> None:
        import ray

        n = len(ray.get(self.res.sink.flush.remote(), timeout=300))
        self.buffered -= n
        self.stats.committed += n


def _lost_object(e: BaseException) -> bool:
    """Ray's error for an object whose only copy died with its node (maybe as a task's cause)."""
    from ray.exceptions import ObjectLostError

    return isinstance(e, ObjectLostError) or isinstance(getattr(e, "cause", None), ObjectLostError)
