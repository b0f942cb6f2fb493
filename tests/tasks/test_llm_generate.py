"""LLM task generation against a real HTTP server with scripted replies (the test double for a capable LLM)."""

import datetime as dt
import json

import pytest
from typer.testing import CliRunner

from policies.client import ChatClient
from rollwright.cli import app
from tasks.errors import LLMTaskError
from tasks.files import load_task_file
from tasks.llm_generate import check_dates, llm_generate
from tasks.llm_prompt import parse_reply
from tasks.realweb import REAL_SITES, START_URLS, find_site
from tests.support.scripted_llm import ScriptedLLM

TODAY = dt.date(2027, 1, 10)  # window: February 10, 2027 .. May 10, 2027
GOOD_EASY = "Search for hotels in Lisbon from March 3, 2027 to March 6, 2027 for two adults."
GOOD_MED = "Find a hotel in Oslo with free breakfast from April 2, 2027 to April 5, 2027 for 3 guests and open its page."
GOOD_HARD = ("Find a 4-star hotel in Madrid with a pool, rated 8 or more, from February 20, 2027 to February 23, 2027, "
             "for 2 adults and 1 child, under $300 a night, and open its booking page.")


def _reply(easy, medium=(), hard=(), fence=True):
    body = json.dumps({"easy": list(easy), "medium": list(medium), "hard": list(hard)})
    return f"Sure! Here they are:\n```json\n{body}\n```" if fence else body


def test_the_twenty_benchmark_sites():
    assert len(REAL_SITES) == len(START_URLS) == 20
    assert {"kayak", "megabus", "rome2rio", "hotels.com", "google flights"} <= {s.name for s in REAL_SITES}
    assert find_site("https://www.kayak.com/").name == "kayak" and find_site("booking").host == "www.booking.com"


def test_parser_reads_json_with_trailing_commas_and_numbered_lists():
    assert parse_reply('{"easy": ["a b c d",], "hard": [{"task": "x y z w"}],}')["hard"] == ["x y z w"]
    text = "Easy:\n1. Search hotels in Rome on March 3, 2027.\n2) Another one here now\n**Hard:**\n- Big task with things"
    out = parse_reply(text)
    assert out["easy"] == ["Search hotels in Rome on March 3, 2027.", "Another one here now"]
    assert out["hard"] == ["Big task with things"]
    with pytest.raises(LLMTaskError):
        parse_reply("I cannot help with that.")


def test_rule_checks_for_answers_gui_steps_payment_and_accounts():
    from tasks.llm_generate import check_rules

    ok = "Find a hotel in Oslo from March 3, 2027 to March 5, 2027 and open its page."
    assert check_rules(ok, TODAY) is None
    assert "answer" in check_rules("How many hotels in Oslo have a pool on March 3, 2027?", TODAY)
    assert "answer" in check_rules("Find hotels in Oslo on March 3, 2027 and tell me the cheapest price.", TODAY)
    assert "GUI" in check_rules("Click the search button for hotels in Oslo on March 3, 2027.", TODAY)
    assert "pay" in check_rules("Book a hotel in Oslo on March 3, 2027 and complete the payment.", TODAY)
    assert "account" in check_rules("Sign in and find a hotel in Oslo on March 3, 2027.", TODAY)


def test_date_rules():
    assert check_dates(GOOD_EASY, TODAY) is None
    assert "outside" in check_dates("Hotels in Rome from January 12, 2027 to January 14, 2027.", TODAY)
    assert "outside" in check_dates("Hotels in Rome on June 1, 2027.", TODAY)
    assert "Month DD, YYYY" in check_dates("Hotels in Rome on Mar. 3, 2027.", TODAY)
    assert "Month DD, YYYY" in check_dates("Hotels in Rome on March 3.", TODAY)
    assert "Month DD, YYYY" in check_dates("Hotels in Rome on 2027-03-03.", TODAY)
    assert check_dates("Find ways from Paris to Lyon.", TODAY) == "no date"
    assert check_dates("Find ways from Paris to Lyon.", TODAY, require_date=False) is None


