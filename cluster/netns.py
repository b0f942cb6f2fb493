"""A Ray cluster of several hosts on one machine: the head in the root network namespace, each worker
in a network namespace of its own, joined by a bridge. For tests and trials; needs root.

Why namespaces: two raylets on one loopback (cluster.local.LocalCluster) hide every address bug,
since a service bound to 127.0.0.1 answers on "both machines". Here each worker has its own
loopback and one routable address, so a pool that reached its sites or an LLM server on 127.0.0.1
of another node fails as it would across real machines.

Addresses come from 198.18.0.0/15 (set aside for network benchmarking, RFC 2544): one /24 per
cluster, the head on .1 (the bridge's address in the root namespace), worker i on .(10 + i). All
traffic stays between these namespaces: no route leaves the bridge.

    with NetnsCluster(workers=2) as c:          # cluster.netns.refused() says why not, or None
        c.address, c.dashboard                  # GCS host:port, Jobs API URL
        c.kill_worker(0)                        # its raylet and everything else in its namespace
        c.add_worker()

Teardown kills every process in each namespace and the head's processes (those naming its temp
dir or its GCS address), by pid, then deletes the namespaces and the bridge, whatever state a test
left them in; what a killed test run left is removed by the next cluster (cluster.namespaces).
"""

from __future__ import annotations

import ipaddress
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from cluster.errors import ClusterNotUp, NamespacesRefused
from cluster.local import wait_jobs_api
from cluster.namespaces import PREFIX, free_subnet, ip, kill, kill_namespace, ns_pids, refused, sweep_stale

# the head's GCS declares a node dead after three missed half-second health checks (default: 5 of 3 s);
# no metrics or task events (nothing reads them here, and on two cores they cost seconds)
CLUSTER_ENV = {"RAY_health_check_initial_delay_ms": "1000", "RAY_health_check_period_ms": "500",
               "RAY_health_check_timeout_ms": "1000", "RAY_health_check_failure_threshold": "3",
               "RAY_enable_metrics_collection": "0", "RAY_task_events_report_interval_ms": "0"}


def _free_ports(host: str, n: int) -> list[int]:
    """`n` distinct ports free on `host` now (held open together, so no two are the same)."""
    import socket

    socks = [socket.socket() for _ in range(n)]
    try:
        for s in socks:
            s.bind((host, 0))
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


@dataclass
class Worker:
    index: int
    ns: str
    veth: str
    ip: str
    alive: bool = False
    node_id: str = ""  # Ray's id for it, once the GCS has it
    temp_dir: str = ""  # its own disk: see NetnsCluster._new_worker


