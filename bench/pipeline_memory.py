"""The pipeline benchmark's memory figures (bench.pipeline runs them and reports them).

1. peak PSS of a whole collect's process tree (driver, raylet, GCS, actors, Chromium), sampled while a
   collect of many tasks runs in a process of its own, with a policy that stops at once, so the run is
   about the pipeline's own bookkeeping;
2. Chromium's PSS with k sessions open against 1: the memory one more concurrent episode costs.
"""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from bench._machine import communicate_sampling

ROOT = Path(__file__).resolve().parent.parent


class StopPolicy:
    """Stops at the first observation: an episode is one page load and one observation."""

    name = "stop"

    async def act(self, task: Any, observation: Any, history: list) -> Any:
        from policies.base import Decision

        return Decision(action="stop [bench]", reasoning="")


def make_stop_policy(**_: Any) -> StopPolicy:
    return StopPolicy()


# ---------------------------------------------------------------- 2. memory, 1,000 tasks vs 100
def _kind(p: Any) -> str:
    cmd = " ".join(p.cmdline()[:3])
    for key in ("gcs_server", "raylet", "chromium", "playwright", "dashboard", "log_monitor"):
        if key in cmd:
            return key
    return p.name() if p.name().startswith("ray::") else ("driver" if "_child_collect" in cmd else p.name())


def tree_pss(pid: int, by_kind: dict[str, int] | None = None) -> int:
    import psutil

    total = 0
    try:
        procs = [psutil.Process(pid), *psutil.Process(pid).children(recursive=True)]
    except psutil.Error:
        return 0
    for p in procs:
        try:
            v = p.memory_full_info().pss
            total += v
            if by_kind is not None:
                k = _kind(p)
                by_kind[k] = by_kind.get(k, 0) + v
        except psutil.Error:
            pass
    return total


def peak_collect_pss(n: int, port_info: dict[str, Any], concurrency: int) -> dict[str, Any]:
    """A collect in its own process (with its own local Ray); PSS of its tree sampled every 0.5 s."""
    out = tempfile.mkdtemp(prefix=f"rw-bench-{n}-")
    code = ("import json,sys\nsys.path.insert(0,%r)\nfrom bench.pipeline_memory import _child_collect\n"
            "_child_collect(%d, json.loads(sys.argv[1]), %r, %d)\n") % (str(ROOT), n, out, concurrency)
    proc = subprocess.Popen([sys.executable, "-c", code, json.dumps(port_info)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    peak, at_peak = 0, {}

    def sample() -> None:
        nonlocal peak, at_peak
        kinds: dict[str, int] = {}
        v = tree_pss(proc.pid, kinds)
        if v > peak:
            peak, at_peak = v, kinds

    log, _ = communicate_sampling(proc, sample, 0.5)
    if proc.returncode != 0:
        raise RuntimeError(log[-2000:])
    summary = json.loads(log.strip().splitlines()[-1])
    return {"tasks": n, "peak_pss_mib": peak / 2**20, "episodes": summary["episodes"], "wall_s": summary["wall_s"],
            "at_peak_mib": {k: round(v / 2**20, 1) for k, v in sorted(at_peak.items(), key=lambda kv: -kv[1])}}


def _child_collect(n: int, info: dict[str, Any], out: str, concurrency: int) -> None:
    from actors.pipeline import collect
    from bench._sites_process import tasks_at
    from rollwright.config import CollectConfig

    tasks = tasks_at(f"generated:{n}:7", info["port"])[:n]
    cfg = CollectConfig(tasks="bench", policy="bench.pipeline_memory:make_stop_policy", out=out, concurrency=concurrency,
                        per_pool=concurrency, max_steps=2, progress="off")
    s = collect(cfg, sites_info=info, tasks=tasks)
    print(json.dumps(s), flush=True)


# ---------------------------------------------------------------- 3. memory per concurrent episode
async def per_episode_pss(info: dict[str, Any], start_urls: list[str], k: int = 8) -> dict[str, Any]:
    import psutil

    from webenv import Browser, UrlPolicy

    def chromium_pss(browser: Any) -> int:
        root = psutil.Process(browser.pid)
        return sum(p.memory_full_info().pss for p in [root, *root.children(recursive=True)])

    async with Browser.launch(headless=True, host_map=info["host_map"]) as browser:
        pol = UrlPolicy.offline(info["hosts"], info["port"])
        one = await browser.new_session(start_urls[0], policy=pol)
        await one.observe()
        await asyncio.sleep(1.0)
        base = chromium_pss(browser)
        more = []
        for url in start_urls[1:k]:
            s = await browser.new_session(url, policy=pol)
            await s.observe()
            more.append(s)
        await asyncio.sleep(1.0)
        full = chromium_pss(browser)
        for s in [one, *more]:
            await s.close()
    return {"pss_1_mib": base / 2**20, f"pss_{k}_mib": full / 2**20, "per_episode_mib": (full - base) / 2**20 / (k - 1)}
