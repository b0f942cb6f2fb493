"""The llm and vlm judges over real HTTP, against the scripted LLM server (TEST DOUBLE for a capable LLM)."""

import json

from judge.base import JudgeInputs
from judge.registry import make_judge
from policies.client import ChatClient
from tests.judge.helpers import step, task
from tests.support.scripted_llm import ScriptedLLM

GOOD = ('The URL says New Orleans and 2027-02-08; no guest count; a results page.\n'
        '{"location": {"ground_truth": "New Orleans", "agent_state": "New Orleans", "matching": true}, '
        '"start_date": {"agent_state": "Feb 8", "matching": "True"}, "guests": {"matching": "False"}, '
        '"made_selection": {"matching": false}}')
PAGE = step(0, "click [3]", url="http://harborlinehotels.test/find-hotels/?query=New+Orleans&arrivalDate=2027-02-08",
            tree="[1] [heading] [Hotels in New Orleans]\n[3] [link] [Harbor Inn]")


def _judge(llm, name="llm", **kw):
    return make_judge(name, client=ChatClient(llm.url, model="scripted", max_retries=0), **kw)


async def test_llm_judge_reads_the_answer_and_computes_csr():
    with ScriptedLLM(GOOD) as llm:
        v = await _judge(llm).judge(task(), PAGE, [])
    assert v.status == "judged" and v.csr == 0.5
    assert [c.matching for c in v.constraints] == [True, True, False, False]
    body = llm.requests[0]
    user = body["messages"][-1]["content"]
    assert "arrivalDate=2027-02-08" in user and "Hotels in New Orleans" in user and "guests: 3" in user
    assert "PREVIOUS ACTIONS" not in user  # the default inputs leave the history out


async def test_unparseable_answer_is_retried_then_read():
    with ScriptedLLM(["I think it is fine.", "still no json", GOOD]) as llm:
        v = await _judge(llm, retries=2).judge(task(), PAGE, [])
    assert v.status == "judged" and v.csr == 0.5 and len(llm.requests) == 3
    assert "only the JSON" in llm.requests[1]["messages"][-1]["content"]


async def test_judge_that_keeps_failing_is_unjudged_never_zero():
    with ScriptedLLM(lambda body: "no idea, sorry") as llm:
        v = await _judge(llm, retries=1).judge(task(), PAGE, [])
    assert v.status == "unjudged" and v.csr is None and "unreadable" in v.error and len(llm.requests) == 2
    assert all(c.matching is None for c in v.constraints)


async def test_server_error_is_unjudged():
    with ScriptedLLM(lambda body: (500, {"error": "boom"})) as llm:
        v = await _judge(llm).judge(task(), PAGE, [])
    assert v.status == "unjudged" and v.csr is None and "judge LLM failed" in v.error


async def test_vlm_sends_the_screenshot_as_an_image_part_and_url():
    png = b"\x89PNG\r\n\x1a\n" + b"0" * 32
    shot = PAGE.model_copy(update={"screenshot": png})
    with ScriptedLLM(GOOD) as llm:
        v = await _judge(llm, "vlm").judge(task(), shot, [])
    assert v.judge == "vlm" and v.csr == 0.5
    content = llm.requests[0]["messages"][-1]["content"]
    kinds = [p["type"] for p in content]
    assert "image_url" in kinds and content[kinds.index("image_url")]["image_url"]["url"].startswith("data:image/png")
    text = " ".join(p.get("text", "") for p in content)
    assert "arrivalDate" in text and "Hotels in New Orleans" not in text  # screenshot + URL, no tree


async def test_vlm_without_screenshot_is_unjudged_without_a_call():
    with ScriptedLLM(GOOD) as llm:
        v = await _judge(llm, "vlm").judge(task(), PAGE, [])
    assert v.status == "unjudged" and "screenshot" in v.error and llm.requests == []


async def test_inputs_ablation_controls_what_the_judge_sees():
    hist = [step(0, "type [5] [New Orleans]"), step(1, "click [9]")]
    png = b"\x89PNG\r\n\x1a\n0000"
    shot = PAGE.model_copy(update={"screenshot": png, "t": 2})
    with ScriptedLLM(GOOD) as llm:
        j = _judge(llm, "vlm", inputs="screenshot+url+history")
        await j.judge(task(), shot, hist)
        j2 = _judge(llm, "vlm", inputs=JudgeInputs.parse("screenshot"))
        await j2.judge(task(), shot, hist)
    with_hist = json.dumps(llm.requests[0]["messages"])
    bare = json.dumps(llm.requests[1]["messages"])
    assert "type [5] [New Orleans]" in with_hist and "arrivalDate" in with_hist
    assert "type [5]" not in bare and "arrivalDate" not in bare
    assert j.name == "vlm@screenshot+url+history" and j2.name == "vlm@screenshot"