class NetnsCluster:
    def __init__(self, workers: int = 2, cpus_per_worker: int = 1, object_store_mb: int = 100,
                 memory_mb: int = 2048, env: dict[str, str] | None = None):
        self.n_workers, self.cpus, self.store_mb, self.memory_mb = workers, cpus_per_worker, object_store_mb, memory_mb
        self.tag = str(os.getpid())
        self.bridge = f"rwb{self.tag}"
        self.net: ipaddress.IPv4Network | None = None
        self.workers: list[Worker] = []
        self.temp_dir = tempfile.mkdtemp(prefix="rw-netns-", dir="/tmp")
        self.gcs_port = self.dashboard_port = 0
        self.env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0", **CLUSTER_ENV, **(env or {}),
                    "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
        self.env.pop("RAY_ADDRESS", None)
        self._head_pids: set[int] = set()

    # ------------------------------------------------------------ addresses
    @property
    def head_ip(self) -> str:
        assert self.net is not None, "start() first"
        return str(self.net.network_address + 1)

    @property
    def address(self) -> str:
        return f"{self.head_ip}:{self.gcs_port}"

    @property
    def dashboard(self) -> str:
        return f"http://{self.head_ip}:{self.dashboard_port}"

    def worker_ip(self, index: int) -> str:
        assert self.net is not None
        return str(self.net.network_address + 10 + index)

    # ------------------------------------------------------------ lifecycle
    def _ray_start(self, args: list[str], ns: str | None = None) -> subprocess.Popen:
        ray = str(Path(sys.executable).with_name("ray"))
        cmd = [ray, "start", *args, "--object-store-memory", str(self.store_mb * 2**20),
               "--memory", str(self.memory_mb * 2**20), "--disable-usage-stats"]
        if ns:
            cmd = ["ip", "netns", "exec", ns, *cmd]
        return subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    @staticmethod
    def _started(proc: subprocess.Popen, what: str) -> bool:
        """True once `ray start` succeeded; False when its raylet did not register within Ray's fixed 30 s
        (a loaded machine: worth another try); ClusterNotUp on any other failure."""
        try:
            _, err = proc.communicate(timeout=180)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise ClusterNotUp(f"`ray start` of the {what} did not return within 180 s") from None
        if proc.returncode == 0:
            return True
        if "timed out during startup" in err:
            return False
        raise ClusterNotUp(f"`ray start` of the {what} failed: {err.strip().splitlines()[-1:]}")

    def start(self) -> NetnsCluster:
        why = refused()
        if why:
            raise NamespacesRefused(why)
        sweep_stale()
        self.net = free_subnet()
        try:
            ip("link", "add", self.bridge, "type", "bridge")
            ip("addr", "add", f"{self.head_ip}/24", "dev", self.bridge)
            ip("link", "set", self.bridge, "up")
            h = self.head_ip
            flags = ["--node-manager-port", "--object-manager-port", "--runtime-env-agent-port",
                     "--dashboard-agent-grpc-port", "--dashboard-agent-listen-port", "--metrics-export-port",
                     "--ray-client-server-port"]
            # the head shares the root namespace with every other Ray here: each of its ports chosen free
            self.gcs_port, self.dashboard_port, *ports = _free_ports(h, 2 + len(flags))
            head = ["--head", "--node-ip-address", h, "--port", str(self.gcs_port), "--num-cpus", "0",
                    "--include-dashboard", "true", "--dashboard-host", h, "--dashboard-port", str(self.dashboard_port),
                    "--temp-dir", self.temp_dir, *[a for f, p in zip(flags, ports) for a in (f, str(p))]]
            head_start = self._ray_start(head)
            new = [self._new_worker() for _ in range(self.n_workers)]
            self._wait_gcs(head_start)  # the workers join as soon as the GCS answers, while the head's
            self._join(new, head=head_start)  # dashboard is still coming up
            self._wait_jobs_api()
        except BaseException:
            self.stop()
            raise
        return self

    def _new_worker(self) -> Worker:
        """A namespace with its end of a veth pair on the bridge and the next address (no Ray in it yet)."""
        i = len(self.workers)
        # a temp dir of its own, as a machine has its own disk: each node's runtime-env agent deletes and
        # unpacks a job's working_dir afresh in its temp dir, so nodes sharing one would delete the files
        # another node's workers are importing (a job failed at once with "No such file" that way)
        w = Worker(i, f"{PREFIX}-{self.tag}-{i}", f"rwv{self.tag}-{i}", self.worker_ip(i),
                   temp_dir=tempfile.mkdtemp(prefix=f"rw-netnode-{self.tag}-{i}-", dir="/tmp"))
        self.workers.append(w)
        ip("netns", "add", w.ns)
        ip("link", "add", w.veth, "type", "veth", "peer", "name", "eth0", "netns", w.ns)
        ip("link", "set", w.veth, "master", self.bridge, "up")
        ip("addr", "add", f"{w.ip}/24", "dev", "eth0", ns=w.ns)
        ip("link", "set", "eth0", "up", ns=w.ns)
        ip("link", "set", "lo", "up", ns=w.ns)
        w.alive = True
        return w

    def _wait_gcs(self, head_start: subprocess.Popen, timeout_s: float = 120.0) -> None:
        """Until the head's GCS accepts connections (the head's `ray start` goes on meanwhile)."""
        import socket

        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if head_start.poll() not in (None, 0):
                self._started(head_start, "head")  # raises with its error
            try:
                with socket.create_connection((self.head_ip, self.gcs_port), timeout=1):
                    return
            except OSError:
                time.sleep(0.1)
        raise ClusterNotUp(f"the head's GCS at {self.address} did not answer within {timeout_s:.0f} s")

    def _join(self, new: list[Worker], tries: int = 3, head: subprocess.Popen | None = None) -> None:
        """`ray start` in each new namespace, side by side (and beside the head's, when given); one whose
        raylet was too slow to register is cleared out and started again. Returns once the GCS counts
        them all alive."""
        todo = new
        for attempt in range(tries):
            # no log monitor on the workers (a process each, on 2 cores): their logs stay in their temp dirs
            procs = [(w, self._ray_start(["--address", self.address, "--node-ip-address", w.ip,
                                          "--num-cpus", str(self.cpus), "--include-log-monitor", "false",
                                          "--temp-dir", w.temp_dir], ns=w.ns))
                     for w in todo]
            if head is not None and attempt == 0:
                if not self._started(head, "head"):
                    raise ClusterNotUp("the head's raylet did not register with its GCS within 30 s")
                self._head_pids |= self._head_processes()
            todo = [w for w, proc in procs if not self._started(proc, f"worker {w.index}")]
            for w in todo:
                kill_namespace(w.ns)
            if not todo:
                break
        if todo:
            raise ClusterNotUp(f"workers {[w.index for w in todo]} did not register within 30 s, {tries} times")
        self.wait_nodes(1 + sum(w.alive for w in self.workers))

    def add_worker(self) -> Worker:
        """One more worker namespace joining the running cluster; returns once the GCS counts it alive."""
        w = self._new_worker()
        self._join([w])
        return w

    def kill_worker(self, index: int) -> int:
        """What a machine's death looks like to the cluster: SIGKILL every process in the worker's
        namespace (raylet, workers, Chromium, servers) and cut its link. Returns how many died."""
        w = self.workers[index]
        pids = ns_pids(w.ns)
        kill_namespace(w.ns)
        ip("link", "set", w.veth, "down", check=False)
        w.alive = False
        return len(pids)

    def nodes(self) -> list[dict]:
        """The cluster's nodes as its GCS sees them: node_id, node_ip, state (ALIVE or DEAD)."""
        from ray.util.state import list_nodes

        return [{"node_id": n.node_id, "node_ip": n.node_ip, "state": n.state, "is_head": n.is_head_node}
                for n in list_nodes(address=self.dashboard, timeout=10, raise_on_missing_output=False)]

    def node_id(self, ip: str) -> str:
        alive = [n["node_id"] for n in self.nodes() if n["node_ip"] == ip and n["state"] == "ALIVE"]
        if not alive:
            raise ClusterNotUp(f"no alive node at {ip}")
        return alive[0]

    def wait_nodes(self, alive: int, timeout_s: float = 180.0) -> None:
        """Until the GCS counts exactly `alive` live nodes (polled; a dead node is noticed in seconds)."""
        deadline, seen = time.monotonic() + timeout_s, None
        while time.monotonic() < deadline:
            try:
                nodes = self.nodes()
            except Exception:  # the dashboard is not up yet
                nodes = []
            live = {n["node_ip"]: n["node_id"] for n in nodes if n["state"] == "ALIVE"}
            seen = len(live)
            if seen == alive:
                for w in self.workers:
                    w.node_id = live.get(w.ip, w.node_id)
                return
            time.sleep(0.25)
        raise ClusterNotUp(f"expected {alive} alive nodes, the GCS counts {seen}")

    def _wait_jobs_api(self, timeout_s: float = 120) -> None:
        wait_jobs_api(self.dashboard, timeout_s, poll_s=0.25)

    def stop(self) -> None:
        """Kill everything this cluster started and remove its namespaces, links and temp dir."""
        for _ in range(4):  # all at once (a dying raylet may still fork: look again until nothing is left)
            pids = self._head_pids | self._head_processes()
            for w in self.workers:
                pids |= set(ns_pids(w.ns))
            self._head_pids = set()
            if not pids:
                break
            kill(pids)
        for w in self.workers:
            ip("netns", "del", w.ns, check=False)
            ip("link", "del", w.veth, check=False)
        ip("link", "del", self.bridge, check=False)
        for d in [self.temp_dir, *(w.temp_dir for w in self.workers)]:
            shutil.rmtree(d, ignore_errors=True)

    def _head_processes(self) -> set[int]:
        """Processes naming this cluster's temp dir (its daemons and workers) or its GCS address (Ray's
        client server names only that), no one else's."""
        marks = [self.temp_dir, *([self.address] if self.gcs_port else [])]
        return set().union(*(_pids_under(m) for m in marks))

    def __enter__(self) -> NetnsCluster:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


def _pids_under(temp_dir: str) -> set[int]:
    from cluster.local import _pids_under as under

    return under(temp_dir)
