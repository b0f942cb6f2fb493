"""Faults: browser crashes retried as attempt + 1, dead actors restarted, bot checks, deadlines."""

from __future__ import annotations

import pytest

from actors.pipeline import collect
from rollwright.config import CollectConfig
from rollwright.store import RunStore

POLICY = "tests.actors.support:make_policy"


def _run(site, out, tasks, options=None, **kw):
    base = dict(tasks="walk", policy=POLICY, out=str(out), concurrency=2, per_pool=2, progress="off", max_steps=8,
                policy_options=options or {})
    base.update(kw)
    summary = collect(CollectConfig(**base), sites_info=site.info(), tasks=tasks)
    return summary, {t.task.task_id: t for t in RunStore(str(out)).iter_records("trajectories")}


@pytest.mark.slow
def test_browser_crash_retries_episode_as_next_attempt(ray_session, walk_site, tmp_path):
    tasks = walk_site.tasks(4, pages=3)
    summary, trajs = _run(walk_site, tmp_path / "r", tasks, {"crash_at": 1, "marker": str(tmp_path / "crash")})
    assert sorted(trajs) == [t.task_id for t in tasks]  # one record per task, none lost, none twice
    assert all(t.status == "stopped" for t in trajs.values())
    assert summary["crashes"] >= 1 and any(t.attempt == 1 for t in trajs.values())


@pytest.mark.slow
def test_crash_after_last_attempt_records_error(ray_session, walk_site, tmp_path):
    tasks = walk_site.tasks(2, pages=3)
    summary, trajs = _run(walk_site, tmp_path / "r", tasks, {"crash_at": 1, "marker": str(tmp_path / "crash")},
                          concurrency=1, per_pool=1, faults={"max_attempts": 1})
    statuses = sorted((t.status, t.end_reason) for t in trajs.values())
    assert statuses == [("error", "crash"), ("stopped", "stop")]
    assert "crash" in next(t.error for t in trajs.values() if t.status == "error")


@pytest.mark.slow
def test_dead_actor_is_restarted_and_its_episodes_retried(ray_session, walk_site, tmp_path):
    tasks = walk_site.tasks(4, pages=2)
    summary, trajs = _run(walk_site, tmp_path / "r", tasks, {"die_at": 1, "marker": str(tmp_path / "die")})
    assert sorted(trajs) == [t.task_id for t in tasks]
    assert all(t.status == "stopped" and t.attempt == 0 for t in trajs.values())
    assert summary["actor_retries"] >= 1


@pytest.mark.slow
def test_botcheck_ends_blocked_and_deadlines_end_in_error(ray_session, walk_site, tmp_path):
    bot = walk_site.tasks(1, path="/bot")
    _, trajs = _run(walk_site, tmp_path / "b", bot, faults={"blocked_after": 2})
    (t,) = trajs.values()
    assert (t.status, t.end_reason) == ("blocked", "botcheck")

    slow = walk_site.tasks(2, pages=20)
    _, trajs = _run(walk_site, tmp_path / "s", slow[:1], {"delay_s": 1.5}, faults={"step_timeout_s": 0.5})
    (t,) = trajs.values()
    assert t.status == "error" and "took longer" in t.error
    _, trajs = _run(walk_site, tmp_path / "e", slow[1:], {"delay_s": 0.3}, max_steps=30,
                    faults={"episode_timeout_s": 1.5})
    (t,) = trajs.values()
    assert (t.status, t.end_reason) == ("error", "episode_timeout")