async def test_generation_parses_validates_and_deduplicates():
    near_old = "Please look for hotels in Vienna from March 1, 2027 to March 4, 2027 for two adults"
    first = _reply([GOOD_EASY, near_old, GOOD_EASY.replace("two", "2"), "Log in and find hotels in Rome on March 3, 2027.",
                    "Search hotels in Rome on March 40, 2027 now."],
                   [GOOD_MED, "Find a hotel in Rome from March 3, 2027 to March 5, 2027 and pay for it with my card."],
                   [GOOD_HARD, "Find a hotel in Rome on June 3, 2027 for 2 adults and open it."])
    second = _reply(["Search for hotels in Porto from April 9, 2027 to April 12, 2027 for one adult."])
    with ScriptedLLM([first, "no tasks here, sorry", second]) as llm:
        client = ChatClient(llm.url, model="scripted", max_retries=0)
        site = find_site("booking")
        existing = [__import__("rollwright.schema", fromlist=["Task"]).Task(
            task_id="old", site=site.host, start_url=site.url, intent="Look for hotels in Vienna from March 1, 2027 "
            "to March 4, 2027 for 2 adults.")]
        rep = await llm_generate(client, site, TODAY, {"easy": 2, "medium": 1, "hard": 1}, existing=existing)
        await client.aclose()
    got = {t.difficulty: [] for t in rep.accepted}
    for t in rep.accepted:
        got[t.difficulty].append(t.intent)
        assert t.site == "www.booking.com" and t.start_url == "https://www.booking.com/" and t.source == "llm-generated"
    assert got == {"easy": [GOOD_EASY, "Search for hotels in Porto from April 9, 2027 to April 12, 2027 for one adult."],
                   "medium": [GOOD_MED], "hard": [GOOD_HARD]}
    reasons = " | ".join(r for _, r in rep.rejected)
    for why in ("duplicates", "account", "pay", "outside", "no tasks could be read"):
        assert why in reasons, why
    dups = [text for text, r in rep.rejected if "duplicates" in r]
    assert dups == [near_old, GOOD_EASY.replace("two", "2")]
    assert rep.replies == 3 and rep.unreadable == 1
    prompt = llm.requests[0]["messages"][-1]["content"]
    assert "Vienna" in prompt  # tasks already made are shown
    assert "February 10, 2027" in prompt and "May 10, 2027" in prompt
    assert "2 easy, 1 medium, 1 hard" in prompt
    later = llm.requests[2]["messages"][-1]["content"]
    assert GOOD_MED in later and "1 easy" in later and "medium" not in later.split("Write exactly")[1]


async def test_at_most_half_cart_like():
    carts = [f"Add a {x} hotel stay in Rome from March {d}, 2027 to March {d + 2}, 2027 to the cart."
             for x, d in (("cheap", 3), ("quiet", 7), ("central", 12), ("large", 18))]
    with ScriptedLLM([_reply(carts[:2], carts[2:3], carts[3:])]) as llm:
        client = ChatClient(llm.url, model="scripted", max_retries=0)
        rep = await llm_generate(client, find_site("kayak"), TODAY, {"easy": 2, "medium": 1, "hard": 1}, rounds=1)
        await client.aclose()
    assert len(rep.accepted) == 2
    assert sum("cart-like" in r for _, r in rep.rejected) == 2


def test_cli_llm_generate_appends_and_reuses_the_file(tmp_path):
    out = tmp_path / "real.jsonl"
    with ScriptedLLM([_reply([GOOD_EASY], [GOOD_MED], [GOOD_HARD]),
                      _reply([GOOD_EASY, "Search for hotels in Nice from April 20, 2027 to April 22, 2027."])]) as llm:
        args = ["tasks", "llm-generate", "--site", "https://www.booking.com/", "--llm-url", llm.url,
                "--llm-model", "scripted", "--per-difficulty", "1", "--rounds", "1", "--out", str(out),
                "--today", "2027-01-10"]
        shots = tmp_path / "shots.jsonl"
        shots.write_text(json.dumps({"task_id": "s1", "site": "x", "start_url": "https://x/", "difficulty": "hard",
                                     "intent": "Find a quiet riad in Marrakech for a long weekend."}) + "\n")
        r1 = CliRunner().invoke(app, args + ["--examples", str(shots)])
        assert r1.exit_code == 0, r1.output
        assert "3 new tasks" in r1.output
        assert "[hard] Find a quiet riad in Marrakech" in llm.requests[0]["messages"][-1]["content"]
        r2 = CliRunner().invoke(app, args)
        assert r2.exit_code == 0, r2.output
        assert GOOD_EASY in llm.requests[1]["messages"][-1]["content"]
    tasks = load_task_file(out)
    assert len(tasks) == 4 and len({t.task_id for t in tasks}) == 4


def test_cli_llm_generate_errors_are_one_line(tmp_path):
    with ScriptedLLM(["nothing useful"]) as llm:
        r = CliRunner().invoke(app, ["tasks", "llm-generate", "--site", "kayak", "--llm-url", llm.url, "--llm-model",
                                     "m", "--rounds", "1", "--out", str(tmp_path / "o.jsonl")])
    assert r.exit_code == 2 and "no task was accepted" in r.output and "Traceback" not in r.output
    dead = CliRunner().invoke(app, ["tasks", "llm-generate", "--site", "kayak", "--llm-url", "http://127.0.0.1:9/v1",
                                    "--llm-model", "m", "--rounds", "1", "--out", str(tmp_path / "o.jsonl")])
    assert dead.exit_code == 2 and "failed for kayak" in dead.output
