"""Run one LLM server process: start, health-check, stop, restart. Plain Python, no Ray.

Why here and plain: the pipeline puts each server in a Ray actor that owns a
ServerProcess; laptops and tests use it directly. The process gets its own
process group (so `vllm serve`'s workers die with it), is told by the kernel
to exit when its owner dies (Linux PR_SET_PDEATHSIG: a killed test run or a
dead actor leaves no orphan holding a GPU), and its output goes to a log file
(a pipe nobody reads would fill and stall the server); failures quote the
log's tail.

    with ServerProcess(HfServeSpec(path=model_dir)) as server:   # starts and waits for /health
        client = server.client(max_concurrency=4)
"""

from __future__ import annotations

import ctypes
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx

from policies.client import ChatClient
from policies.errors import ServerUnavailable
from policies.pool import ServerPool
from policies.specs import HfServeSpec, LaunchSpec, UrlSpec


def _die_with_parent() -> None:
    """Runs in the child before exec: SIGTERM it when the process that started it exits (Linux only)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # 1 = PR_SET_PDEATHSIG
    except OSError:
        pass


_launcher: ThreadPoolExecutor | None = None
_launcher_lock = threading.Lock()


def _spawn(cmd: list[str], **kwargs) -> subprocess.Popen:
    """Popen from one thread that lives as long as this process: the kernel's parent-death signal fires
    when the *thread* that forked exits, so forking from a short-lived thread would kill the server."""
    global _launcher
    with _launcher_lock:
        if _launcher is None:
            _launcher = ThreadPoolExecutor(1, thread_name_prefix="rollwright-server-launcher")
    return _launcher.submit(subprocess.Popen, cmd, **kwargs).result()


def free_port(host: str = "127.0.0.1") -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


class ServerProcess:
    def __init__(self, spec: LaunchSpec, *, port: int | None = None, host: str = "127.0.0.1",
                 env: dict[str, str] | None = None, log_path: str | Path | None = None,
                 startup_timeout_s: float = 900.0):
        self.spec, self.host = spec, host
        self.port = port or free_port(host)
        self.startup_timeout_s = startup_timeout_s
        self.env = {**os.environ, **(env or {})}
        if isinstance(spec, HfServeSpec) and Path(spec.path).is_dir():
            self.env.setdefault("HF_HUB_OFFLINE", "1")  # a local directory needs nothing from the hub
        self.log_path = Path(log_path) if log_path else Path(tempfile.gettempdir()) / f"rollwright-llm-{self.port}.log"
        self._proc: subprocess.Popen | None = None
        self.restarts = 0

    @property
    def root(self) -> str:
        return f"http://{self.host}:{self.port}"

    @property
    def url(self) -> str:
        """The OpenAI-compatible base URL."""
        return self.root + "/v1"

    @property
    def model(self) -> str:
        return self.spec.served_model

    @property
    def pid(self) -> int | None:
        return self._proc.pid if self._proc else None

    def command(self) -> list[str]:
        return self.spec.command(self.port, self.host)

    def client(self, **kwargs) -> ChatClient:
        return ChatClient(self.url, self.model, **kwargs)

    def alive(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def start(self, wait: bool = True) -> None:
        """Spawn the process (unless it runs) and, with `wait`, return only once /health answers.

        A process that is running is not yet a server that is ready: a second start after a timed-out
        one waits for health again. A start that times out stops the process it spawned, so a retry
        begins afresh and nothing is left holding the port or a GPU."""
        if not self.alive():
            self._spawn_process()
        if wait:
            try:
                self.wait_healthy()
            except ServerUnavailable:
                self.stop()
                raise

    def _spawn_process(self) -> None:
        log = open(self.log_path, "ab")
        try:
            self._proc = _spawn(self.command(), stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                          env=self.env, start_new_session=True,
                                          preexec_fn=_die_with_parent if sys.platform == "linux" else None)
        except OSError as e:
            raise ServerUnavailable(f"could not start {self.command()[0]}: {e}") from None
        finally:
            log.close()

    def healthy(self, timeout_s: float = 2.0) -> bool:
        """True when /health (vLLM, transformers serve) or /v1/models (other servers) answers 200."""
        for path in ("/health", "/v1/models"):
            try:
                if httpx.get(self.root + path, timeout=timeout_s).status_code == 200:
                    return True
            except httpx.HTTPError:
                continue
        return False

    def wait_healthy(self, timeout_s: float | None = None) -> None:
        """Block until healthy; ServerUnavailable (with the log tail) if the process exits or time runs out."""
        timeout_s = timeout_s or self.startup_timeout_s
        deadline = time.monotonic() + timeout_s
        delay = 0.1
        while time.monotonic() < deadline:
            if not self.alive():
                code = self._proc.returncode if self._proc else None
                raise ServerUnavailable(f"LLM server exited with code {code} while starting: {self.log_tail()}")
            if self.healthy(timeout_s=1.0):
                return
            time.sleep(delay)
            delay = min(1.0, delay * 1.5)
        raise ServerUnavailable(f"LLM server on port {self.port} not healthy after {timeout_s:g}s: "
                                f"{self.log_tail()}")

    def stop(self, timeout_s: float = 10.0) -> None:
        """SIGTERM to the process group, SIGKILL after `timeout_s`."""
        if self._proc is None:
            return
        if self._proc.poll() is None:
            self._signal(signal.SIGTERM)
            try:
                self._proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self._signal(signal.SIGKILL)
                self._proc.wait(timeout=5)
        self._proc = None

    def kill(self) -> None:
        """SIGKILL the group at once (what a crash looks like to clients)."""
        if self._proc is not None and self._proc.poll() is None:
            self._signal(signal.SIGKILL)
            self._proc.wait(timeout=5)

    def restart(self, wait: bool = True) -> None:
        self.stop()
        self.restarts += 1
        self.start(wait=wait)

    def log_tail(self, chars: int = 800) -> str:
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return "(no log)"
        return " ".join(text[-chars:].split()) or "(empty log)"

    def _signal(self, sig: int) -> None:
        try:
            os.killpg(self._proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    def __enter__(self) -> ServerProcess:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def discover_model(url: str, timeout_s: float = 5.0) -> str:
    """The first model a running server lists at /v1/models."""
    base = url.rstrip("/")
    try:
        resp = httpx.get(base + "/models", timeout=timeout_s)
        resp.raise_for_status()
        return resp.json()["data"][0]["id"]
    except (httpx.HTTPError, ValueError, KeyError, IndexError, TypeError) as e:
        raise ServerUnavailable(f"cannot list the models of {base}: {type(e).__name__}: {e}") from None


def pool_for_urls(spec: UrlSpec, **client_kwargs) -> ServerPool:
    """A ServerPool over already-running servers; the model is asked of the first when the spec names none."""
    model = spec.model or discover_model(spec.urls[0])
    return ServerPool([ChatClient(u, model, **client_kwargs) for u in spec.urls])
