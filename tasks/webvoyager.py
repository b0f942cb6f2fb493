"""The WebVoyager task set (643 tasks on 15 live websites), shipped in tasks/data/.

Why shipped: the file is small, Apache-2.0 (attribution in
tasks/data/WEBVOYAGER_NOTICE.txt), and the pipeline must run offline. Its
tasks carry no ground-truth constraints (its protocol judges success from
screenshots and the answer), and some of them are no longer possible on the
live sites; pruning those is out of scope here.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import pathlib
import tempfile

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


def is_webvoyager_layout(path: str | pathlib.Path) -> bool:
    """True when the file's first record has WebVoyager's fields (web_name, id, ques, web)."""
    from tasks.files import WEBVOYAGER_KEYS

    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.strip():
                    row = json.loads(line)
                    return isinstance(row, dict) and WEBVOYAGER_KEYS <= row.keys()
    except (OSError, ValueError):
        return False
    return False


def write_webvoyager_file(path: str | pathlib.Path, tasks: list[Task]) -> int:
    """Write tasks back in WebVoyager's own layout (so its tools keep reading the file), atomically."""
    p = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        for t in tasks:
            row = {"web_name": t.site, "id": t.task_id, "ques": t.intent, "web": t.start_url}
            f.write(json.dumps(row, ensure_ascii=False) + "\n")
    os.replace(tmp, p)
    return len(tasks)
