"""The WebVoyager task set (643 tasks on 15 live websites), shipped in tasks/data/.

Why shipped: the file is small, Apache-2.0 (attribution in
tasks/data/WEBVOYAGER_NOTICE.txt), and the pipeline must run offline. Its
tasks carry no ground-truth constraints (its protocol judges success from
screenshots and the answer), and some of them are no longer possible on the
live sites; pruning those is out of scope here.
"""

from __future__ import annotations

import datetime as dt
import pathlib

from rollwright.schema import Task
from tasks.files import load_task_file
from tasks.refresh import refresh_tasks

DATA = pathlib.Path(__file__).with_name("data") / "WebVoyager_data.jsonl"


def load_webvoyager(path: str | pathlib.Path | None = None, today: dt.date | None = None) -> list[Task]:
    """All WebVoyager tasks; with `today`, booking and flight dates are moved into the window."""
    tasks = load_task_file(path or DATA)
    if today is not None:
        tasks, _ = refresh_tasks(tasks, today)
    return tasks
