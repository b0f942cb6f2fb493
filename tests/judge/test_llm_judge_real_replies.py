"""The llm judge's prompt and re-ask against what SmolLM2-135M actually wrote (issue 22 item 5).

The reply text is copied from a run against the real model served by `transformers serve`; no model
runs here (the scripted server answers with it)."""

import pytest

from judge.answer import read_answer
from judge.base import TREE_URL
from judge.errors import AnswerUnparseable
from judge.lenient_json import loads_lenient
from judge.llm_judge import RETRY_NOTE, judge_messages
from judge.registry import make_judge
from policies.client import ChatClient
from rollwright.schema import Constraint
from tests.judge.helpers import step, task
from tests.support.scripted_llm import ScriptedLLM

# Asked with the page last, the model went on copying the tree (it had ended the prompt).
TREE_ECHO = ("[1] [RootWebArea] [StayLane \u00b7 Rooms everywhere, prices you can compare.]\n"
             "[2] [banner] [Rooms everywhere, prices you can compare.]\n[3] [link] [Check-in: Mon, Mar 8]\n"
             "[4] [statictext] [Check-out: Thu, Mar 11]\n[5] [statictext] [Travellers]\n"
             "[6] [statictext] [Amsterdam, North Holland, Netherlands]\n[12")
GOOD = ('The URL says New Orleans.\n{"location": {"ground_truth": "New Orleans", "agent_state": "New Orleans", '
        '"matching": true}, "start_date": {"matching": false}, "guests": {"matching": false}, '
        '"made_selection": {"matching": false}}')
PAGE = step(0, "click [3]", url="http://harborlinehotels.test/find-hotels/?query=New+Orleans",
            tree="[1] [heading] [Hotels in New Orleans]\n[3] [link] [Harbor Inn]")


def test_the_question_ends_with_the_answer_shape_after_the_page():
    user = judge_messages(task(), PAGE, [], TREE_URL)[-1]["content"]
    tail = user[user.index("[3] [link] [Harbor Inn]"):]
    assert "YOUR ANSWER" in tail and '"made_selection": {"ground_truth": true' in tail
    assert all(name in tail for name in ("location", "start_date", "guests", "made_selection"))


async def test_a_tree_echo_is_asked_again_without_replaying_it():
    with ScriptedLLM([TREE_ECHO, GOOD]) as llm:
        client = ChatClient(llm.url, model="scripted", max_retries=0)
        v = await make_judge("llm", client=client, retries=1).judge(task(), PAGE, [])
        await client.aclose()
    assert v.status == "judged" and v.csr == 0.25
    again = llm.requests[1]["messages"]
    assert [m["role"] for m in again] == ["system", "user"] and TREE_ECHO not in str(again)
    assert again[-1]["content"].endswith(RETRY_NOTE)
    assert again[-1]["content"].startswith(llm.requests[0]["messages"][-1]["content"])


# Asked with the answer's shape last: JSON at once, the placeholder copied, the object closed after three
# entries, cut by max_tokens (200) after a repeated entry.
CLOSED_EARLY = (
    'The JSON object is:\n{\n  "location": {\n    "ground_truth": "Kyoto",\n    "agent_state": "Kyoto",\n'
    '    "matching": true or false},\n    "start_date": {\n      "ground_truth": "2027-03-08",\n'
    '      "agent_state": "Kyoto",\n      "matching": true or false},\n    "end_date": {\n'
    '      "ground_truth": "2027-03-11",\n      "agent_state": "Kyoto",\n      "matching": true or false},\n  },\n'
    '  "adults": {\n    "ground_truth": 2,\n    "agent_state": "Kyoto",\n    "matching": true or false},\n'
    '  "adults": {\n    "ground_truth": 2,\n    "agent_state": "Kyoto",\n    "matching": true or false},')
# The re-ask of the same step: one entry whose key repeats until the cut, mid-string.
CUT_MID_OBJECT = ('The JSON object is:\n{\n  "location": {\n    "ground_truth": "Kyoto",\n    "agent_state": "Kyoto",\n'
                  '    "matching": true|false,\n' + '    "matching": true,\n' * 25 + '    "')
KYOTO = [Constraint(name="location", value="Kyoto", kind="location"),
         Constraint(name="start_date", value="2027-03-08", kind="date"),
         Constraint(name="end_date", value="2027-03-11", kind="date"),
         Constraint(name="adults", value=2, kind="count")]


def test_an_object_closed_early_is_merged_and_a_copied_placeholder_is_no_verdict():
    data = loads_lenient(CLOSED_EARLY)
    assert list(data) == ["location", "start_date", "end_date", "adults"]
    assert all(entry["matching"] is None for entry in data.values())  # "true or false" says neither
    verdicts = read_answer(CLOSED_EARLY, KYOTO)
    assert [v.matching for v in verdicts] == [False] * 4 and all("unreadable" in v.flagged for v in verdicts)


def test_an_answer_cut_inside_the_object_is_closed_and_read():
    assert loads_lenient(CUT_MID_OBJECT) == {"location": {"ground_truth": "Kyoto", "agent_state": "Kyoto",
                                                          "matching": True}}
    verdicts = read_answer(CUT_MID_OBJECT, KYOTO)
    assert verdicts[0].matching is True and [v.flagged for v in verdicts[1:]] == ["missing from the judge's answer"] * 3
    assert loads_lenient('reasoning first {"a": {"b": [1, 2], "c": "cut he') == {"a": {"b": [1, 2]}}


def test_a_set_of_lists_is_unreadable_not_a_crash():
    # ast.literal_eval raises TypeError on {[1]}: before, that escaped the judge
    with pytest.raises(AnswerUnparseable):
        loads_lenient("the page shows {[1]} and nothing else")


def test_an_object_closed_early_and_then_cut_keeps_every_entry():
    # CLOSED_EARLY as a smaller max_tokens cuts it: inside the entry written after the early close
    cut = CLOSED_EARLY[:CLOSED_EARLY.index('"agent_state": "Kyoto",\n    "matching": true or false},\n  "adults"') + 20]
    data = loads_lenient(cut)
    assert list(data) == ["location", "start_date", "end_date", "adults"] and data["adults"] == {"ground_truth": 2}


# max_tokens 128 on the first step of a scripted run: cut inside a copied placeholder, in the third entry.
CUT_IN_A_VALUE = (
    'The JSON object is:\n{\n  "location": {\n    "ground_truth": "Kyoto",\n    "agent_state": "Kyoto",\n'
    '    "matching": true or false},\n    "start_date": {\n      "ground_truth": "2027-03-08",\n'
    '      "agent_state": "Kyoto",\n      "matching": true or false},\n    "end_date": {\n'
    '      "ground_truth": "2027-03-11",\n      "agent_state": "Kyoto",\n      "matching": true or')


def test_a_cut_through_a_bare_value_drops_that_value_not_the_answer():
    data = loads_lenient(CUT_IN_A_VALUE)  # before: the last inner object alone, which names no constraint
    assert list(data) == ["location", "start_date", "end_date"]
    assert data["end_date"] == {"ground_truth": "2027-03-11", "agent_state": "Kyoto"}
    assert loads_lenient('{"a": 1, "b": 12') == {"a": 1}  # 12 may have been 120
    assert loads_lenient('{"a": 1, "b": true,\n "c') == {"a": 1, "b": True}  # a value before a comma is whole
