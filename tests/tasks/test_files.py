import json

import pytest

from tasks.errors import TaskFileError
from tasks.files import load_task_file, write_task_file
from tasks.webvoyager import DATA, load_webvoyager

GOOD = {"task_id": "a", "site": "staylane", "start_url": "http://staylane.test:8700/", "intent": "Find a hotel",
        "constraints": [{"name": "guests", "value": 2}, {"name": "start_date", "value": "2027-02-01"}]}


def _write(tmp_path, lines, name="t.jsonl"):
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


def _error(path) -> TaskFileError:
    with pytest.raises(TaskFileError) as e:
        load_task_file(path)
    return e.value


def test_good_file_roundtrips_with_kinds_filled(tmp_path):
    p = _write(tmp_path, [json.dumps(GOOD), "", json.dumps({**GOOD, "task_id": "b"})])
    tasks = load_task_file(p)
    assert [t.task_id for t in tasks] == ["a", "b"]
    assert [c.kind for c in tasks[0].constraints] == ["count", "date"]
    out = tmp_path / "out.jsonl"
    assert write_task_file(out, tasks) == 2
    assert load_task_file(out) == tasks


@pytest.mark.parametrize("line,field,words", [
    ('{"task_id": "x", "site": "s"', None, "not valid JSON"),
    (json.dumps({k: v for k, v in GOOD.items() if k != "intent"}), "intent", "missing"),
    (json.dumps({**GOOD, "constraints": [{"name": "guests", "value": "two"}]}), "constraints[0].value", "integer"),
    (json.dumps({**GOOD, "constraints": [{"name": "start_date", "value": "Feb 1"}]}), "constraints[0].value", "ISO"),
    (json.dumps({**GOOD, "constraints": [{"value": 3}]}), "constraints[0].name", "missing"),
    (json.dumps({**GOOD, "difficulty": "extreme"}), "difficulty", "easy"),
    (json.dumps({**GOOD, "intent": "  "}), "intent", "empty"),
    ("[1, 2]", None, "JSON object"),
])
def test_malformed_lines_name_file_line_and_field(tmp_path, line, field, words):
    p = _write(tmp_path, [json.dumps(GOOD), line])
    err = _error(p)
    assert err.file == str(p) and err.line == 2 and err.field == field
    assert str(p) + ":2:" in str(err) and words in str(err)
    if field:
        assert f"'{field}'" in str(err)


def test_duplicate_ids_and_whole_file_problems(tmp_path):
    err = _error(_write(tmp_path, [json.dumps(GOOD), json.dumps(GOOD)]))
    assert err.line == 2 and err.field == "task_id" and "duplicates" in str(err)
    j = tmp_path / "t.json"
    j.write_text(json.dumps({"tasks": [GOOD, {**GOOD, "task_id": "b", "start_url": 5}]}))
    err = _error(j)
    assert "task 2" in str(err) and err.field == "start_url"
    j.write_text('{"nope": 1}')
    assert "list of tasks" in str(_error(j))
    assert "no such file" in str(_error(tmp_path / "missing.jsonl"))


def test_webvoyager_ships_with_its_attribution():
    tasks = load_webvoyager()
    assert len(tasks) == 643 and len({t.site for t in tasks}) == 15
    assert all(t.source == "webvoyager" and t.start_url.startswith("https://") for t in tasks)
    notice = (DATA.parent / "WEBVOYAGER_NOTICE.txt").read_text()
    assert "Apache" in notice and "WebVoyager" in notice
