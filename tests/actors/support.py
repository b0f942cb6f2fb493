"""Pieces the pipeline tests run on: a tiny multi-page site on 127.0.0.1 and a policy that walks it.

Real HTTP (uvicorn), real Chromium, real Ray; the policy is a plain rule
(click the element named "Next" until the page says done), so the tests do
not depend on the scripted teacher. Fault hooks: `crash_at` kills this
actor's Chromium, `die_at` kills the actor process, each once per marker file;
`doom` (a marker path) dooms the first actor that meets a task with `doom=1` in
its URL: that actor's process (Ray keeps its id across restarts) then exits on
every step it takes, so it runs through its restarts and stays dead.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse
from starlette.routing import Route

from rollwright.schema import Task
from tests.support.thread_server import ThreadServer

HOST = "walk.test"


def _page(request: Request) -> HTMLResponse:
    n = int(request.path_params.get("n", 0))
    pages = int(request.query_params.get("pages", "3"))
    if n >= pages:
        return HTMLResponse("<title>Done</title><h1>All done</h1><p>walk finished</p>")
    nxt = f"/p/{n + 1}?pages={pages}"
    return HTMLResponse(f"<title>Page {n}</title><h1>Page {n}</h1><a href='{nxt}'>Next</a>"
                        f"<button onclick=\"document.title='noop'\">Other</button>")


def _bot(request: Request) -> HTMLResponse:
    return HTMLResponse("<title>Security check</title><h1>Verify you are human</h1><button>I am human</button>")


class WalkSite:
    def __init__(self) -> None:
        self._http = ThreadServer(Starlette(routes=[Route("/", _page), Route("/p/{n:int}", _page), Route("/bot", _bot)]))
        self.port = self._http.port

    def start(self) -> WalkSite:
        self._http.start()
        return self

    def stop(self) -> None:
        self._http.stop()

    def info(self) -> dict[str, Any]:
        return {"port": self.port, "host_map": {HOST: "127.0.0.1"}, "hosts": [HOST], "oracle_url": None}

    def tasks(self, n: int, pages: int = 3, path: str = "/", delay: float | None = None, prefix: str = "walk",
              doom: bool = False) -> list[Task]:
        q = f"?pages={pages}" + (f"&delay={delay}" if delay is not None else "") + ("&doom=1" if doom else "")
        return [Task(task_id=f"{prefix}-{i:04d}", site="walk", start_url=f"http://{HOST}:{self.port}{path}{q}",
                     intent=f"walk to the end ({i})", source="user") for i in range(n)]


class Decision:
    """Shaped like policies.base.Decision (reasoning, action, latency_ms, llm_tokens, parse_error)."""

    def __init__(self, action: str | None, reasoning: str = "") -> None:
        self.action, self.reasoning, self.latency_ms, self.llm_tokens, self.parse_error = action, reasoning, 0.0, 0, None


def _once(marker: str | None) -> bool:
    """True the first time a marker file is claimed (across processes and restarts)."""
    if not marker:
        return False
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    os.close(fd)
    return True


class WalkPolicy:
    name = "walk"

    def __init__(self, crash_at: int | None = None, die_at: int | None = None, marker: str | None = None,
                 delay_s: float = 0.0, crashes: int = 1, doom: str | None = None) -> None:
        self.crash_at, self.die_at, self.marker, self.delay_s = crash_at, die_at, marker, delay_s
        self.crashes, self.doom = crashes, doom

    async def act(self, task: Task, observation: Any, history: list) -> Decision:
        import asyncio

        m = re.search(r"[?&]delay=([0-9.]+)", task.start_url)  # a task may ask for a slow agent
        delay = float(m.group(1)) if m else self.delay_s
        if delay:
            await asyncio.sleep(delay)
        t = len(history)
        if self.doom:
            _doom(self.doom, "doom=1" in task.start_url)
        if self.crash_at is not None and t == self.crash_at and any(
                _once(f"{self.marker}.{i}") for i in range(self.crashes)):
            _kill_my_chromium()
            await asyncio.sleep(0.5)
        if self.die_at is not None and t == self.die_at and _once(self.marker):
            os._exit(1)
        if "security check" in (observation.title or "").lower():
            m = re.search(r"\[(\d+)\][^\n]*I am human", observation.axtree or "")
            return Decision(f"click [{m.group(1)}]" if m else "stop [stuck]")
        if "done" in (observation.title or "").lower():
            return Decision("stop [done]")
        m = re.search(r"\[(\d+)\][^\n]*Next", observation.axtree or "")
        return Decision(f"click [{m.group(1)}]" if m else "stop [lost]")


def _doom(marker: str, claim: bool) -> None:
    import ray

    me = ray.get_runtime_context().get_actor_id()
    if claim and _once(marker + ".claimed"):
        Path(marker).write_text(me)
    if Path(marker).exists() and Path(marker).read_text() == me:
        os._exit(1)


def make_policy(**kw: Any) -> WalkPolicy:
    return WalkPolicy(**kw)


def _kill_my_chromium() -> None:
    import signal

    import psutil

    for child in psutil.Process().children(recursive=True):
        try:
            if "chrom" in child.name().lower():
                os.kill(child.pid, signal.SIGKILL)
        except psutil.Error:
            pass


def chromium_pids(under: str = "/tmp/rw-ray-") -> set[int]:
    """Headless Chromium processes started below a Ray worker of a test session (temp dir `under`),
    so other browsers on a shared machine do not count."""
    import psutil

    out = set()
    for p in psutil.process_iter(["name", "cmdline"]):
        try:
            if "chrom" not in (p.info["name"] or "").lower() or not any(
                    "--headless" in c for c in p.info["cmdline"] or []):
                continue
            if any(under in " ".join(a.cmdline()) for a in p.parents()):
                out.add(p.pid)
        except psutil.Error:
            pass
    return out


def touch(path: Path) -> str:
    return str(path)
