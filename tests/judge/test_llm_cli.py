"""LLM paths end to end through the CLI and curation, against the scripted LLM (TEST DOUBLE for a capable LLM)."""

import json

from typer.testing import CliRunner

from judge.curate import curate_async
from judge.relabel import LLMRelabeller
from policies.client import ChatClient
from rollwright.cli import app
from rollwright.store import RunStore
from tests.judge.test_cli import _write_run
from tests.judge.test_curate import _tr, _vs
from tests.support.scripted_llm import ScriptedLLM


def _reply(body):
    system = body["messages"][0]["content"]
    if "turn a web task into" in system:  # extraction
        return 'Constraints: {"location": "NOLA", "start_date": "Feb 8, 2027", "guests": "three", "made_selection": true,}'
    user = body["messages"][-1]["content"]
    searched, on_listing = "Where to?" not in user, "Reserve" in user  # a careful judge reads the page
    return ("Checking the page.\n```json\n{\"location\": {\"matching\": \"%s\"}, \"start_date\": {\"matching\": %s}, "
            "\"guests\": {\"matching\": %s}, \"made_selection\": {\"matching\": \"%s\"},}\n```"
            % (searched, str(searched).lower(), str(searched).lower(), on_listing))


def test_cli_llm_judge_with_extraction_and_agreement(tmp_path):
    run = tmp_path / "run"
    _write_run(run)
    with ScriptedLLM(_reply) as llm:
        r = CliRunner().invoke(app, ["judge", str(run), "--judge", "llm", "--judge", "oracle", "--llm-url", llm.url,
                                     "--llm-model", "scripted", "--extract"])
        assert r.exit_code == 0, r.output
        judged = [b for b in llm.requests if "check a web agent" in b["messages"][0]["content"]]
        assert len(judged) == 3  # home, results, listing: the same pages in other trajectories hit the cache
    summ = json.loads((run / "summary.json").read_text())["judge"]
    assert summ["judges"]["llm"]["sr"] == summ["judges"]["oracle"]["sr"] == 1 / 3
    assert summ["accuracy_vs_oracle"]["llm"]["all"]["accuracy"] == 1.0
    ex = summ["extraction"]
    assert ex["tasks"] == 3 and ex["all"]["precision"] == 1.0 and ex["all"]["recall"] == 1.0
    r = CliRunner().invoke(app, ["curate", str(run), "--agree", "llm,oracle"])
    assert r.exit_code == 0 and "judges agree on 100.0%" in r.output
    assert len(list(RunStore(str(run)).iter_records("examples"))) == 7


async def test_llm_relabeller_rewrites_task_and_stop_reasoning():
    tr = _tr(["type [4] [New Orleans]", "stop [done]"])
    vs = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0]])
    new = {"task": "On hilton.com, look for hotels in New Orleans for February 8",
           "reasoning": "The results for New Orleans on February 8 are shown, which is all I was asked for."}
    with ScriptedLLM([json.dumps(new)]) as llm:
        exs, plan = await curate_async(tr, vs, relabeller=LLMRelabeller(ChatClient(llm.url, "scripted")))
        user = llm.requests[0]["messages"][-1]["content"]
    assert plan.relabel is not None and [c.name for c in plan.relabel] == ["location", "start_date"]
    assert "guests=3" in user and "NOT MET" in user
    assert all(e.task == new["task"] and e.relabelled for e in exs)
    assert exs[-1].target.startswith(new["reasoning"]) and exs[0].target.startswith("reasoning for step 0")


async def test_llm_relabeller_falls_back_to_the_template():
    tr = _tr(["type [4] [New Orleans]", "stop [done]"])
    vs = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0]])
    with ScriptedLLM(["this is not json"]) as llm:
        rel = LLMRelabeller(ChatClient(llm.url, "scripted"))
        exs, _ = await curate_async(tr, vs, relabeller=rel)
    assert rel.fallbacks == 1 and exs[0].task == "On hilton.com, search for hotels in New Orleans on February 8"
