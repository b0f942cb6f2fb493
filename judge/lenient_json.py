"""Reading the JSON an LLM wrote, however it wrote it.

Why lenient: judges reason in prose and then write JSON, often fenced, with
trailing commas, booleans as strings or Python literals (the paper's own
example has trailing commas and "True"), comments, or single quotes. We look
for the last JSON value in the reply that can be repaired and read; only
when none can, `AnswerUnparseable` says so.
"""

from __future__ import annotations

import ast
import json
import re
from typing import Any

from judge.errors import AnswerUnparseable

_FENCE = re.compile(r"```[a-zA-Z]*\s*\n?(.*?)```", re.S)
_TRAILING_COMMA = re.compile(r",(\s*[}\]])")
_LINE_COMMENT = re.compile(r"(?m)^\s*//.*$|(?<=[,{\[])\s*//[^\n]*")
_BARE_KEY = re.compile(r'([{,]\s*)([A-Za-z_][\w \-]*?)(\s*:)(?!//)')
_PY_LITERAL = {"True": "true", "False": "false", "None": "null"}


def _spans(text: str) -> list[tuple[int, int]]:
    """Outer-level balanced {...} / [...] spans, skipping over double-quoted strings."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text[i] not in "{[":
            i += 1
            continue
        depth, j, in_str = 0, i, False
        while j < n:
            c = text[j]
            if in_str:
                if c == "\\":
                    j += 1
                elif c == '"':
                    in_str = False
            elif c == '"':
                in_str = True
            elif c in "{[":
                depth += 1
            elif c in "}]":
                depth -= 1
                if depth == 0:
                    out.append((i, j + 1))
                    break
            j += 1
        i = j + 1 if depth == 0 and j < n else i + 1
    return out


def _outside_strings(text: str, fn) -> str:
    parts = re.split(r'("(?:\\.|[^"\\])*")', text)
    return "".join(p if k % 2 else fn(p) for k, p in enumerate(parts))


def _repair(text: str) -> str:
    t = text.strip()
    if '"' not in t and "'" in t:
        t = re.sub(r"'((?:\\.|[^'\\])*)'", lambda m: json.dumps(m.group(1)), t)
    t = _outside_strings(t, lambda p: _LINE_COMMENT.sub("", p))
    t = _outside_strings(t, lambda p: re.sub(r"\b(True|False|None)\b", lambda m: _PY_LITERAL[m.group(1)], p))
    t = _outside_strings(t, lambda p: _BARE_KEY.sub(lambda m: f'{m.group(1)}"{m.group(2).strip()}"{m.group(3)}', p))
    prev = None
    while prev != t:
        prev, t = t, _TRAILING_COMMA.sub(r"\1", t)
    return t


def _try(text: str) -> Any:
    for attempt in (text, _repair(text)):
        try:
            return json.loads(attempt)
        except ValueError:
            pass
    try:
        return ast.literal_eval(text.strip())
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return None


def loads_lenient(reply: str) -> Any:
    """The last readable JSON object or array in `reply` (fenced blocks first); raises AnswerUnparseable."""
    if not isinstance(reply, str) or not reply.strip():
        raise AnswerUnparseable("empty reply")
    candidates: list[str] = []
    for block in _FENCE.findall(reply):
        candidates += [block[s:e] for s, e in _spans(block)] or [block]
    candidates += [reply[s:e] for s, e in _spans(reply)]
    for cand in reversed(candidates):
        val = _try(cand)
        if isinstance(val, dict | list) and val:
            return val
    tail = reply.strip()[-120:].replace("\n", " ")
    raise AnswerUnparseable(f"no readable JSON in the reply (it ends: {tail!r})")
