"""What a benchmark's figures depend on besides the code: the cores, how busy they were, the Chromium, the date.

Absolute times on a shared machine move with its load, so every section of RESULTS.md states the load at
the start and at the end of the run that produced it; ratios measured side by side are the figures to trust.
"""

from __future__ import annotations

import datetime as dt
import os
import shutil
import subprocess
import threading
import time
from dataclasses import dataclass, field


def chromium_version() -> str:
    """The version line of the Chromium the browser env launches ("not installed" when there is none)."""
    exe = os.environ.get("ROLLWRIGHT_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    try:
        out = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return "not installed"
    words = out.split()
    return " ".join(words[:2]) if len(words) >= 2 else "unknown"


def gpu() -> str:
    """`nvidia-smi`'s GPU names, or "no GPU" (the benchmarks here run on CPU either way)."""
    if not shutil.which("nvidia-smi"):
        return "no GPU"
    try:
        out = subprocess.run(["nvidia-smi", "--query-gpu=name", "--format=csv,noheader"], capture_output=True,
                             text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return "no GPU"
    return ", ".join(out.splitlines()) or "no GPU"


@dataclass
class Run:
    """One benchmark run: started when created, described (with the load at its end) by `describe()`."""

    started: dt.datetime = field(default_factory=lambda: dt.datetime.now().astimezone())
    t0: float = field(default_factory=time.monotonic)
    load_start: float = field(default_factory=lambda: os.getloadavg()[0])

    def describe(self) -> str:
        load_end = os.getloadavg()[0]
        took = time.monotonic() - self.t0
        return (f"Machine: {os.cpu_count()} cores, load average (1 min) {self.load_start:.1f} at the start and "
                f"{load_end:.1f} at the end; {chromium_version()}; {gpu()}. "
                f"Date: {self.started:%Y-%m-%d %H:%M %Z}, {took / 60:.1f} min.")


def target(ok: bool) -> str:
    """How a figure's target reads in RESULTS.md."""
    return "met" if ok else "**NOT met**"


def busy_share(window_s: float = 0.5) -> float:
    """The share of the machine's CPU time that went to work over the next `window_s` (Linux /proc/stat)."""
    def read() -> tuple[int, int]:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
        return sum(v) - v[3] - v[4], sum(v)
    b0, t0 = read()
    time.sleep(window_s)
    b1, t1 = read()
    return (b1 - b0) / max(1, t1 - t0)


def at_rest(threshold: float = 0.25, max_s: float = 15.0) -> float:
    """Wait until the machine is at rest (under `threshold` of its CPU busy for half a second), at most
    `max_s`; returns the seconds waited. Why: what a run leaves behind (processes exiting, a Ray replacing
    the workers of actors it killed) would otherwise land in the next run's timed window, and penalise
    whichever kind of run comes next."""
    start = time.monotonic()
    while time.monotonic() - start < max_s:
        if busy_share() < threshold:
            break
    return time.monotonic() - start


def communicate_sampling(proc: subprocess.Popen, sample, every_s: float,
                         timeout_s: float = 3600) -> tuple[str | None, str | None]:
    """`proc.communicate()`, with `sample()` called at once and then every `every_s` in a thread while the child
    runs. Why: what a benchmark reads of a child's process tree (its memory, its descendants' CPU) exists only
    while the child does."""
    stop = threading.Event()

    def loop() -> None:
        sample()
        while not stop.wait(every_s):
            sample()

    th = threading.Thread(target=loop, daemon=True)
    th.start()
    try:
        return proc.communicate(timeout=timeout_s)
    finally:
        stop.set()
        th.join()
