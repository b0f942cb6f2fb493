"""The episode loop on real Chromium (webenv) and a real page server: a scripted teacher that reads the
real tree's ids, and the tiny random model behind `transformers serve`."""

import re

import pytest

from policies.client import ChatClient
from policies.episode import run_episode
from policies.student_prompt import ACTION_PHRASE
from policies.teacher import LLMTeacher
from rollwright.schema import Task
from tests.support.scripted_llm import ScriptedLLM


def task(base: str) -> Task:
    return Task(task_id="browser-lumiere", site="staylane", start_url=f"{base}/index.html",
                intent="On StayLane, open the page of Hotel Lumiere in Paris.")


def reader(body: dict) -> str:
    """A scripted teacher that acts on the ids it finds in the tree it was sent."""
    tree = body["messages"][-1]["content"].split("ACCESSIBILITY TREE:\n", 1)[1]

    def find(role, name):
        m = re.search(rf"^\[(\w+)\] \[{role}\] \[{name}", tree, re.M)
        return m and m.group(1)

    if find("heading", "Hotel Lumiere"):
        action = "stop [Hotel Lumiere]"
    elif (link := find("link", "Hotel Lumiere")):
        action = f"click [{link}]"
    else:
        action = f"type [{find('textbox', 'Where are you going')}] [Paris]"
    return f"Reading the page.\n{ACTION_PHRASE}:\n```{action}```"


async def session_for(browser, url):
    from webenv import UrlPolicy

    return await browser.new_session(url, policy=UrlPolicy.offline(["staylane.test"]))


async def test_scripted_teacher_books_through_real_pages(browser, page_server):
    t = task(page_server)
    with ScriptedLLM(reader) as llm:
        client = ChatClient(llm.url, "reader")
        session = await session_for(browser, t.start_url)
        try:
            traj = await run_episode(session, LLMTeacher(client), t, screenshots="final", max_steps=6)
        finally:
            await session.close()
        await client.aclose()
    assert (traj.status, traj.answer) == ("stopped", "Hotel Lumiere"), (traj.error, [s.action for s in traj.steps])
    assert [s.action.split(" ")[0] for s in traj.steps] == ["type", "click", "stop"]
    assert "q=Paris" in traj.steps[1].url and traj.steps[2].url.endswith("/lumiere.html")
    assert traj.steps[-1].screenshot[:4] == b"\x89PNG" and traj.steps[0].screenshot is None
    assert traj.steps[0].tabs and traj.steps[0].tabs[0].active


@pytest.mark.slow
async def test_tiny_model_teacher_on_a_real_page_records_what_it_could_not_parse(browser, page_server, hf_server,
                                                                                 tiny_model):
    t = task(page_server)
    client = hf_server.client(timeout_s=60)
    teacher = LLMTeacher(client, context_tokens=2048, max_tokens=16, tokenizer=str(tiny_model))
    session = await session_for(browser, t.start_url)
    try:
        traj = await run_episode(session, teacher, t, max_steps=3)
    finally:
        await session.close()
    await client.aclose()
    # the few-shot prompt does not fit 2k tokens of this tokenizer: the budget must drop demos, not overflow
    assert traj.end_reason != "context_exceeded", traj.error
    assert traj.steps and traj.end_reason in ("parse_errors", "max_steps", "repeated_action", "stop"), traj.error
    assert "Where are you going" in traj.steps[0].axtree
    asked = [s for s in traj.steps if s.action or s.parse_error]
    assert asked and all(s.llm_tokens > 0 for s in asked)
    for s in traj.steps:  # every step either acted or says why it could not (the terminal step aside)
        assert bool(s.action) != bool(s.parse_error) or (not s.action and s is traj.steps[-1])
    if traj.end_reason == "parse_errors":
        assert all(s.parse_error for s in traj.steps[-3:]) and "unparseable" in traj.error
