"""Environment for a Ray that rollwright starts on this machine (collect, train, the tests' Ray)."""

from __future__ import annotations

import os


def one_machine_env() -> None:
    """Environment for a Ray started here, on one machine: Ray's own helper processes sized for it.

    Each is a process of its own that imports Ray (seconds of CPU on a small machine), measured on a
    2-core one in a training job of 8 steps: Ray Data's parquet reader starts 8 footer-reading actors per
    read, for the sake of many files on a cluster's many nodes (one reads a run's shards here), and Ray
    Train watches for node preemption, which a single machine does not have. With these, the job took
    58 s instead of 68. Set before Ray starts (its workers inherit them); a cluster keeps its own."""
    os.environ.setdefault("RAY_DATA_PARQUET_FOOTER_NUM_ACTORS", "1")
    os.environ.setdefault("RAY_TRAIN_ENABLE_PREEMPTION_WATCHER", "0")
