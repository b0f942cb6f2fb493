"""A reply that did not parse is not asked for again the same way: the next request samples.

Through the scripted HTTP server (a TEST DOUBLE for a model: tests/support/scripted_llm.py), so what is
checked is what goes over the wire: temperature, top_p and seed of each request of an episode."""

from __future__ import annotations

from types import SimpleNamespace

from policies.base import EpisodeContext, current_episode
from policies.client import ChatClient
from policies.student import StudentPolicy
from rollwright.schema import Step, Task
from tests.support.scripted_llm import ScriptedLLM

TASK = Task(task_id="t", site="s", start_url="http://127.0.0.1:1/", intent="Find a hotel in Lisbon",
            difficulty="easy", constraints=[], source="test")
OBS = SimpleNamespace(url="http://127.0.0.1:1/", axtree="[1] [textbox] [Destination]\n[2] [button] [Search]")


async def test_the_step_after_a_parse_error_samples_with_a_seed_of_its_own():
    seen: list[dict] = []

    def reply(body: dict) -> str:
        seen.append(body)
        return "I am not sure what to do." if len(seen) == 1 else "Search now.\nIn summary, the next action I " \
            "will perform is:\n```click [2]```"

    with ScriptedLLM(reply) as llm:
        policy = StudentPolicy(ChatClient(llm.url, model="scripted"), prompt_tokens=400, max_tokens=48)
        token = current_episode.set(EpisodeContext("traj", seed=3, t=0))
        try:
            first = await policy.act(TASK, OBS, [])
            failed = Step(t=0, url=OBS.url, axtree=OBS.axtree, reasoning=first.reasoning, parse_error=first.parse_error)
            current_episode.set(EpisodeContext("traj", seed=3, t=1))
            second = await policy.act(TASK, OBS, [failed])
            current_episode.set(EpisodeContext("traj", seed=3, t=2))
            done = Step(t=1, url=OBS.url, axtree=OBS.axtree, action=second.action)
            third = await policy.act(TASK, OBS, [failed, done])
        finally:
            current_episode.reset(token)
    assert first.action is None and first.parse_error
    assert second.action == "click [2]" and third.action == "click [2]"
    assert seen[0]["temperature"] == 0.0  # greedy first
    assert seen[1]["temperature"] == 0.7 and seen[1]["top_p"] <= 0.95  # the retry samples
    assert seen[1]["seed"] != seen[0]["seed"] + 1  # not the step seed a greedy retry would get
    assert seen[2]["temperature"] == 0.0  # after a good reply, greedy again
    assert seen[0]["messages"] == seen[1]["messages"]  # same page, same prompt: only the sampling differs
