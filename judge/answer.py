"""Turning a judge's JSON (in any of the shapes LLMs write) into per-constraint verdicts.

Shapes read: an object keyed by constraint name (values: objects or bare
booleans), a list of objects each naming its constraint, or either of those
under one wrapper key ("constraints", "results", ...). Keys may differ in
case, spacing or punctuation ("Ground Truth", "agent-state", "Matching").
A constraint the answer leaves out counts as unmatched and is flagged; an
answer that names none of the constraints is unparseable (asked again).
"""

from __future__ import annotations

import re
from typing import Any

from judge.errors import AnswerUnparseable
from judge.lenient_json import loads_lenient
from judge.values import canonical_name, to_bool
from rollwright.schema import Constraint, ConstraintVerdict

_GT = {"groundtruth", "expected", "required", "requiredvalue", "target", "value", "constraintvalue"}
_STATE = {"agentstate", "observed", "observedvalue", "pagevalue", "state", "current", "currentvalue", "actual",
          "found"}
_MATCH = {"matching", "match", "matched", "ismatching", "matches", "satisfied", "met", "ismet", "issatisfied",
          "result", "correct"}
_NAME = {"name", "constraint", "constraintname", "key", "field"}


def _k(key: Any) -> str:
    return re.sub(r"[^a-z0-9]", "", str(key).lower())


def _pick(d: dict[str, Any], keys: set[str]) -> tuple[bool, Any]:
    for k, v in d.items():
        if _k(k) in keys:
            return True, v
    return False, None


def _entries(data: Any, unwrap: bool = True) -> dict[str, Any]:
    """{folded constraint name: entry} from whatever shape the answer has."""
    if unwrap and isinstance(data, dict) and len(data) == 1:
        (only,) = data.values()
        if isinstance(only, list | dict) and _k(next(iter(data))) not in _GT | _STATE | _MATCH:
            inner = _entries(only)
            if inner:
                return inner
    out: dict[str, Any] = {}
    if isinstance(data, list):
        for item in data:
            if isinstance(item, dict):
                found, name = _pick(item, _NAME)
                if found and name is not None:
                    out[_k(canonical_name(str(name)))] = item
                elif len(item) == 1:
                    (k, v), = item.items()
                    out[_k(canonical_name(k))] = v
        return out
    if isinstance(data, dict):
        found, name = _pick(data, _NAME)
        if found and isinstance(name, str) and _pick(data, _MATCH)[0]:
            return {_k(canonical_name(name)): data}
        for k, v in data.items():
            out[_k(canonical_name(k))] = v
    return out


def read_answer(reply: str, constraints: list[Constraint]) -> list[ConstraintVerdict]:
    """Per-constraint verdicts in the task's constraint order; raises AnswerUnparseable."""
    data = loads_lenient(reply)
    wanted = {_k(canonical_name(c.name)) for c in constraints}
    entries = max((_entries(data), _entries(data, unwrap=False)), key=lambda e: len(wanted & e.keys()))
    out, seen = [], 0
    for c in constraints:
        entry = entries.get(_k(canonical_name(c.name)), entries.get(_k(c.name), _MISSING))
        if entry is _MISSING:
            out.append(ConstraintVerdict(name=c.name, ground_truth=c.value, matching=False,
                                         flagged="missing from the judge's answer"))
            continue
        seen += 1
        if isinstance(entry, dict):
            _, gt = _pick(entry, _GT)
            _, state = _pick(entry, _STATE)
            has_m, m = _pick(entry, _MATCH)
        else:
            gt, state, has_m, m = c.value, None, True, entry
        b = to_bool(m) if has_m else None
        out.append(ConstraintVerdict(
            name=c.name, ground_truth=c.value if gt is None else gt, agent_state=state,
            matching=bool(b), flagged=None if b is not None else f"unreadable matching value {m!r}: counted unmatched"))
    if constraints and seen == 0:
        raise AnswerUnparseable(f"the JSON names none of the constraints ({', '.join(c.name for c in constraints)})")
    return out


_MISSING = object()
