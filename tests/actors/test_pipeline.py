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
def test_collect_commits_every_episode_once_and_resume_skips_them(ray_session, walk_site, tmp_path):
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
    from actors.errors import RunExists

    with pytest.raises(RunExists):  # reusing a run folder needs --resume
        collect(_cfg(tmp_path / "run"), sites_info=walk_site.info(), tasks=tasks)
    again = collect(_cfg(tmp_path / "run", episodes_per_task=2, resume=True), sites_info=walk_site.info(), tasks=tasks)
    assert again["skipped_resume"] == 10 and again["episodes"] == 0 and again["total_committed"] == 10
