"""The episode loop with LLM policies over real HTTP servers and the in-memory site double."""

import pytest

from policies.client import ChatClient
from policies.episode import run_episode
from policies.pool import ServerPool
from policies.student import StudentPolicy
from policies.student_prompt import ACTION_PHRASE, student_messages
from policies.teacher import LLMTeacher
from rollwright.schema import PageState, Task, traj_id
from tests.policies.memory_site import BrowserCrashed, MemorySession
from tests.support.scripted_llm import ScriptedLLM

TASK = Task(task_id="t-lumiere", site="staylane", start_url="http://staylane.test/",
            intent="On StayLane, open Hotel Lumiere in Paris.")


def say(action: str, why: str = "Looking at the page.") -> str:
    return f"{why}\n{ACTION_PHRASE}:\n```{action}```"


async def episode(replies, **kw):
    with ScriptedLLM(replies) as llm:
        async with ChatClient(llm.url, "teacher-x", backoff_s=0.01) as client:
            session = MemorySession()
            traj = await run_episode(session, LLMTeacher(client), TASK, **kw)
        return traj, session, llm.requests


async def test_a_successful_episode_records_every_step():
    traj, session, reqs = await episode([say("type [1] [Paris]", "The search box is empty."),
                                         say("click [11]", "Hotel Lumiere is listed."),
                                         say("stop [found it]", "This is its page.")])
    assert (traj.status, traj.end_reason, traj.answer) == ("stopped", "stop", "found it")
    assert traj.traj_id == traj_id(TASK.task_id, "llm:teacher-x", 0, 0) and traj.policy == "llm:teacher-x"
    assert [s.action for s in traj.steps] == ["type [1] [Paris]", "click [11]", "stop [found it]"]
    assert [s.reasoning for s in traj.steps] == ["The search box is empty.", "Hotel Lumiere is listed.",
                                                 "This is its page."]
    assert [s.url for s in traj.steps] == ["http://staylane.test/", "http://staylane.test/search?q=Paris",
                                           "http://staylane.test/hotel/lumiere"]
    assert session.actions == ["type [1] [Paris]", "click [11]"]  # stop is recorded, not executed
    assert all(s.llm_tokens > 0 and s.parse_error is None for s in traj.steps)
    assert traj.steps[1].tabs[0].title == "Hotels in Paris"
    # what the teacher saw at the last step: its history, the URL and the page
    last = reqs[-1]["messages"][-1]["content"]  # the step itself: the demonstrations come before it as turns
    assert "1. type [1] [Paris]" in last and "2. click [11]" in last and "reasoning: Hotel Lumiere is listed." in last
    assert "URL: http://staylane.test/hotel/lumiere" in last and "[21] [button] [Reserve]" in last
    assert reqs[0]["messages"][0]["content"] == reqs[-1]["messages"][0]["content"]  # a cacheable prefix


async def test_three_unparseable_replies_end_the_episode_and_each_is_recorded():
    traj, session, _ = await episode(["no idea", say("press [2]"), "```click [2]\nclick [3]```", say("click [2]")])
    assert (traj.status, traj.end_reason) == ("error", "parse_errors")
    assert len(traj.steps) == 3 and all(s.parse_error and not s.action for s in traj.steps)
    assert "unknown action 'press'" in traj.steps[1].parse_error
    assert traj.steps[0].reasoning == "no idea"  # the raw reply is kept
    assert session.actions == []


async def test_a_good_reply_resets_the_parse_error_count():
    traj, _, _ = await episode(["junk", "junk", say("click [3]"), "junk", "junk", say("stop []")])
    assert traj.status == "stopped" and sum(bool(s.parse_error) for s in traj.steps) == 4


async def test_the_same_action_three_times_ends_the_episode_with_the_final_page():
    traj, session, _ = await episode([say("click [3]")] * 5)
    assert (traj.status, traj.end_reason) == ("max_steps", "repeated_action")
    assert session.actions == ["click [3]"] * 3
    assert [s.action for s in traj.steps] == ["click [3]"] * 3 + [""]  # a terminal step holds the last page
    assert traj.steps[-1].url == "http://staylane.test/deals"


async def test_a_repeated_action_that_changes_the_page_is_progress():
    # a guest stepper needs the same "+" pressed again and again: each press changes the page
    traj, session, _ = await episode([say("click [4]")] * 4 + [say("stop [four more guests]")])
    assert (traj.status, traj.end_reason) == ("stopped", "stop")
    assert session.actions == ["click [4]"] * 4 and "[5] [StaticText] [5 guests]" in traj.steps[-1].axtree


