"""`rollwright collect --live` end to end, here where nothing reaches the web: the offline sites pose as public
ones (staylane.example.com) through the live path unchanged: the proxy's test resolver points their names at
the shared offline web, each pool's Chromium goes through its SafeProxy, politeness is on, no oracle; then
judge (rule + webvoyager, with ScriptedLLM as the VLM), curate and report, judged by agreement.

Real Ray (the shared one), real Chromium, real HTTP servers; the teacher is the scripted one."""

from __future__ import annotations

import json
import socket
from urllib.parse import urlsplit

import pytest
from typer.testing import CliRunner

from rollwright.cli import app
from rollwright.store import RunStore
from tests.conftest import OFFLINE_TODAY
from tests.support.scripted_llm import ScriptedLLM

runner = CliRunner()


def _vlm_reply(body: dict) -> str:
    """The VLM double: SUCCESS when the agent answered, NOT SUCCESS when it gave no answer."""
    text = json.dumps(body["messages"])
    if "You grade one attempt" in text:
        return "The screenshots show the results.\nNOT SUCCESS" if "(none:" in text else "It is done.\nSUCCESS"
    return '{"made_selection": true}'  # constraint extraction, for the task that has none


def _public_tasks(port: int):
    """Offline tasks whose start URLs name the sites' public-looking aliases (and the shared web's port)."""
    from sites.catalog import public_host
    from tasks.generator import generate

    out = []
    for t in generate(2, seed=5, today=OFFLINE_TODAY, sites=["staylane", "skyscout"], port=port):
        u = urlsplit(t.start_url)
        out.append(t.model_copy(update={"start_url": u._replace(netloc=f"{public_host(t.site)}:{port}").geturl()}))
    return out


class Odd:
    """Two sites of the open web the offline one lacks, by Host header: busy.example.com answers its first
    page load 429 (Retry-After: 1) and serves after; checkpoint.example.com is only ever a bot check."""

    def __init__(self) -> None:
        import time

        from starlette.applications import Starlette
        from starlette.responses import HTMLResponse
        from starlette.routing import Route

        from tests.support.thread_server import ThreadServer

        self.loads: list[tuple[float, int]] = []  # (when, status) of busy's page loads

        def page(request) -> HTMLResponse:
            host = request.headers.get("host", "").split(":")[0]
            if host == "checkpoint.example.com":
                return HTMLResponse("<title>Just a moment...</title><h1>Verify you are human</h1>"
                                    "<button>I am human</button>")
            status = 429 if not self.loads else 200
            self.loads.append((time.monotonic(), status))
            if status == 429:
                return HTMLResponse("", status_code=429, headers={"Retry-After": "1"})
            return HTMLResponse("<title>Busy hotel</title><h1>Rooms in Lisbon</h1><p>Three rooms left.</p>")

        self._http = ThreadServer(Starlette(routes=[Route("/", page)]))
        self.port = self._http.port
        self._http.start()

    def close(self) -> None:
        self._http.stop()


# the scripted teacher gives up at once on a page it cannot use: an episode that ends on a bot check is
# blocked however few observations showed it (blocked_after keeps its default); the politeness figures
# are small so the test waits little
POLITE = """politeness:
  max_concurrent: 1
  min_interval_s: 0.05
  backoff_base_s: 0.5
  challenge_backoff_s: 0.1
"""


