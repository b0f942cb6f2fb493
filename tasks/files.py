"""Reading and writing task files (JSONL: one Task per line; JSON: a list, or {"tasks": [...]}).

Why strict: a task file feeds hours of collection; a typo in a constraint
must stop the run at load time with the file, line and field that are wrong,
not surface as a judge disagreeing three stages later. Rows in the
WebVoyager layout (web_name, id, ques, web) are accepted too.
"""

from __future__ import annotations

import json
import os
import pathlib
import tempfile
from collections.abc import Iterable
from typing import Any

from pydantic import ValidationError

from rollwright.schema import Task
from tasks.constraints import kind_of, normalise_value
from tasks.errors import TaskFileError

WEBVOYAGER_KEYS = {"web_name", "id", "ques", "web"}


def _field_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _from_webvoyager(row: dict[str, Any]) -> Task:
    return Task(task_id=str(row["id"]), site=str(row["web_name"]), start_url=str(row["web"]),
                intent=str(row["ques"]), source="webvoyager")


def parse_task(row: Any, file: str, line: int | None) -> Task:
    """One record to a validated Task; errors name file, line and field."""
    if not isinstance(row, dict):
        raise TaskFileError(file, line, None, f"must be a JSON object, got {type(row).__name__}")
    if WEBVOYAGER_KEYS <= row.keys() and "intent" not in row:
        missing = [k for k in ("id", "ques", "web") if not str(row.get(k) or "").strip()]
        if missing:
            raise TaskFileError(file, line, missing[0], "is empty")
        return _from_webvoyager(row)
    row = dict(row)
    cons = row.get("constraints")
    if isinstance(cons, list):
        fixed = []
        for i, c in enumerate(cons):
            if not isinstance(c, dict):
                raise TaskFileError(file, line, f"constraints[{i}]", "must be an object with name, value, kind")
            if "name" not in c or not isinstance(c["name"], str) or not c["name"].strip():
                raise TaskFileError(file, line, f"constraints[{i}].name", "is missing or empty")
            if "value" not in c:
                raise TaskFileError(file, line, f"constraints[{i}].value", "is missing")
            kind = c.get("kind") or kind_of(c["name"])
            try:
                value = normalise_value(kind, c["value"])
            except ValueError as e:
                raise TaskFileError(file, line, f"constraints[{i}].value", f"({c['name']}, {kind}) {e}") from None
            fixed.append({**c, "kind": kind, "value": value})
        row["constraints"] = fixed
    try:
        task = Task.model_validate(row)
    except ValidationError as e:
        err = e.errors()[0]
        problem = "is missing" if err["type"] == "missing" else err["msg"].lower()
        raise TaskFileError(file, line, _field_path(tuple(err["loc"])), problem) from None
    for name in ("task_id", "start_url", "intent"):
        if not getattr(task, name).strip():
            raise TaskFileError(file, line, name, "is empty")
    return task


def load_task_file(path: str | os.PathLike[str]) -> list[Task]:
    """All tasks of a .jsonl or .json file, validated; duplicate task ids are an error."""
    p = pathlib.Path(path)
    file = str(p)
    if not p.is_file():
        raise TaskFileError(file, None, None, "no such file")
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise TaskFileError(file, None, None, f"cannot be read ({e})") from None
    rows: list[tuple[int | None, Any]] = []
    if p.suffix == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise TaskFileError(file, e.lineno, None, f"is not valid JSON ({e.msg})") from None
        if isinstance(data, dict) and isinstance(data.get("tasks"), list):
            data = data["tasks"]
        if not isinstance(data, list):
            raise TaskFileError(file, None, None, 'must hold a list of tasks or {"tasks": [...]}')
        rows = [(None, r) for r in data]
        tasks = [parse_task(r, f"{file} (task {i + 1})", None) for i, (_, r) in enumerate(rows)]
    else:
        tasks = []
        for n, raw in enumerate(text.splitlines(), start=1):
            if not raw.strip():
                continue
            try:
                row = json.loads(raw)
            except json.JSONDecodeError as e:
                raise TaskFileError(file, n, None, f"is not valid JSON ({e.msg} at column {e.colno})") from None
            tasks.append(parse_task(row, file, n))
            rows.append((n, row))
    seen: dict[str, int] = {}
    for i, t in enumerate(tasks):
        if t.task_id in seen:
            raise TaskFileError(file, rows[i][0], "task_id", f"duplicates task {t.task_id!r} (task {seen[t.task_id] + 1})")
        seen[t.task_id] = i
    return tasks


def write_task_file(path: str | os.PathLike[str], tasks: Iterable[Task]) -> int:
    """Write tasks as JSONL atomically (temp file + rename); returns the count."""
    p = pathlib.Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    n = 0
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        for t in tasks:
            f.write(t.model_dump_json() + "\n")
            n += 1
    os.replace(tmp, p)
    return n
