import json
from collections import Counter

import pytest
from typer.testing import CliRunner

from rollwright.cli import app
from rollwright.schema import Task
from tasks.errors import UnknownTaskSet
from tasks.files import load_task_file
from tasks.sets import load_tasks

DAY = ["--today", "2027-01-10"]


def test_list_json_is_one_task_per_line(bench):
    r = CliRunner().invoke(app, ["tasks", "list", "--set", "bookingarena-local", "--json", *DAY])
    assert r.exit_code == 0, r.output
    tasks = [Task.model_validate_json(line) for line in r.output.splitlines()]
    assert Counter(t.difficulty for t in tasks) == {"easy": 40, "medium": 40, "hard": 40}
    assert [t.task_id for t in tasks] == [t.task_id for t in bench]


def test_list_table_has_counts_and_means(bench):
    r = CliRunner().invoke(app, ["tasks", "list", *DAY], env={"COLUMNS": "200"})
    assert r.exit_code == 0, r.output
    assert "120 tasks" in r.output and "mean 3.95" in r.output and "mean 5.45" in r.output and "mean 7.30" in r.output
    assert bench[0].task_id in r.output


def test_show_prints_constraints_and_unknown_id_fails(bench):
    t = bench[-1]
    r = CliRunner().invoke(app, ["tasks", "show", t.task_id, *DAY], env={"COLUMNS": "200"})
    assert r.exit_code == 0, r.output
    assert t.start_url in r.output and all(c.name in r.output for c in t.constraints)
    bad = CliRunner().invoke(app, ["tasks", "show", "nope", *DAY])
    assert bad.exit_code == 2 and "no task 'nope'" in bad.output


def test_generate_writes_a_valid_file(tmp_path, bench):
    out = tmp_path / "gen.jsonl"
    r = CliRunner().invoke(app, ["tasks", "generate", "--sites", "staylane,wayfarely", "--n", "40", "--seed", "3",
                                 "--out", str(out), *DAY])
    assert r.exit_code == 0, r.output
    assert "wrote 40 tasks" in r.output
    tasks = load_task_file(out)
    assert len(tasks) == 40 and {t.site for t in tasks} <= {"staylane", "wayfarely"}
    bad = CliRunner().invoke(app, ["tasks", "generate", "--sites", "atlantis", "--n", "3", "--out", str(out), *DAY])
    assert bad.exit_code == 2 and "atlantis" in bad.output and "Traceback" not in bad.output


def test_bad_inputs_exit_2_with_one_line(tmp_path):
    for args in (["tasks", "list", "--set", "nothing"], ["tasks", "list", "--today", "10/01/2027"],
                 ["tasks", "list", "--set", "generated:many"]):
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1, r.output
    f = tmp_path / "broken.jsonl"
    f.write_text('{"task_id": 1}\n')
    r = CliRunner().invoke(app, ["tasks", "list", "--set", str(f)])
    assert r.exit_code == 2 and f"{f}:1:" in r.output


def test_load_tasks_resolves_every_kind_of_spec(tmp_path, bench, today):
    assert [t.task_id for t in load_tasks("bookingarena-local", today=today)] == [t.task_id for t in bench]
    assert load_tasks("bookingarena-local", port=9001, today=today)[0].start_url.endswith(":9001/")
    wv = load_tasks("webvoyager", today=today)
    assert len(wv) == 643 and "2023" not in next(t for t in wv if t.task_id == "Booking--12").intent
    gen = load_tasks("generated:25:4", today=today)
    assert len(gen) == 25 and gen == load_tasks("generated:25:4", today=today)
    f = tmp_path / "mine.jsonl"
    f.write_text(json.dumps({"task_id": "x", "site": "s", "start_url": "http://s/", "intent": "do it"}) + "\n")
    assert load_tasks(str(f))[0].task_id == "x"
    with pytest.raises(UnknownTaskSet):
        load_tasks("bookingarena")
