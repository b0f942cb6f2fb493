"""A run read for its report, shard by shard, never whole.

Why three passes: a trajectory's verdicts may sit in any verdict shard (a
streaming collect writes them beside their trajectories, a later `rollwright
judge` in batches of its own), and a trajectory page needs its trajectory
(large: trees, screenshots) and all its verdicts (small) together. So:

1. `light_rows` reads the small columns of every trajectory shard (ids, task,
   status, step times and token counts, no trees or screenshots) and notes
   which shard holds each trajectory;
2. `VerdictSpill` copies each verdict shard's rows, split by the trajectory
   shard their trajectory lives in, into local Arrow files;
3. `shard_records` then yields one trajectory shard with exactly its verdicts.

Memory holds one shard of each kind plus the light rows (a few hundred bytes a
trajectory), whatever the run's size.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import pyarrow as pa
import pyarrow.ipc as ipc
import pyarrow.parquet as pq

from rollwright.schema import Trajectory, Verdict, from_rows
from rollwright.store import RunStore

_LIGHT = ["traj_id", "task", "policy", "status", "end_reason", "error", "answer", "curation_error",
          "steps.list.element.t", "steps.list.element.llm_tokens", "steps.list.element.parse_error"]
_VERDICT_COLS = ["traj_id", "judge", "t", "constraints", "csr", "status", "error"]


@dataclass
class LightTraj:
    """What the list, the filters and the breakdowns need of one trajectory."""

    traj_id: str
    shard: int
    task_id: str
    site: str
    difficulty: str
    intent: str
    policy: str
    status: str
    end_reason: str
    error: str | None
    curation_error: str | None
    n_steps: int
    tokens: int
    final_t: int | None
    parse_errors: int = 0  # steps whose model reply did not parse (the student section names them)


@dataclass
class KeptPrefix:
    """The curated examples of one trajectory in one data set."""

    n: int = 0
    last_t: int = -1
    steps: set[int] = field(default_factory=set)
    relabelled_task: str | None = None


def _read_columns(store: RunStore, path: str, columns: list[str]) -> pa.Table:
    with store.fs.open_input_file(path) as f:
        return pq.ParquetFile(f).read(columns=columns)


def light_rows(store: RunStore) -> Iterator[LightTraj]:
    """Every trajectory once (the first committed copy wins), from the small columns only."""
    seen: set[str] = set()
    for k, path in enumerate(store.shards("trajectories")):
        for r in _read_columns(store, path, _LIGHT).to_pylist():
            if r["traj_id"] in seen:
                continue
            seen.add(r["traj_id"])
            task, steps = r["task"] or {}, r["steps"] or []
            yield LightTraj(
                traj_id=r["traj_id"], shard=k, task_id=task.get("task_id") or "", site=task.get("site") or "",
                difficulty=task.get("difficulty") or "-", intent=task.get("intent") or "", policy=r["policy"] or "",
                status=r["status"] or "", end_reason=r["end_reason"] or "", error=r["error"],
                curation_error=r["curation_error"], n_steps=len(steps),
                tokens=sum(int(s.get("llm_tokens") or 0) for s in steps),
                final_t=steps[-1]["t"] if steps else None,
                parse_errors=sum(1 for s in steps if s.get("parse_error")))


def kept_prefixes(store: RunStore) -> dict[str, dict[str, KeptPrefix]]:
    """{traj_id: {data set: its kept prefix}} from the examples' small columns (no prompts, no targets)."""
    out: dict[str, dict[str, KeptPrefix]] = defaultdict(dict)
    for path in store.shards("examples"):
        tab = _read_columns(store, path, ["traj_id", "task", "t", "relabelled", "dataset"])
        for r in tab.to_pylist():
            kp = out[r["traj_id"]].setdefault(r["dataset"] or "partial", KeptPrefix())
            kp.n += 1
            kp.steps.add(int(r["t"]))
            kp.last_t = max(kp.last_t, int(r["t"]))
            if r["relabelled"]:
                kp.relabelled_task = r["task"]
    return dict(out)


class VerdictSpill:
    """The run's verdicts regrouped by trajectory shard, in a local temporary folder.

    Verdicts of trajectories no shard holds go to bucket -1 (they still count in
    the judges' step totals and accuracy, as in judge.metrics.summarize)."""

    def __init__(self, store: RunStore, shard_of: dict[str, int]):
        self.dir = tempfile.mkdtemp(prefix="rw-report-")
        self.pieces: dict[int, list[str]] = defaultdict(list)
        self.judges: set[str] = set()
        for j, path in enumerate(store.shards("verdicts")):
            tab = _read_columns(store, path, _VERDICT_COLS)
            self.judges.update(tab.column("judge").unique().to_pylist())
            keys = [shard_of.get(x, -1) for x in tab.column("traj_id").to_pylist()]
            for k in sorted(set(keys)):
                part = tab if len(set(keys)) == 1 else tab.filter(pa.array([x == k for x in keys]))
                name = os.path.join(self.dir, f"{k}-{j}.arrow")
                with pa.OSFile(name, "wb") as sink, ipc.new_file(sink, part.schema) as w:
                    w.write_table(part)
                self.pieces[k].append(name)

    def verdicts(self, shard: int) -> list[Verdict]:
        rows: list[dict[str, Any]] = []
        for name in self.pieces.get(shard, []):
            with pa.memory_map(name) as src:
                rows += ipc.open_file(src).read_all().to_pylist()
        return from_rows("verdicts", rows)

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self) -> VerdictSpill:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def shard_records(store: RunStore, spill: VerdictSpill) -> Iterator[tuple[int, list[Trajectory], list[Verdict]]]:
    """(shard index, its trajectories, their verdicts), one trajectory shard at a time."""
    seen: set[str] = set()
    for k, path in enumerate(store.shards("trajectories")):
        rows = pq.read_table(path, filesystem=store.fs).to_pylist()
        trajs = [t for t in from_rows("trajectories", rows) if t.traj_id not in seen]
        del rows
        seen.update(t.traj_id for t in trajs)
        yield k, trajs, spill.verdicts(k)