async def test_max_steps_records_the_page_the_last_action_produced():
    traj, session, _ = await episode([say("click [3]"), say("go_back")] * 5, max_steps=4)
    assert (traj.status, traj.end_reason) == ("max_steps", "max_steps")
    assert len(session.actions) == 4 and [s.t for s in traj.steps] == [0, 1, 2, 3, 4]
    assert traj.steps[-1].action == ""


async def test_action_errors_and_page_exceptions_are_recorded_and_shown_to_the_teacher():
    traj, _, reqs = await episode([say("click [77]"), say("click [98]"), say("stop []")])
    assert traj.status == "stopped"
    assert "no element with id [77]" in traj.steps[0].action_error
    assert traj.steps[1].action_error == "RuntimeError: the widget threw"
    assert "1. click [77]  (failed: no element with id [77]" in reqs[1]["messages"][-1]["content"]


async def test_a_browser_crash_propagates():
    with pytest.raises(BrowserCrashed):
        await episode([say("click [99]")])


async def test_a_dead_llm_server_ends_the_episode_and_keeps_the_steps():
    async with ChatClient("http://127.0.0.1:9", "teacher-x", max_retries=1, backoff_s=0.01) as client:
        traj = await run_episode(MemorySession(), LLMTeacher(client), TASK)
    assert (traj.status, traj.end_reason) == ("error", "server_unavailable")
    assert "unavailable after 2 attempts" in traj.error and len(traj.steps) == 1 and traj.steps[0].axtree


@pytest.mark.parametrize("mode,expect", [("none", [False] * 3), ("final", [False, False, True]),
                                         ("all", [True] * 3)])
async def test_screenshot_modes(mode, expect):
    traj, _, _ = await episode([say("click [3]"), say("go_back"), say("stop []")], screenshots=mode)
    assert [s.screenshot is not None for s in traj.steps] == expect


async def test_the_oracle_state_is_recorded_per_step_keyed_by_trajectory_id():
    asked = []

    async def oracle(key):
        asked.append(key)
        if len(asked) == 2:
            raise RuntimeError("oracle hiccup")
        return PageState(site="staylane", kind="home", facts={"n": len(asked)})

    traj, _, _ = await episode([say("click [3]"), say("go_back"), say("stop []")], oracle=oracle)
    assert asked == [traj.traj_id] * 3
    assert [s.oracle.facts["n"] if s.oracle else None for s in traj.steps] == [1, None, 3]


async def test_a_pool_keeps_a_trajectory_on_one_server():
    with ScriptedLLM(lambda b: say("click [3]")) as a, ScriptedLLM(lambda b: say("click [3]")) as b:
        pool = ServerPool([ChatClient(a.url, "m"), ChatClient(b.url, "m")])
        traj = await run_episode(MemorySession(), LLMTeacher(pool), TASK, seed=1)
        other = await run_episode(MemorySession(), LLMTeacher(pool), TASK, seed=2)
        assert traj.traj_id != other.traj_id
        assert sorted([len(a.requests), len(b.requests)]) == [3, 3]  # each episode on one server, both used
        seeds = [r["seed"] for r in a.requests + b.requests]
        assert len(set(seeds)) == 6  # sampling seed varies by episode seed and step
        await pool.aclose()


async def test_student_sends_exactly_the_fine_tuning_prompt():
    with ScriptedLLM([say("type [1] [Paris]"), say("stop []")]) as llm:
        client = ChatClient(llm.url, "student-lora")
        session = MemorySession()
        traj = await run_episode(session, StudentPolicy(client), TASK)
        assert traj.policy == "student:student-lora" and traj.status == "stopped"
        s1 = traj.steps[1]
        assert llm.requests[1]["messages"] == student_messages(TASK.intent, ["type [1] [Paris]"], s1.url, s1.axtree)
        await client.aclose()


# ---------------------------------------------------------------- real transformers serve, tiny random model
# (the teacher on it runs on real Chromium: test_episode_browser.py)
@pytest.mark.slow
async def test_student_on_a_real_tiny_model(hf_server, tiny_model):
    client = hf_server.client(timeout_s=60)
    student = StudentPolicy(client, max_tokens=16, tokenizer=str(tiny_model), tree_budget_tokens=800)
    traj = await run_episode(MemorySession(), student, TASK, max_steps=3)
    assert traj.end_reason in ("parse_errors", "max_steps", "stop", "repeated_action")
    assert all(s.llm_tokens > 0 for s in traj.steps if s.action or s.parse_error)
    await client.aclose()
