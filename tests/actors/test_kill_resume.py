"""Exactly-once: SIGKILL the driver at random moments, resume, and get every record exactly once."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time

import pytest

from rollwright.schema import traj_id
from rollwright.store import RunStore
from tests.actors.support import chromium_pids


def _committed(out) -> int:
    return len(RunStore(str(out)).ids("trajectories", "traj_id"))


def _driver(address, port, out, resume, n):
    cmd = [sys.executable, "-m", "tests.actors.walk_driver", "--address", address, "--port", str(port),
           "--n", str(n), "--out", str(out)] + (["--resume"] if resume else [])
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            cwd=os.getcwd(), start_new_session=True)


@pytest.mark.slow
def test_sigkill_at_random_points_then_resume_gives_each_record_once(ray_session, walk_site, tmp_path):
    address = ray_session.get_runtime_context().gcs_address
    out, n = tmp_path / "run", 6
    rng = random.Random(int(os.environ.get("KILL_SEED", time.time())))
    before = chromium_pids()
    kills = []
    # kill 1 at a random moment of start-up; kills 2-3 at a random moment after the next commit landed
    for i in range(3):
        proc = _driver(address, walk_site.port, out, i > 0, n)
        target = None if i == 0 else _committed(out) + 1
        t0 = time.time()
        while proc.poll() is None and target is not None and _committed(out) < target and time.time() - t0 < 120:
            time.sleep(0.05)
        delay = rng.uniform(0.5, 4.0) if i == 0 else rng.uniform(0.0, 1.5)
        try:
            proc.wait(timeout=delay)
        except subprocess.TimeoutExpired:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait()
        kills.append((round(time.time() - t0, 2), _committed(out)))
    print("kill moments (s after start, records committed):", kills)
    proc = _driver(address, walk_site.port, out, True, n)
    log, _ = proc.communicate(timeout=180)
    assert proc.returncode == 0, log[-2000:]
    rows = RunStore(str(out)).read_table("trajectories", columns=["traj_id", "status"]).to_pylist()
    ids = [r["traj_id"] for r in rows]
    assert len(ids) == len(set(ids)), f"duplicates after kills {kills}"
    assert set(ids) == {traj_id(f"walk-{i:04d}", "walk", 0, 0) for i in range(n)}, f"kills {kills}"
    assert all(r["status"] == "stopped" for r in rows)
    verdicts = RunStore(str(out)).read_table("verdicts", columns=["traj_id", "judge", "t"]).to_pylist()
    keys = [(v["traj_id"], v["judge"], v["t"]) for v in verdicts]
    assert len(keys) == len(set(keys)) and {k[0] for k in keys} == set(ids)  # verdicts once, none orphaned
    assert len(keys) == 5 * n  # 4 clicks + stop per episode, one rule verdict each
    deadline = time.time() + 20  # browsers of killed drivers go with their actors
    while chromium_pids() - before and time.time() < deadline:
        time.sleep(0.5)
    assert not (chromium_pids() - before)
