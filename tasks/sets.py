"""One resolver from a task-set spec to tasks, for the pipeline and the CLI.

Specs: "bookingarena-local" (120 offline benchmark tasks), "webvoyager"
(643 live-web tasks, booking dates refreshed), "generated:N[:SEED]" (N
programmatic training tasks), or the path of a .jsonl/.json task file.
"""

from __future__ import annotations

import datetime as dt
import pathlib

from rollwright.schema import Task
from tasks.errors import UnknownTaskSet

SETS = ("bookingarena-local", "webvoyager", "generated:N:SEED")


def load_tasks(spec: str, port: int = 8700, today: dt.date | None = None) -> list[Task]:
    """Tasks for `spec`; UnknownTaskSet (one clear line) when it names nothing."""
    spec = spec.strip()
    if spec == "bookingarena-local":
        from tasks.bookingarena import bookingarena_local

        return bookingarena_local(today=today, port=port)
    if spec == "webvoyager":
        from tasks.webvoyager import load_webvoyager

        return load_webvoyager(today=today or dt.date.today())
    if spec.startswith("generated:"):
        parts = spec.split(":")
        try:
            n = int(parts[1])
            seed = int(parts[2]) if len(parts) > 2 and parts[2] else 0
            if len(parts) > 3 or n < 0:
                raise ValueError
        except (ValueError, IndexError):
            raise UnknownTaskSet(f"bad spec {spec!r}: write generated:N or generated:N:SEED (N, SEED integers)") from None
        from tasks.generator import generate

        return generate(n, seed=seed, today=today, port=port)
    path = pathlib.Path(spec)
    if path.is_file():
        from tasks.files import load_task_file

        return load_task_file(path)
    raise UnknownTaskSet(f"{spec!r} is neither a task set ({', '.join(SETS)}) nor an existing task file")
