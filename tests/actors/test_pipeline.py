"""The streaming pipeline end to end: real Ray actors, real Chromium, a real site."""

from __future__ import annotations

import pytest

from actors.pipeline import collect
from rollwright.config import CollectConfig
from rollwright.schema import traj_id
from rollwright.store import RunStore

POLICY = "tests.actors.support:make_policy"


def _cfg(out, **kw):
    base = dict(tasks="walk", policy=POLICY, out=str(out), concurrency=4, per_pool=4, progress="off", max_steps=10)
    base.update(kw)
    return CollectConfig(**base)


@pytest.mark.slow
def test_collect_commits_every_episode_once(ray_session, walk_site, tmp_path):
    tasks = walk_site.tasks(5, pages=3)
    out = collect(_cfg(tmp_path / "run", episodes_per_task=2, windows={"sink_batch_rows": 3}),
                  sites_info=walk_site.info(), tasks=tasks)
    store = RunStore(str(tmp_path / "run"))
    trajs = list(store.iter_records("trajectories"))
    assert len(trajs) == 10 and out["committed"] == 10
    assert {t.traj_id for t in trajs} == {traj_id(t.task_id, "walk", s, 0) for t in tasks for s in (0, 1)}
    assert all(t.status == "stopped" and t.answer == "done" for t in trajs)
    assert all([s.action.split(" ")[0] for s in t.steps] == ["click", "click", "click", "stop"] for t in trajs)
    assert all(len(t.steps) == 4 and t.steps[-1].url.endswith("/p/3?pages=3") for t in trajs)
    assert len(store.shards("trajectories")) >= 4  # batches of 3 rows: the sink really batched
    assert store.summary()["collect"]["steps"] == 40


@pytest.mark.slow
def test_resume_skips_committed_and_refuses_reuse_without_flag(ray_session, walk_site, tmp_path):
    from actors.errors import RunExists

    tasks = walk_site.tasks(4, pages=1)
    collect(_cfg(tmp_path / "r", limit=2), sites_info=walk_site.info(), tasks=tasks)
    with pytest.raises(RunExists):
        collect(_cfg(tmp_path / "r"), sites_info=walk_site.info(), tasks=tasks)
    out = collect(_cfg(tmp_path / "r", resume=True), sites_info=walk_site.info(), tasks=tasks)
    assert out["skipped_resume"] == 2 and out["episodes"] == 2
    ids = [t.traj_id for t in RunStore(str(tmp_path / "r")).iter_records("trajectories")]
    assert sorted(ids) == sorted({traj_id(t.task_id, "walk", 0, 0) for t in tasks})
