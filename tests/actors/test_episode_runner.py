"""The episode runner without Ray: Chromium is recycled after N episodes, with no episode lost."""

from __future__ import annotations

import asyncio

from actors.episode import EpisodeRunner
from actors.specs import EpisodeSpec, PolicySpec, PoolSpec
from tests.actors.support import make_policy


async def test_browser_is_recycled_between_episodes_without_losing_any(walk_site):
    info = walk_site.info()
    spec = PoolSpec(policy=PolicySpec(kind="walk"), host_map=info["host_map"], hosts=info["hosts"], recycle_after=3)
    runner = EpisodeRunner(spec, make_policy())
    await runner.start()
    first_pid = runner.browser.pid
    try:
        done = await asyncio.gather(*(runner.run(EpisodeSpec(task=t)) for t in walk_site.tasks(7, pages=1)))
    finally:
        pid = runner.browser.pid
        await runner.close()
    assert [t.status for t, _ in done] == ["stopped"] * 7 and all(t.attempt == 0 for t, _ in done)
    assert runner.recycled == 2 and runner.crashes == 0 and pid != first_pid
