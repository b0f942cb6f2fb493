"""Judge-output fixtures: the shapes LLM judges really write, and garbage."""

import pytest

from judge.answer import read_answer
from judge.errors import AnswerUnparseable
from judge.lenient_json import loads_lenient
from tests.judge.helpers import NOLA

PAPER_STYLE = """Let me check each constraint. The URL has query=New+Orleans and arrivalDate=2027-02-08.
The page is a list of hotels, not a single hotel, and I see no guest count.
```json
{
    "location": {"ground_truth": "New Orleans", "agent_state": "New Orleans", "matching": "True",},
    "start_date": {"ground_truth": "February 08", "agent_state": "2027-02-08", "matching": "True",},
    "guests": {"ground_truth": "3", "agent_state": "not shown", "matching": "False",},
    "made_selection": {"ground_truth": "True", "agent_state": "False", "matching": "False",},
}
```"""


def test_paper_style_trailing_commas_and_string_booleans():
    cvs = read_answer(PAPER_STYLE, NOLA)
    assert [c.matching for c in cvs] == [True, True, False, False]
    assert cvs[1].agent_state == "2027-02-08" and all(c.flagged is None for c in cvs)


def test_list_shape_keys_in_other_case_and_prose_around():
    reply = ("Here is my verdict: [ {'Constraint Name': 'Location', 'Agent State': 'NOLA', 'Matching': 'yes'}, "
             "{'constraint': 'Start Date', 'MATCHING': false}, {'name': 'guests', 'is_matching': 'true'}, "
             "{'name': 'made selection', 'matching': True} ] Hope that helps!")
    cvs = read_answer(reply, NOLA)
    assert [c.matching for c in cvs] == [True, False, True, True]
    assert cvs[0].agent_state == "NOLA"


def test_wrapped_and_bare_boolean_shapes():
    reply = '{"results": {"location": true, "start_date": "false", "guests": 1, "made_selection": "no"}}'
    assert [c.matching for c in read_answer(reply, NOLA)] == [True, False, True, False]


def test_missing_constraint_is_unmatched_and_flagged():
    cvs = read_answer('{"location": {"matching": true}, "guests": {"matching": true}}', NOLA)
    by = {c.name: c for c in cvs}
    assert by["location"].matching and by["guests"].matching
    assert by["start_date"].matching is False and "missing" in by["start_date"].flagged
    assert by["made_selection"].matching is False and by["made_selection"].flagged


def test_unreadable_matching_value_is_flagged():
    (c, *_) = read_answer('{"location": {"matching": "somewhat"}}', NOLA)
    assert c.matching is False and "unreadable" in c.flagged


@pytest.mark.parametrize("garbage", ["", "I'm sorry, I can't help with that.", "{{{{ [[[ ", "```json\n```",
                                     '{"unrelated": 1, "other": 2}', "null"])
def test_garbage_is_unparseable(garbage):
    with pytest.raises(AnswerUnparseable):
        read_answer(garbage, NOLA)


def test_lenient_json_repairs():
    assert loads_lenient("x {a: 1, 'b': [1, 2,],} y") == {"a": 1, "b": [1, 2]}
    assert loads_lenient('first {"a": 1} then {"b": None}') == {"b": None}
    assert loads_lenient('{"a": "text with } brace",}') == {"a": "text with } brace"}
