"""ServerPool over real scripted servers: sticky per key, least-loaded for new keys, failover when one dies."""

import asyncio

import pytest

from policies.client import ChatClient
from policies.errors import ServerUnavailable
from policies.pool import ServerPool
from tests.support.scripted_llm import ScriptedLLM

MSG = [{"role": "user", "content": "hi"}]


class Tagged(ScriptedLLM):
    """A scripted server that replies with its own name and can hold requests open."""

    def __init__(self, name: str, pause_s: float = 0.0):
        super().__init__(name)
        self.pause_s = pause_s

    async def _chat(self, request):
        if self.pause_s:
            await asyncio.sleep(self.pause_s)
        return await super()._chat(request)


async def test_a_trajectory_sticks_to_one_server_and_new_ones_spread():
    with Tagged("a") as a, Tagged("b") as b, Tagged("c") as c:
        pool = ServerPool([ChatClient(s.url, "m") for s in (a, b, c)])
        first = {}
        for key in [f"traj-{i}" for i in range(6)]:
            first[key] = (await pool.chat(key, MSG)).text
        assert sorted(first.values()) == ["a", "a", "b", "b", "c", "c"]  # idle servers share new keys evenly
        for _ in range(3):  # later steps go where the first went
            for key, server in first.items():
                assert (await pool.chat(key, MSG, max_tokens=8)).text == server
        pool.release("traj-0")
        assert "traj-0" not in pool._sticky and sum(pool._keys_on) == 5
        await pool.aclose()


async def test_new_keys_go_to_the_server_with_fewest_requests_in_flight():
    with Tagged("slow", pause_s=0.5) as slow, Tagged("fast") as fast:
        pool = ServerPool([ChatClient(slow.url, "m"), ChatClient(fast.url, "m")])
        busy = [asyncio.ensure_future(pool.clients[0].chat(MSG)) for _ in range(3)]  # load the first server
        await asyncio.sleep(0.05)
        replies = [(await pool.chat(f"new-{i}", MSG)).text for i in range(3)]
        assert replies == ["fast", "fast", "fast"]
        await asyncio.gather(*busy)
        await pool.aclose()


async def test_a_dead_server_is_benched_and_its_keys_move():
    with Tagged("a") as a:
        dead = ChatClient("http://127.0.0.1:9", "m", max_retries=0)
        pool = ServerPool([dead, ChatClient(a.url, "m")], cooldown_s=60)
        pool._sticky["t1"] = 0  # t1 was on the server that died
        pool._keys_on[0] += 1
        assert (await pool.chat("t1", MSG)).text == "a"
        assert pool.server_for("t1") == 1 and pool.server_for("t2") == 1  # benched: nothing new goes there
        await pool.aclose()


async def test_all_servers_down_is_one_clear_error():
    pool = ServerPool([ChatClient("http://127.0.0.1:9", "m", max_retries=0),
                       ChatClient("http://127.0.0.1:7", "m", max_retries=0)])
    with pytest.raises(ServerUnavailable):
        await pool.chat("t", MSG)
    await pool.aclose()


def test_key_map_is_bounded():
    pool = ServerPool([ChatClient("http://127.0.0.1:9", "m"), ChatClient("http://127.0.0.1:7", "m")], max_keys=10)
    for i in range(100):
        pool.server_for(f"k{i}")
    assert len(pool._sticky) == 10 and sum(pool._keys_on) == 10
