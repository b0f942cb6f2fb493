"""Reading the JSON an LLM wrote, however it wrote it.

Why lenient: judges reason in prose and then write JSON, often fenced, with
trailing commas, booleans as strings or Python literals (the paper's own
example has trailing commas and "True"), comments, or single quotes. We look
for the last JSON value in the reply that can be repaired and read; only
when none can, `AnswerUnparseable` says so.

What a small real model (SmolLM2-135M, issue 22 item 5) added to that list:
the prompt's placeholder copied as a value (`"matching": true or false`,
read as null, so the entry is flagged rather than the answer lost); an
object closed too early with more `"name": {...}` entries after it (merged
back into it); and an answer cut by max_tokens in the middle of the object
(its open strings, keys and brackets closed).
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
_PLACEHOLDER = re.compile(r"\b(?:true|false)\s*(?:\bor\b|\||/)\s*(?:true|false)\b", re.I)
_PAIR_AFTER = re.compile(r'\s*,?\s*"[^"\n]{1,80}"\s*:\s*$')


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
    t = _outside_strings(t, lambda p: _PLACEHOLDER.sub("null", p))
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
    except (ValueError, TypeError, SyntaxError, MemoryError, RecursionError):  # TypeError: "{[1]}", a set of lists
        return None


def _merged(text: str, items: list[tuple[int, int, str]]) -> list[str]:
    """An object closed early and the `"name": {...}` entries written after it, as one object.
    `items`: (start, end, text) of the outer spans, the closed tail of a cut answer last."""
    out, i = [], 0
    while i < len(items):
        j = i
        while j + 1 < len(items) and _PAIR_AFTER.fullmatch(text[items[j][1]:items[j + 1][0]]):
            j += 1
        if j > i and items[i][2].startswith("{"):
            pairs = text[items[i][1]:items[j][0]] + items[j][2]
            out.append("{" + items[i][2][1:-1].rstrip().rstrip(",") + "," + pairs.lstrip().lstrip(",") + "}")
        i = j + 1
    return out


def _closed(text: str) -> tuple[int, str] | None:
    """The last top-level object or array that never closes (where it starts), cut to its last whole
    value and closed."""
    stack: list[str] = []
    start, in_str, str_at, i = -1, False, -1, 0
    while i < len(text):
        c = text[i]
        if in_str:
            if c == "\\":
                i += 1
            elif c == '"':
                in_str = False
        elif c == '"':
            in_str, str_at = True, i
        elif c in "{[":
            if not stack:
                start = i
            stack.append("}" if c == "{" else "]")
        elif c in "}]" and stack:
            stack.pop()
        i += 1
    if not stack:
        return None
    body = text[start:str_at] if in_str else text[start:]
    if not in_str:  # a bare value the cut went through (`true or`, `12`): it may have been longer
        body = re.sub(r'([{,]\s*"(?:\\.|[^"\\])*"\s*:\s*)[^\s,{}\[\]"][^,{}\[\]"]*$', r"\1", body)
    while True:  # drop what cannot stand: a trailing comma, a key without its value
        stripped = re.sub(r'(?:,|\s)+$', "", body)
        stripped = re.sub(r'[{,]\s*"(?:\\.|[^"\\])*"\s*:?\s*$', lambda m: m.group(0)[0], stripped)
        stripped = re.sub(r':\s*$', "", stripped)
        if stripped == body:
            break
        body = stripped
    depth = []
    for c in re.sub(r'"(?:\\.|[^"\\])*"', '""', body):
        if c in "{[":
            depth.append("}" if c == "{" else "]")
        elif c in "}]" and depth:
            depth.pop()
    return start, body + "".join(reversed(depth))


def loads_lenient(reply: str) -> Any:
    """The last readable JSON object or array in `reply` (fenced blocks first); raises AnswerUnparseable."""
    if not isinstance(reply, str) or not reply.strip():
        raise AnswerUnparseable("empty reply")
    candidates: list[str] = []
    for block in _FENCE.findall(reply):
        candidates += [block[s:e] for s, e in _spans(block)] or [block]
    items = [(s, e, reply[s:e]) for s, e in _spans(reply)]
    candidates += [t for _, _, t in items]
    if (cut := _closed(reply)) is not None:
        candidates.append(cut[1])
        items = [it for it in items if it[0] < cut[0]] + [(cut[0], len(reply), cut[1])]
    candidates += _merged(reply, items)
    for cand in reversed(candidates):
        val = _try(cand)
        if isinstance(val, dict | list) and val:
            return val
    tail = reply.strip()[-120:].replace("\n", " ")
    raise AnswerUnparseable(f"no readable JSON in the reply (it ends: {tail!r})")
