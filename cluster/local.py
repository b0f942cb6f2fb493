"""A multi-node Ray cluster on one machine (head + workers, each with its own ports), for tests and trials.

Why: the scale test must show browser actors placed on two nodes and a job
submitted through the Jobs API without a second machine; `ray start` twice
with disjoint port ranges gives two real raylets. `ray stop` would stop every
Ray on the machine, so `stop()` kills only this cluster's processes (those
naming its temp dir), by pid.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cluster.errors import ClusterNotUp


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _ray_exe() -> str:
    return str(Path(sys.executable).with_name("ray"))


class LocalCluster:
    def __init__(self, workers: int = 1, cpus_per_node: int = 1, object_store_mb: int = 150):
        self.workers, self.cpus, self.store_mb = workers, cpus_per_node, object_store_mb
        self.gcs_port, self.dashboard_port = _free_port(), _free_port()
        self.temp_dir = tempfile.mkdtemp(prefix="rw-cluster-", dir="/tmp")
        self.env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0",
                    "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
        self.started_pids: set[int] = set()

    @property
    def address(self) -> str:
        return f"127.0.0.1:{self.gcs_port}"

    @property
    def dashboard(self) -> str:
        return f"http://127.0.0.1:{self.dashboard_port}"

    def _ports(self, base: int) -> list[str]:
        return ["--node-manager-port", str(_free_port()), "--object-manager-port", str(_free_port()),
                "--min-worker-port", str(base), "--max-worker-port", str(base + 199),
                "--runtime-env-agent-port", str(_free_port()), "--dashboard-agent-grpc-port", str(_free_port()),
                "--dashboard-agent-listen-port", str(_free_port()), "--metrics-export-port", str(_free_port())]

    def _ray(self, *args: str) -> None:
        subprocess.run([_ray_exe(), "start", *args, "--num-cpus", str(self.cpus),
                        "--object-store-memory", str(self.store_mb * 2**20), "--disable-usage-stats"],
                       check=True, env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=180)
        self.started_pids |= _pids_under(self.temp_dir)

    def start(self) -> LocalCluster:
        self._ray("--head", "--port", str(self.gcs_port), "--node-ip-address", "127.0.0.1",
                  "--include-dashboard", "true", "--dashboard-host", "127.0.0.1",
                  "--dashboard-port", str(self.dashboard_port), "--temp-dir", self.temp_dir,
                  "--ray-client-server-port", str(_free_port()), *self._ports(21000))
        for i in range(self.workers):
            self._ray("--address", self.address, "--node-ip-address", "127.0.0.1", *self._ports(23000 + 400 * i))
        self._wait_jobs_api()
        return self

    def _wait_jobs_api(self, timeout_s: float = 120) -> None:
        wait_jobs_api(self.dashboard, timeout_s, poll_s=0.5)

    def stop(self) -> None:
        """Kill what this cluster started (its processes and their children), by pid, until none is left."""
        import psutil

        for round_ in range(4):
            procs = []
            for pid in self.started_pids | _pids_under(self.temp_dir):
                try:
                    p = psutil.Process(pid)
                    procs += [p, *p.children(recursive=True)]
                except psutil.Error:
                    pass
            if not procs:
                return
            for p in procs:
                try:
                    p.kill() if round_ else p.send_signal(signal.SIGTERM)
                except psutil.Error:
                    pass
            psutil.wait_procs(procs, timeout=10)
            self.started_pids = set()

    def __enter__(self) -> LocalCluster:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


def _pids_under(temp_dir: str) -> set[int]:
    """Processes whose command line names this cluster's temp dir: its daemons and workers, no one else's."""
    import psutil

    out = set()
    for p in psutil.process_iter(["cmdline"]):
        try:
            if any(temp_dir in c for c in p.info["cmdline"] or []):
                out.add(p.pid)
        except psutil.Error:
            continue
    return out


def wait_jobs_api(dashboard: str, timeout_s: float = 120, poll_s: float = 0.5) -> None:
    """Ask with Ray's own client (it carries whatever authentication the cluster asks for) until the
    Jobs API at `dashboard` answers; ClusterNotUp, with the last error, at the deadline."""
    from ray.job_submission import JobSubmissionClient

    deadline, err = time.monotonic() + timeout_s, None
    while time.monotonic() < deadline:
        try:
            JobSubmissionClient(dashboard).list_jobs()
            return
        except Exception as e:  # not up yet
            err = e
            time.sleep(poll_s)
    raise ClusterNotUp(f"the Jobs API at {dashboard} did not come up: {err}")
