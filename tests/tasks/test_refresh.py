import datetime as dt
import json

from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from rollwright.cli import app
from rollwright.schema import Task
from tasks.constraints import make
from tasks.dates import find_mentions, resolve, window
from tasks.files import load_task_file
from tasks.refresh import WEBVOYAGER_WRITTEN, refresh_task, refresh_tasks
from tasks.webvoyager import load_webvoyager

TODAY = dt.date(2027, 1, 10)


def _task(intent, **cons):
    return Task(task_id="t1", site="s", start_url="http://s.test/", intent=intent,
                constraints=[make(k, v) for k, v in cons.items()])


def _dates(text, reference=TODAY):
    ms = find_mentions(text)
    resolve(ms, reference)
    return [p.date for m in ms for p in m.parts]


def test_past_stay_moves_into_window_keeping_length_and_order():
    t = _task("Find a hotel in Paris from March 5, 2025 to March 8, 2025 and a flight back on March 9, 2025.",
              start_date="2025-03-05", end_date="2025-03-08", return_date="2025-03-09")
    r = refresh_task(t, TODAY)
    assert r.moved
    lo, hi = window(TODAY)
    s, e, b = (dt.date.fromisoformat(c.value) for c in r.task.constraints)
    assert lo <= s and b <= hi and (e - s).days == 3 and (b - e).days == 1
    assert _dates(r.task.intent) == [s, e, b]
    assert "Paris" in r.task.intent and r.task.intent.count("2025") == 0


def test_future_tasks_are_left_alone():
    t = _task("Find a hotel in Rome from March 5, 2027 to March 8, 2027.", start_date="2027-03-05",
              end_date="2027-03-08")
    r = refresh_task(t, TODAY)
    assert not r.moved and r.task == t


def test_words_forms_are_rewritten_in_their_own_style():
    cases = {
        "Find a Mexico hotel with deals for December 25-26.": r"December 25-26|[A-Z][a-z]+ \d+-\d+",
        "Search for one-way flights from New York to London on Dec. 26th.": r"\b[A-Z][a-z]{2}\.? \d+(st|nd|rd|th)\b",
        "select date (6 March to 8 March 2024) please": r"\d+ [A-Z][a-z]+ to \d+ [A-Z][a-z]+ 20\d\d",
        "Get a hotel for 20/12/2023 - 21/12/2023.": r"\d\d/\d\d/20\d\d - \d\d/\d\d/20\d\d",
    }
    import re

    for text, pattern in cases.items():
        before = _dates(text, WEBVOYAGER_WRITTEN)
        r = refresh_task(_task(text), TODAY, reference=WEBVOYAGER_WRITTEN)
        assert r.moved, text
        after = _dates(r.task.intent, TODAY)
        lo, hi = window(TODAY)
        assert all(lo <= d <= hi for d in after), (text, r.task.intent)
        assert [(b - before[0]).days for b in before] == [(a - after[0]).days for a in after]
        assert re.search(pattern, r.task.intent), r.task.intent


def test_range_that_crosses_a_month_names_the_second_month():
    t = _task("Stay in Rome May 30-31, 2024 please.")
    r = refresh_task(t, dt.date(2027, 1, 1))
    d = _dates(r.task.intent, dt.date(2027, 1, 1))
    assert (d[1] - d[0]).days == 1
    if d[0].month != d[1].month:
        assert r.task.intent.count(" ") > t.intent.count(" ")


def test_webvoyager_only_booking_sites_move():
    tasks = load_webvoyager()
    fresh, moved = refresh_tasks(tasks, TODAY)
    assert 40 < moved < 120
    changed = {a.site for a, b in zip(tasks, fresh) if a.intent != b.intent}
    assert changed <= {"Booking", "Google Flights", "Apple"}
    espn = [b for a, b in zip(tasks, fresh) if a.task_id == "ESPN--15"][0]
    assert "December 25, 2023" in espn.intent  # a past game stays in the past
    lo, hi = window(TODAY)
    for a, b in zip(tasks, fresh):
        if a.intent != b.intent:
            assert all(lo <= d <= hi for d in _dates(b.intent, TODAY)), b.intent


def test_cli_refresh_dates_rewrites_the_file(tmp_path):
    f = tmp_path / "t.jsonl"
    t = _task("Cabin in Aspen from February 1, 2025 to February 4, 2025.", start_date="2025-02-01",
              end_date="2025-02-04")
    f.write_text(t.model_dump_json() + "\n")
    res = CliRunner().invoke(app, ["tasks", "refresh-dates", str(f), "--today", "2027-01-10"])
    assert res.exit_code == 0, res.output
    assert "1 of 1 tasks" in res.output
    back = load_task_file(f)[0]
    assert back.constraints[0].value >= "2027-02-10" and "2025" not in back.intent
    bad = CliRunner().invoke(app, ["tasks", "refresh-dates", str(tmp_path / "none.jsonl")])
    assert bad.exit_code == 2 and "no such file" in bad.output
    assert json.loads(f.read_text())["task_id"] == "t1"


@settings(max_examples=150, deadline=None)
@given(today=st.dates(dt.date(2025, 1, 1), dt.date(2031, 12, 31)),
       start=st.dates(dt.date(2019, 1, 1), dt.date(2024, 12, 31)),
       gaps=st.lists(st.integers(0, 20), min_size=0, max_size=3))
def test_any_past_dates_land_in_the_window_with_spacing_kept(today, start, gaps):
    days = [start]
    for g in gaps:
        days.append(days[-1] + dt.timedelta(days=g))
    cons = {f"d{i}": d.isoformat() for i, d in enumerate(days)}
    t = Task(task_id=str(start), site="s", start_url="u", intent="x",
             constraints=[make(k, v, kind="date") for k, v in cons.items()])
    r = refresh_task(t, today)
    new = [dt.date.fromisoformat(c.value) for c in r.task.constraints]
    lo, hi = window(today)
    assert lo <= new[0] and new[-1] <= hi
    assert [(d - days[0]).days for d in days] == [(d - new[0]).days for d in new] or \
        [(d.month, d.day) for d in days] == [(d.month, d.day) for d in new]


def test_cli_refresh_keeps_the_webvoyager_layout(tmp_path):
    from tasks.webvoyager import DATA

    out = tmp_path / "wv.jsonl"
    res = CliRunner().invoke(app, ["tasks", "refresh-dates", str(DATA), "--today", "2027-01-10", "--out", str(out)])
    assert res.exit_code == 0, res.output
    rows = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(rows) == 643 and set(rows[0]) == {"web_name", "id", "ques", "web"}
    booking = next(r for r in rows if r["id"] == "Booking--12")
    assert "2024" not in booking["ques"] and "2027" in booking["ques"]
    assert load_webvoyager(out)[0].intent == load_webvoyager()[0].intent  # non-booking text unchanged