def test_live_collect_judge_curate_report_end_to_end(ray_session, sites_server, tmp_path):
    from rollwright.schema import Constraint, Task
    from tasks.files import write_task_file

    port = sites_server.port
    odd = Odd()
    tasks = _public_tasks(port)
    hosts = sorted({urlsplit(t.start_url).hostname for t in tasks})
    lisbon = [Constraint(name="location", value="Lisbon", kind="location")]
    tasks += [Task(task_id=f"busy-{i}", site="busy", start_url=f"http://busy.example.com:{odd.port}/",
                   intent="Find a room in Lisbon.", constraints=lisbon, source="user") for i in range(2)]
    tasks.append(Task(task_id="checkpoint", site="checkpoint", start_url=f"http://checkpoint.example.com:{odd.port}/",
                      intent="Find a room in Lisbon.", constraints=lisbon, source="user"))
    # a public name that resolves to loopback on a port nobody pinned: the proxy must not connect there
    secret = socket.socket()
    secret.bind(("127.0.0.1", 0))
    secret.listen(8)
    secret.setblocking(False)
    tasks.append(Task(task_id="sneaky", site="sneaky", start_url=f"http://sneaky.example.com:{secret.getsockname()[1]}/",
                      intent="Read the page.", source="user"))
    tfile = tmp_path / "tasks.jsonl"
    write_task_file(tfile, tasks)
    resolve = ",".join([f"{h}=127.0.0.1:{port}" for h in hosts] + ["sneaky.example.com=127.0.0.1"]
                       + [f"{h}.example.com=127.0.0.1:{odd.port}" for h in ("busy", "checkpoint")])
    (tmp_path / "live.yaml").write_text(POLITE)
    run = str(tmp_path / "run")
    with ScriptedLLM(_vlm_reply) as vlm:
        r = runner.invoke(app, ["collect", "--tasks", str(tfile), "--live", "--live-resolve", resolve,
                                "--policy", "scripted", "--judge", "rule,webvoyager", "--config", str(tmp_path / "live.yaml"),
                                "--judge-llm", f"{vlm.url};model=scripted", "--curate", "--max-steps", "14",
                                "--concurrency", "6", "--per-pool", "6", "--today", OFFLINE_TODAY.isoformat(),
                                "--progress", "off", "--out", run])
    odd.close()
    assert r.exit_code == 0, r.output
    assert "agree rule vs webvoyager" in r.output, r.output
    with pytest.raises(BlockingIOError):
        secret.accept()  # nothing ever connected to the unpinned loopback port
    secret.close()
    store = RunStore(run)
    trajs = {t.task.task_id: t for t in store.iter_records("trajectories")}
    assert set(trajs) == {t.task_id for t in tasks}
    graded = [b for b in vlm.requests if "You grade one attempt" in json.dumps(b["messages"])]
    assert len(graded) == sum(1 for t in trajs.values() if t.steps)  # one webvoyager call per trajectory
    assert len(vlm.requests) == len(graded) + 1  # and one extraction, for the task without constraints
    shots = [p for b in graded for m in b["messages"] if isinstance(m["content"], list) for p in m["content"]
             if p["type"] == "image_url"]
    for t in tasks[:2]:
        tr = trajs[t.task_id]
        assert tr.status == "stopped" and urlsplit(tr.steps[0].url).hostname == urlsplit(t.start_url).hostname
        assert "No offline site" not in tr.steps[0].axtree and all(s.screenshot for s in tr.steps)  # kept on all
        assert all(s.oracle is None for s in tr.steps)  # no oracle on the live path
    sneaky = trajs["sneaky"]  # the proxy refused its start page: told as the refusal it is, not as a block page
    assert sneaky.status == "error" and sneaky.end_reason == "proxy", sneaky
    assert "refused by the proxy" in sneaky.error and "loopback" in sneaky.error, sneaky.error
    assert shots  # the VLM saw images
    # the 429: busy's next page load waited out its Retry-After; the gate says so
    (t429, first), (t_next, _) = odd.loads[0], odd.loads[1]
    assert first == 429 and t_next - t429 >= 0.9, odd.loads
    busy = store.summary()["collect"]["politeness"]["hosts"]["busy.example.com"]
    assert busy["http_429"] == 1 and busy["backoffs"] >= 1
    # the planted challenge page: blocked, with its reason
    check = trajs["checkpoint"]
    assert check.status == "blocked" and "human check" in (check.error or "") + check.end_reason, [(s.action, s.url, s.axtree[:200]) for s in check.steps]
    collect = store.summary()["collect"]
    assert collect["live"] is True and "accuracy_vs_oracle" not in collect
    pair = collect["agreement"]["pairs"]["rule vs webvoyager"]["success"]
    assert pair["n"] >= 2 and pair["counts"]["both_success"] + pair["counts"]["second_only"] >= 2
    verdicts = list(store.iter_records("verdicts"))
    assert {v.judge for v in verdicts} == {"rule", "webvoyager"}
    assert sum(v.judge == "webvoyager" for v in verdicts) == len(graded)
    # judge again afterwards (nothing left to judge: the summary is rebuilt with the agreement), then report
    with ScriptedLLM(_vlm_reply) as vlm:
        r = runner.invoke(app, ["judge", run, "-j", "rule", "-j", "webvoyager", "--llm-url", vlm.url,
                                "--llm-model", "scripted"])
        assert r.exit_code == 0, r.output
    assert "rule vs webvoyager" in store.summary()["judge"]["agreement"]["pairs"]
    r = runner.invoke(app, ["report", run])
    assert r.exit_code == 0, r.output
    page = (tmp_path / "run" / "report" / "index.html").read_text()
    assert "Judges against each other" in page and "rule vs webvoyager" in page


