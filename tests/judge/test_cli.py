"""`rollwright judge` and `rollwright curate` on a small run folder written with RunStore."""

import json

from typer.testing import CliRunner

from rollwright.cli import app
from rollwright.store import RunStore
from tests.judge.helpers import step, task, traj

HOME = "http://harborlinehotels.test/"
RESULTS = "http://harborlinehotels.test/find-hotels/?query=New+Orleans&arrivalDate=2027-02-08&room1NumAdults=3"
LISTING = "http://harborlinehotels.test/hotel/harbor-inn-12/?arrivalDate=2027-02-08&room1NumAdults=3"
F_RES = {"location": "New Orleans", "start_date": "2027-02-08", "guests": 3, "made_selection": False}


def _write_run(path, n=3):
    trajs = []
    for i in range(n):
        tk = task(task_id=f"nola{i}", site="harborline")
        steps = [step(0, "type [4] [New Orleans]", HOME, "[1] [heading] [Harborline]\n[4] [textbox] [Where to?]",
                      {"made_selection": False}, "home"),
                 step(1, "click [9]", RESULTS, "[1] [heading] [Hotels in New Orleans]\n[2] [combobox] [Sort by]\n"
                      "[9] [link] [Harbor Inn]", F_RES, "results")]
        if i == 0:  # a success: reaches the listing and stops
            steps.append(step(2, "stop [done]", LISTING, "[1] [heading] [Harbor Inn]\n[2] [StaticText] [12 Bourbon St, New Orleans]\n[5] [button] [Reserve]",
                              {**F_RES, "made_selection": True}, "listing"))
        else:  # stops on the results page: a partial success, relabelled
            steps[1] = steps[1].model_copy(update={"action": "stop [done]"})
        trajs.append(traj(steps, tk))
    RunStore(str(path)).commit("trajectories", trajs)
    return trajs


def test_judge_then_curate_resumable(tmp_path):
    run = tmp_path / "run"
    _write_run(run)
    cli = CliRunner()
    r = cli.invoke(app, ["judge", str(run), "--judge", "rule", "--judge", "oracle"])
    assert r.exit_code == 0, r.output
    assert "judged 6" in r.output
    store = RunStore(str(run))
    vs = list(store.iter_records("verdicts"))
    assert len(vs) == 14 and {v.judge for v in vs} == {"rule", "oracle"}
    summ = store.summary()["judge"]
    assert summ["judges"]["oracle"]["sr"] == 1 / 3 and summ["judges"]["rule"]["csr"] == summ["judges"]["oracle"]["csr"]
    assert summ["accuracy_vs_oracle"]["rule"]["all"]["accuracy"] == 1.0

    r2 = cli.invoke(app, ["judge", str(run), "--judge", "rule"])
    assert r2.exit_code == 0 and "judged 0" in r2.output and "skipped 3" in r2.output
    assert len(list(store.iter_records("verdicts"))) == 14

    r3 = cli.invoke(app, ["curate", str(run), "--agree", "rule,oracle"])
    assert r3.exit_code == 0, r3.output
    exs = list(store.iter_records("examples"))
    assert len(exs) == 7 and sum(e.relabelled for e in exs) == 4
    relab = {e.task for e in exs if e.relabelled}
    assert relab == {"On hilton.com, search for hotels in New Orleans on February 8 for 3 guests"}
    cur = json.loads((run / "summary.json").read_text())["curate"]["by_dataset"]["partial"]
    assert cur["kept"] == 3 and cur["relabelled"] == 2 and cur["agreement_rate"] == 1.0

    r4 = cli.invoke(app, ["curate", str(run), "--agree", "rule,oracle"])
    assert r4.exit_code == 0 and "0 trajectories (3 already done)" in r4.output
    assert len(list(store.iter_records("examples"))) == 7
    r5 = cli.invoke(app, ["curate", str(run), "--dataset", "success", "--agree", "oracle"])
    assert r5.exit_code == 0 and len([e for e in store.iter_records("examples") if e.dataset == "success"]) == 3
    assert set(json.loads((run / "summary.json").read_text())["curate"]["by_dataset"]) == {"partial", "success"}


def test_bad_input_is_one_clear_line(tmp_path):
    cli = CliRunner()
    r = cli.invoke(app, ["judge", str(tmp_path / "nope"), "--judge", "rule"])
    assert r.exit_code == 2 and "not a run folder" in r.output and "Traceback" not in r.output
    run = tmp_path / "run"
    _write_run(run, 1)
    r = cli.invoke(app, ["judge", str(run), "--judge", "magic"])
    assert r.exit_code == 2 and "unknown judge" in r.output
    r = cli.invoke(app, ["judge", str(run), "--judge", "llm"])
    assert r.exit_code == 2 and "--llm-url" in r.output
    r = cli.invoke(app, ["judge", str(run), "--judge", "llm", "--llm-url", "http://127.0.0.1:9/v1",
                         "--llm-model", "m", "--inputs", "smell+taste"])
    assert r.exit_code == 2 and "--inputs" in r.output
    r = cli.invoke(app, ["curate", str(run)])
    assert r.exit_code == 2 and "no verdicts" in r.output
    r = cli.invoke(app, ["curate", str(run), "--dataset", "some"])
    assert r.exit_code == 2 and "--dataset" in r.output
