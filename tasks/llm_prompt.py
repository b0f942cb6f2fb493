"""The task-writing prompt for real websites (the method's stage 1) and the parser of its answers.

Why together: the prompt fixes an answer format (a JSON object of task lists
by difficulty) and the parser reads exactly that, leniently (code fences,
trailing commas, a numbered list under "Easy:" headings), so changing one
means changing the other in the same file. The rules carried by the prompt
are the method's: precise, diverse, realistic, harder means more
constraints, free, credential-free, trajectory-centric, high-level, dated,
relevant. The wording is our own.
"""

from __future__ import annotations

import datetime as dt
import json
import re
from dataclasses import dataclass

from tasks.dates import window, words
from tasks.errors import LLMTaskError
from tasks.realweb import RealSite

DIFFICULTIES = ("easy", "medium", "hard")

SYSTEM = (
    "You write tasks for testing web-browsing assistants on travel and booking websites. "
    "Each task is one request a real traveller could type, to be carried out on one given website."
)

RULES = """Rules every task must follow:
1. Precise: everything needed is in the task itself; the assistant never has to ask a follow-up question.
2. Diverse: vary places, dates, party sizes and goals; at most half of the tasks may end by adding
   something to a cart or basket.
3. Realistic: something people actually do on this kind of site, with places and options it offers.
4. Difficulty grows with the number of requirements: easy tasks have about 3-4 (for example place and dates),
   medium about 5-6, hard about 7 or more (amenities, price limits, ratings, party details, picking one listing).
5. Free: never pay or confirm a purchase; a task ends at the listing, the cart, or the page before payment.
6. No credentials: no signing in, no accounts, no names, e-mails, phone numbers or card details.
7. About reaching a page, not reporting an answer: success is being on the right page with the right choices.
8. High-level: say what the traveller wants, never which buttons or fields to use.
9. Dated: every date falls between {start} and {end} (one to four months after today, {today}) and is written
   as "Month DD, YYYY", for example "{example}".
10. Relevant: only what {site} offers ({sells})."""

FORMAT = """Answer with one JSON object and nothing after it, in this shape:
{{"easy": ["task", ...], "medium": ["task", ...], "hard": ["task", ...]}}
Write exactly {counts}. Each task is one sentence or two, in plain English."""


@dataclass(frozen=True)
class PromptInputs:
    site: RealSite
    today: dt.date
    per_difficulty: dict[str, int]
    examples: dict[str, list[str]]
    existing: list[str]


def build_messages(inp: PromptInputs, max_existing: int = 60) -> list[dict[str, str]]:
    """Chat messages asking for new tasks on one site."""
    start, end = window(inp.today)
    rules = RULES.format(start=words(start), end=words(end), today=words(inp.today),
                         example=words(start + dt.timedelta(days=9)), site=inp.site.name, sells=inp.site.sells)
    counts = ", ".join(f"{n} {d}" for d, n in inp.per_difficulty.items() if n)
    parts = [f"Website: {inp.site.name} ({inp.site.url})", f"Today is {words(inp.today)}.", "", rules, "",
             "Examples of the style wanted (from other sites of this kind; do not copy them):"]
    for d in DIFFICULTIES:
        for ex in inp.examples.get(d, []):
            parts.append(f"- [{d}] {ex}")
    if inp.existing:
        parts += ["", "Tasks already written for this website; new ones must differ from all of these:"]
        parts += [f"- {t}" for t in inp.existing[-max_existing:]]
    parts += ["", FORMAT.format(counts=counts)]
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n".join(parts)}]


_FENCE = re.compile(r"```(?:json)?\s*(.*?)```", re.S)
_HEADING = re.compile(r"^\s*(?:#+\s*|\*\*)?(easy|medium|hard)\b[^:\n]*:?\**\s*$", re.I)
_ITEM = re.compile(r"^\s*(?:[-*•]|\d+[.)])\s+(.+?)\s*$")


def _json_object(text: str) -> dict | None:
    candidates = [m.group(1) for m in _FENCE.finditer(text)]
    a, b = text.find("{"), text.rfind("}")
    if a != -1 and b > a:
        candidates.append(text[a:b + 1])
    for c in candidates:
        c = re.sub(r",\s*([}\]])", r"\1", c.strip())  # trailing commas
        try:
            data = json.loads(c)
        except json.JSONDecodeError:
            continue
        if isinstance(data, dict):
            return data
    return None


def parse_reply(text: str) -> dict[str, list[str]]:
    """Tasks by difficulty from an answer; raises LLMTaskError when none can be read."""
    out: dict[str, list[str]] = {d: [] for d in DIFFICULTIES}
    data = _json_object(text)
    if data is not None:
        for key, val in data.items():
            d = str(key).strip().lower()
            if d in out and isinstance(val, list):
                for item in val:
                    if isinstance(item, dict):
                        item = item.get("task") or item.get("intent") or ""
                    if isinstance(item, str) and item.strip():
                        out[d].append(" ".join(item.split()))
    else:
        current = None
        for line in text.splitlines():
            h = _HEADING.match(line)
            if h:
                current = h.group(1).lower()
                continue
            m = _ITEM.match(line)
            if current and m:
                out[current].append(" ".join(m.group(1).strip("\"'").split()))
    if not any(out.values()):
        raise LLMTaskError(f"no tasks could be read from the reply: {text[:120]!r}")
    return out