def test_live_refuses_the_oracle_in_one_line(tmp_path):
    r = runner.invoke(app, ["collect", "--tasks", "webvoyager", "--live", "--judge", "rule,oracle",
                            "--out", str(tmp_path / "r"), "--progress", "off"])
    assert r.exit_code == 2 and "no oracle" in r.output, r.output
    assert len(r.output.strip().splitlines()) == 1 and not (tmp_path / "r").exists()
    r = runner.invoke(app, ["collect", "--tasks", "realweb", "--out", str(tmp_path / "r"), "--progress", "off"])
    assert r.exit_code == 2 and "add --live" in r.output and len(r.output.strip().splitlines()) == 1, r.output


def test_live_policy_covers_the_start_hosts_domains_and_nothing_else():
    from actors.live import LiveSpec, allowed_hosts, parse_resolve, registrable_domain, url_policy
    from tasks.sets import load_tasks

    assert [registrable_domain(h) for h in ("www.booking.com", "us.megabus.com", "www.bbc.co.uk", "10.0.0.1")] \
        == ["booking.com", "megabus.com", "bbc.co.uk", "10.0.0.1"]
    tasks = load_tasks("realweb", today=OFFLINE_TODAY)
    assert len(tasks) == 60 and {t.source for t in tasks} == {"realweb"}
    dated = [t for t in tasks if "2027" in t.intent]  # dated from today: two months on
    assert len(dated) >= 40 and all("March 10, 2027" in t.intent for t in dated)
    pol = url_policy(LiveSpec(allow_hosts=allowed_hosts(tasks)))
    assert pol.check("https://www.booking.com/searchresults.html") is None
    assert pol.check("https://secure.booking.com/book") is None  # the registrable domain's subdomains
    assert pol.check("https://evil.example.org/") is not None
    assert pol.check("http://127.0.0.1:8265/") is not None
    names, pins = parse_resolve({"a.example.com": "127.0.0.1:8700", "b.example.com": "10.1.2.3"})
    assert names == {"a.example.com": "127.0.0.1", "b.example.com": "10.1.2.3"} and pins == ["127.0.0.1:8700"]
    with pytest.raises(ValueError, match="IP"):
        parse_resolve({"a": "not-an-ip"})


def test_live_refuses_what_it_cannot_do_and_points_offline_names_at_the_started_sites():
    from actors.live import LiveError, check_live, with_offline_port
    from rollwright.config import CollectConfig
    from rollwright.schema import Task

    def cfg(**kw):
        return CollectConfig(tasks="webvoyager", out="x", live=True, **kw)

    check_live(cfg(judges=["rule", "webvoyager"], curate=True))  # curation agrees on the per-step judge
    with pytest.raises(LiveError, match="webvoyager judges whole trajectories"):
        check_live(cfg(judges=["webvoyager"], curate=True))
    with pytest.raises(LiveError, match="--sites"):
        check_live(cfg(sites="http://127.0.0.1:8700"))
    t = Task(task_id="a", site="staylane", start_url="https://staylane.example.com/search?q=1", intent="x")
    other = t.model_copy(update={"task_id": "b", "start_url": "https://www.booking.com/"})
    moved = with_offline_port([t, other], cfg(live_resolve={"staylane.example.com": "offline"}), 4321)
    assert [m.start_url for m in moved] == ["http://staylane.example.com:4321/search?q=1", "https://www.booking.com/"]
