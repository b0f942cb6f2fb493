"""The student-evaluation section: figures worked out by hand from tests/report/evalrun.EPISODES, on the page,
in summary.json, and its links landing on pages that exist, for an eval run and for a demo's run around one."""

from __future__ import annotations

import json
from html.parser import HTMLParser
from pathlib import Path

import pytest

from report.build import build_report
from tests.report.evalrun import write_demo_run, write_eval_run

# oracle, by hand: harborline 1, .5, 0; trivista .25, 1, .5; busline (no verdict), .75
BY_SITE = {"harborline": ["3", "3", "33.3", "50.0", "seen"], "trivista": ["3", "3", "33.3", "58.3", "unseen"],
           "busline": ["2", "1", "0.0", "75.0", "unseen"], "All": ["8", "7", "28.6", "57.1", ""]}
BY_DIFFICULTY = {"easy": ["3", "3", "66.7", "75.0"], "medium": ["3", "2", "0.0", "62.5"],
                 "hard": ["2", "2", "0.0", "25.0"], "All": ["8", "7", "28.6", "57.1"]}
ENDS = {"stop": 2, "parse_errors": 1, "context_exceeded": 1, "max_steps": 1, "repeated_action": 1,
        "server_unavailable": 1, "episode_timeout": 1}


class _Tables(HTMLParser):
    """{table section id: rows of cell texts} and {section id: [link hrefs]} from a report page."""

    def __init__(self, text: str):
        super().__init__()
        self.rows: dict[str, list[list[str]]] = {}
        self.links: dict[str, list[str]] = {}
        self._id, self._row, self._cell = "", None, None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self._id = a.get("id") or ""
        elif tag == "tr" and self._id:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = ""
        elif tag == "a" and self._id:
            self.links.setdefault(self._id, []).append(a["href"])

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            if self._row:
                self.rows.setdefault(self._id, []).append(self._row)
            self._row = None
        elif tag == "section":
            self._id = ""


def _page(index: str) -> _Tables:
    return _Tables(Path(index).read_text())


@pytest.fixture(scope="module")
def eval_report(tmp_path_factory):
    run = tmp_path_factory.mktemp("student") / "eval"
    write_eval_run(str(run))
    return run, build_report(str(run))


def test_an_eval_runs_report_shows_the_students_sr_and_csr_per_site_and_difficulty(eval_report):
    run, rep = eval_report
    page = _page(rep.index)
    assert {r[0]: r[1:] for r in page.rows["student-by-site"]} == BY_SITE
    assert {r[0]: r[1:] for r in page.rows["student-by-difficulty"]} == BY_DIFFICULTY
    head = {r[0]: r[1] for r in page.rows["student"]}
    assert head["judge"] == "oracle" and head["episodes"] == "8 (7 judged)"
    assert head["SR / CSR on sites seen in training (%)"] == "33.3 / 50.0 over 3"
    assert head["SR / CSR on sites unseen in training (%)"] == "25.0 / 62.5 over 5"

    fig = json.loads((run / "summary.json").read_text())["report"]["student"]  # what the page shows, for a script
    assert fig["judge"] == "oracle" and fig["policies"] == ["student:runs/demo/student"]  # the scripted one left out
    assert fig["by_site"]["trivista"] == {"episodes": 3, "judged": 3, "sr": pytest.approx(1 / 3),
                                          "csr": pytest.approx(1.75 / 3), "seen": False}
    assert fig["by_site"]["busline"]["judged"] == 1 and fig["by_site"]["harborline"]["seen"] is True
    assert fig["sr"] == pytest.approx(2 / 7) and fig["csr"] == pytest.approx(4 / 7)
    assert rep.student == fig


def test_the_end_reasons_are_counted_and_parse_errors_and_context_named_plainly(eval_report):
    run, rep = eval_report
    page = _page(rep.index)
    assert {r[0]: int(r[1]) for r in page.rows["student-ends"]} == ENDS
    plain = {r[0]: r[1] for r in page.rows["student-errors"]}
    assert plain["episodes ended by replies that did not parse (parse_errors)"] == "1 of 8 (12.5%)"
    assert plain["steps whose reply did not parse"] == "4 of 27 (14.8%)"
    assert plain["episodes with at least one reply that did not parse"] == "2 of 8 (25.0%)"
    assert plain["episodes ended because the prompt outgrew the model's context (context_exceeded)"] == "1 of 8 (12.5%)"
    fig = json.loads((run / "summary.json").read_text())["report"]["student"]
    assert fig["end_reasons"] == ENDS
    assert fig["parse_errors"] == {"episodes_ended": 1, "steps": 4, "steps_total": 27, "episodes_with_any": 2}
    assert fig["context_exceeded"] == {"episodes_ended": 1}


def test_each_student_episode_links_to_its_page(eval_report):
    run, rep = eval_report
    links = _page(rep.index).links["student-episodes"]
    assert len(links) == 8
    for href in links:
        target = (Path(rep.index).parent / href).resolve()
        assert target.is_file() and target.parent.name == "traj", href
    fig = rep.student
    assert sorted(e["href"] for e in fig["episode_pages"]) == sorted(links)


def test_without_an_oracle_the_runs_own_judge_scores_the_student(tmp_path):
    rep = build_report(str(write_eval_run(str(tmp_path / "eval"), judges=("rule",)).root), pages=False)
    assert rep.student["judge"] == "rule"
    by_site = {s: (g["sr"], g["csr"]) for s, g in rep.student["by_site"].items()}
    assert by_site["harborline"] == (pytest.approx(2 / 3), pytest.approx(2 / 3))
    assert by_site["trivista"] == (0.0, pytest.approx(1.25 / 3))


def test_without_train_sites_no_site_is_marked(tmp_path):
    rep = build_report(str(write_eval_run(str(tmp_path / "eval"), section={}).root))
    assert all(g["seen"] is None for g in rep.student["by_site"].values())
    assert len(_page(rep.index).rows["student-by-site"][0]) == 5  # site, episodes, judged, SR, CSR: no mark column


def test_the_demos_report_shows_its_eval_run_and_links_into_that_runs_report(tmp_path):
    run = tmp_path / "demo"
    write_demo_run(str(run))
    rep = build_report(str(run))
    page = _page(rep.index)
    assert {r[0]: r[1:] for r in page.rows["student-by-site"]} == BY_SITE
    assert {r[0]: int(r[1]) for r in page.rows["student-ends"]} == ENDS
    links = page.links["student-episodes"]
    assert len(links) == 8 and all(h.startswith("../eval/report/traj/") for h in links)
    for href in links + page.links["student"]:
        assert (Path(rep.index).parent / href).resolve().is_file(), href
    fig = json.loads((run / "summary.json").read_text())["report"]["student"]
    assert fig["run"] == str(run / "eval") and fig["report"] == "../eval/report/index.html"
    assert fig["end_reasons"] == ENDS and fig["by_site"]["busline"]["csr"] == pytest.approx(0.75)
    assert json.loads((run / "eval" / "summary.json").read_text())["report"]["student"]["run"] is None


def test_a_run_without_the_student_has_no_student_section(small_run, tmp_path):
    rep = build_report(small_run.root, out=str(tmp_path / "rep"))
    assert rep.student is None
    assert "student-by-site" not in Path(rep.index).read_text()
