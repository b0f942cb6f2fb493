"""Constraint extraction through the scripted LLM (TEST DOUBLE for a capable LLM), and its measurement."""

import datetime as dt

import pytest

from judge.errors import ExtractionFailed
from judge.extract import extract_constraints, extraction_scores, parse_constraints
from policies.client import ChatClient
from rollwright.schema import Constraint as C
from tests.support.scripted_llm import ScriptedLLM

TODAY = dt.date(2026, 12, 13)


def test_parse_normalises_by_kind():
    reply = ('The task wants one hotel, so made_selection applies.\n```json\n{"Location": "NOLA", "check-in": '
             '"February 8", "Number of guests": "three", "pets allowed": "yes", "max price": "$250", '
             '"rental type": "Entire Home", "made_selection": "True",}\n```')
    got = {c.name: (c.value, c.kind) for c in parse_constraints(reply, TODAY)}
    assert got == {"location": ("New Orleans", "location"), "start_date": ("2027-02-08", "date"),
                   "guests": (3, "count"), "pet_friendly": (True, "amenity"), "max_price": (250, "price"),
                   "rental_type": ("entire home", "category"), "made_selection": (True, "selection")}


async def test_extraction_over_http_with_retry_and_the_selection_rule_in_the_prompt():
    with ScriptedLLM(["let me think", '[{"name": "location", "value": "Paris"}, {"name": "start_date", '
                                      '"value": "Aug 2, 2027"}]']) as llm:
        cons = await extract_constraints(ChatClient(llm.url, "scripted"), "hotel in Paris for Aug 2 - 3, 2027", TODAY)
    assert [(c.name, c.value) for c in cons] == [("location", "Paris"), ("start_date", "2027-08-02")]
    system = llm.requests[0]["messages"][0]["content"]
    assert "made_selection" in system and TODAY.isoformat() in system and len(llm.requests) == 2


async def test_extraction_failure_is_an_error_not_an_empty_list():
    with ScriptedLLM(lambda body: "no json here") as llm:
        with pytest.raises(ExtractionFailed):
            await extract_constraints(ChatClient(llm.url, "scripted"), "anything", TODAY, retries=1)


def test_extraction_scores():
    gold = [C(name="location", value="Paris", kind="location"), C(name="guests", value=2, kind="count"),
            C(name="max_price", value=200, kind="price")]
    pred = [C(name="location", value="Paris", kind="location"), C(name="guests", value=3, kind="count"),
            C(name="max_price", value=150, kind="price"), C(name="pool", value=True, kind="amenity")]
    s = extraction_scores([(pred, gold)])
    assert s["all"]["tp"] == 1 and s["all"]["fn"] == 2 and s["all"]["fp"] == 3  # a wrong bound is no match
    assert s["by_name"]["location"]["precision"] == 1.0 and s["by_name"]["pool"]["fp"] == 1
