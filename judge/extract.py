"""Constraint extraction: an LLM lists a task's constraints; we type and normalise them.

The prompt (our own words) names the vocabulary of `rollwright.schema`, asks
for one JSON object `{name: value}`, and carries the selection rule: when a
task asks to locate one specific listing and does not say "search", add
`made_selection: true` (and when unsure, add it). Values are normalised by
kind: ISO dates (a year left out is the first that puts the date on or after
`today`), ints for counts (words too), booleans, lower-case categories,
numbers for bounds, canonical place names. Offline tasks carry ground-truth
constraints and skip this; `extraction_scores` measures it against them.
"""

from __future__ import annotations

import datetime as dt
from collections import defaultdict
from typing import Any

from judge.errors import AnswerUnparseable, ExtractionFailed
from judge.lenient_json import loads_lenient
from judge.values import canonical_name, kind_of, matches, normalize
from rollwright.schema import CONSTRAINT_KINDS, Constraint

EXTRACT_SYSTEM = (
    "You turn a web task into the list of constraints a finished attempt must satisfy, as name: value pairs.\n"
    "Use these names where they fit: " + ", ".join(CONSTRAINT_KINDS) + ". Use another short snake_case name only "
    "when none fits. Values: dates as YYYY-MM-DD (today is {today}; a date without a year is the next one to "
    "come), counts as integers, yes/no features (pet_friendly, pool, wifi, ...) as true, categories such as "
    "rental_type or cabin_class as short lower-case words, max_price as a number, min_rating (out of 10) or "
    "star_rating as a number, places as the city name.\n"
    "Selection rule: if the task is about locating one particular listing (a hotel, a home, a flight) rather "
    "than only searching, add \"made_selection\": true. It is met only on a page given to one listing, never on "
    "a list of results. If the task says 'search' and nothing more, leave it out; if you are unsure, add it.\n"
    "Think briefly, then answer with one JSON object mapping each name to its value."
)


def extraction_messages(task_text: str, today: dt.date) -> list[dict[str, str]]:
    return [{"role": "system", "content": EXTRACT_SYSTEM.replace("{today}", today.isoformat())},
            {"role": "user", "content": f"TASK: {task_text}"}]


def parse_constraints(reply: str, today: dt.date | None = None) -> list[Constraint]:
    """Typed, normalised constraints from an extraction reply; raises AnswerUnparseable."""
    data: Any = loads_lenient(reply)
    pairs: list[tuple[str, Any]] = []
    if isinstance(data, dict):
        inner = data.get("constraints") if isinstance(data.get("constraints"), list | dict) else None
        data = inner if inner is not None else data
    if isinstance(data, dict):
        pairs = list(data.items())
    elif isinstance(data, list):
        for item in data:
            if isinstance(item, dict) and "name" in item:
                pairs.append((item["name"], item.get("value")))
            elif isinstance(item, dict) and len(item) == 1:
                pairs += list(item.items())
    out, seen = [], set()
    for name, value in pairs:
        n = canonical_name(name)
        if n in seen or value is None or value == "":
            continue
        seen.add(n)
        kind = kind_of(n)
        out.append(Constraint(name=n, value=normalize(kind, value, today), kind=kind))  # type: ignore[arg-type]
    if not out:
        raise AnswerUnparseable("the extraction answer lists no constraints")
    return out


async def extract_constraints(client: Any, task_text: str, today: dt.date | None = None,
                              retries: int = 2) -> list[Constraint]:
    """The task's constraints via the LLM; raises ExtractionFailed after `retries` unreadable answers."""
    from policies.errors import PolicyError

    today = today or dt.date.today()
    messages = extraction_messages(task_text, today)
    err = ""
    for _ in range(retries + 1):
        try:
            res = await client.chat(messages, temperature=0.0, max_tokens=512)
        except PolicyError as e:
            raise ExtractionFailed(f"extraction LLM failed: {e}") from e
        try:
            return parse_constraints(res.text, today)
        except AnswerUnparseable as e:
            err = str(e)
            messages = [*messages, {"role": "assistant", "content": res.text},
                        {"role": "user", "content": "Answer again with only the JSON object {name: value, ...}."}]
    raise ExtractionFailed(f"no usable constraints after {retries + 1} tries: {err}")


def extraction_scores(pairs: list[tuple[list[Constraint], list[Constraint]]]) -> dict[str, Any]:
    """(predicted, gold) per task -> precision/recall/F1 overall and per gold name; a pair counts when name and value match."""
    per: dict[str, dict[str, int]] = defaultdict(lambda: {"tp": 0, "fp": 0, "fn": 0})
    for pred, gold in pairs:
        p = {c.name: c for c in pred}
        g = {c.name: c for c in gold}
        for name, gc in g.items():
            pc = p.get(name)
            hit = pc is not None and matches(gc.kind, gc.value, pc.value, name) and (
                gc.kind not in ("price", "rating") or matches(gc.kind, pc.value, gc.value, name))
            per[name]["tp" if hit else "fn"] += 1
            if pc is not None and not hit:
                per[name]["fp"] += 1
        for name in p.keys() - g.keys():
            per[name]["fp"] += 1
    tot = {k: sum(b[k] for b in per.values()) for k in ("tp", "fp", "fn")}

    def rates(b: dict[str, int]) -> dict[str, Any]:
        pr = b["tp"] / (b["tp"] + b["fp"]) if b["tp"] + b["fp"] else None
        rc = b["tp"] / (b["tp"] + b["fn"]) if b["tp"] + b["fn"] else None
        f1 = 2 * pr * rc / (pr + rc) if pr and rc else (0.0 if pr is not None and rc is not None else None)
        return {**b, "precision": pr, "recall": rc, "f1": f1}

    return {"tasks": len(pairs), "all": rates(tot), "by_name": {n: rates(b) for n, b in sorted(per.items())}}
