"""Hostile page text, task text and model output render as text: no dialog, no script, no CSP violation."""

from __future__ import annotations

import html
from pathlib import Path

import pytest

from report.html import file_name
from tests.report.conftest import XSS, XSS_AT, XSS_INTENT, XSS_PAGE, XSS_REASONING


def _xss_traj(store):
    return next(t for i, t in enumerate(store.iter_records("trajectories")) if i == XSS_AT)


async def test_an_xss_payload_renders_as_text_and_runs_nothing(report_run, page, tmp_path):
    store, rep = report_run
    traj = _xss_traj(store)
    assert traj.task.intent == XSS_INTENT
    p = page.page
    await p.goto((Path(rep.dir) / "traj" / f"{file_name(traj.traj_id)}.html").as_uri())
    for d in await p.locator("details").all():
        await d.evaluate("d => d.open = true")
    await p.screenshot(path=str(tmp_path / "xss-trajectory.png"), full_page=True)
    assert await p.text_content("#intent") == XSS_INTENT
    assert await p.locator("#step-0 .reasoning pre").text_content() == XSS_REASONING
    assert await p.locator("#step-0 pre.tree").text_content() == XSS_PAGE
    assert await p.evaluate("document.scripts.length") == 0
    assert await p.locator("img[src='x'], svg[onload], [onerror]").count() == 0

    await p.goto(Path(rep.viewer).as_uri())
    await p.wait_for_selector("body[data-viewer='ready']")
    await p.screenshot(path=str(tmp_path / "xss-viewer.png"))
    row = p.locator("#list tbody tr", has_text="Find a hotel")
    assert await row.locator("td").nth(1).text_content() == XSS_INTENT  # via the JSON block and textContent
    assert await p.evaluate("[...document.scripts].map(s => s.type || s.src.split('/').pop())") == \
        ["viewer.js", "application/json"]
    assert await p.locator("img[src='x'], svg[onload], [onerror]").count() == 0
    assert page.dialogs == [] and page.errors == [], (page.dialogs, page.errors)


def test_every_page_sets_a_strict_csp_and_script_only_where_ours(report_run):
    store, rep = report_run
    pages = list(Path(rep.dir).rglob("*.html"))
    assert len(pages) > 120
    for path in pages:
        text = path.read_text()
        assert "content=\"default-src 'none'; img-src 'self'; style-src 'self';" in html.unescape(text), path
        assert "<script>" not in text and "<img src=x" not in text and "<svg onload" not in text, path
        for payload in XSS.values():
            assert payload not in text, (path, payload)


@pytest.fixture(scope="module")
def hostile_demo(tmp_path_factory):
    """A demo's run whose eval holds a student episode with hostile task text, site name and end reason."""
    from report.build import build_report
    from tests.report.evalrun import write_demo_run

    run = tmp_path_factory.mktemp("hostile") / "demo"
    write_demo_run(str(run), hostile={"intent": XSS_INTENT, "site": XSS["attr"], "end": XSS["img"]})
    return build_report(str(run))


async def test_the_student_section_renders_hostile_text_as_text(hostile_demo, page, tmp_path):
    rep = hostile_demo
    indexes = [Path(rep.index), Path(rep.dir).parent / "eval" / "report" / "index.html"]
    for index in indexes:
        text = index.read_text()
        for payload in XSS.values():
            assert payload not in text, (index, payload)
        p = page.page
        await p.goto(index.as_uri())
        await p.screenshot(path=str(tmp_path / f"xss-student-{index.parent.parent.name}.png"), full_page=True)
        row = p.locator("[id='student-episodes'] tbody tr", has_text="Find a hotel")
        cells = [await c.text_content() for c in await row.locator("td").all()]
        assert cells[1:3] == [XSS_INTENT, XSS["attr"]] and cells[4] == XSS["img"]
        assert await p.locator("[id='student-ends'] td", has_text="onerror").count() == 1
        assert await p.locator("[id='student-by-site'] td", has_text="svg onload").count() == 1
        assert await p.evaluate("document.scripts.length") == 0
        assert await p.locator("img[src='x'], svg[onload], [onerror]").count() == 0
    assert page.dialogs == [] and page.errors == [], (page.dialogs, page.errors)
    pages = list(Path(rep.dir).parent.rglob("*.html"))  # the demo's report and its eval run's, every page
    assert len(pages) > 15
    for path in pages:
        text = path.read_text()
        assert "content=\"default-src 'none'; img-src 'self'; style-src 'self';" in html.unescape(text), path
        for payload in XSS.values():
            assert payload not in text, (path, payload)
