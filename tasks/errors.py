"""Errors of the task package, as one small tree.

    TaskError                      base: every error here is one clear line for a person
    ├── TaskFileError              a task file is unreadable or malformed: names file, line and field
    ├── UnknownTaskSet             a set spec that is neither a known set nor an existing file
    ├── DateError                  a date that cannot be parsed, or is outside the allowed window
    ├── GenerationError            the programmatic generator cannot meet its request
    └── LLMTaskError               an LLM answer from which no task could be read

The CLI catches TaskError and prints its message; anything else is a bug.
"""

from __future__ import annotations


class TaskError(Exception):
    """Base of the tree."""


class TaskFileError(TaskError):
    """A malformed task file. `line` is 1-based (None for a whole-file JSON problem)."""

    def __init__(self, file: str, line: int | None, field: str | None, problem: str):
        self.file, self.line, self.field, self.problem = file, line, field, problem
        where = file if line is None else f"{file}:{line}"
        what = f" field '{field}'" if field else ""
        super().__init__(f"{where}:{what} {problem}")


class UnknownTaskSet(TaskError):
    """A task-set spec that names no set and no file."""


class DateError(TaskError):
    """A date that cannot be read or breaks the date rules."""


class GenerationError(TaskError):
    """The generator could not produce what was asked (e.g. too many tasks for the sites)."""


class LLMTaskError(TaskError):
    """An LLM reply from which no usable task could be parsed."""
