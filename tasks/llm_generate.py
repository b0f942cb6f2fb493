"""LLM task generation for real websites: ask, parse, check the rules, deduplicate.

Why the checks: an LLM follows most rules most of the time. What can be
checked mechanically is checked here (dates in the window and written
"Month DD, YYYY", no payment or sign-in, at most half cart-like, nothing
already made for the site, exactly or nearly), and every rejected task is
kept with its reason, so a run shows what the model got wrong.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import re
from dataclasses import dataclass, field

from rollwright.schema import Task
from tasks.dates import find_mentions, resolve, window
from tasks.dedup import Deduper, normalise
from tasks.errors import LLMTaskError
from tasks.llm_prompt import DIFFICULTIES, PromptInputs, build_messages, parse_reply
from tasks.realweb import RealSite, seed_examples

_PAYMENT = re.compile(
    r"\b(pay (?:for|with|now)|complete (?:the |my )?(?:payment|purchase|booking|checkout)|"
    r"confirm (?:the |my )?(?:purchase|booking|reservation|payment)|enter (?:your |my )?(?:card|payment)|"
    r"credit card|card number|purchase (?:the|a|it|them|tickets?))\b", re.I)
_CREDENTIALS = re.compile(
    r"\b(sign in|signed in|log ?in|logged in|password|my account|create an account|e-?mail address|phone number|"
    r"loyalty number|member number)\b", re.I)
_CART = re.compile(r"\b(cart|basket|shopping bag)\b", re.I)
_ANSWER = re.compile(r"^(how|what|which|when|who|is|are|does)\b|\b(tell me|let me know|report back|how many|how much "
                     r"(?:does|is|would)|what is the)\b", re.I)
_GUI = re.compile(r"\b(click|scroll|press|tap|button|drop-?down|text ?box|checkbox|input field|type (?:in|into))\b", re.I)


@dataclass
class GenerationReport:
    accepted: list[Task] = field(default_factory=list)
    rejected: list[tuple[str, str]] = field(default_factory=list)  # (text, reason)
    replies: int = 0
    unreadable: int = 0


def check_dates(text: str, today: dt.date, require_date: bool = True) -> str | None:
    """None when the text's dates follow the rules, else the reason they do not."""
    mentions = find_mentions(text)
    if not mentions:
        return "no date" if require_date else None
    resolve(mentions, today)
    lo, hi = window(today)
    for m in mentions:
        for p in m.parts:
            written = text[m.span[0]:m.span[1]]
            if m.iso or m.day_first or p.month_style != "full" or p.month_span is None or p.year is None:
                return f"date not written as 'Month DD, YYYY': {written!r}"
            if p.date is None:
                return f"no such date: {written!r}"
            if not lo <= p.date <= hi:
                return f"date {p.date.isoformat()} outside {lo.isoformat()}..{hi.isoformat()}"
    return None


def check_rules(text: str, today: dt.date, require_date: bool = True) -> str | None:
    """None when a task passes the mechanical rule checks, else why not."""
    if len(text.split()) < 4:
        return "too short"
    if _PAYMENT.search(text):
        return "asks to pay"
    if _CREDENTIALS.search(text):
        return "needs an account or personal data"
    if _ANSWER.search(text):
        return "asks for an answer instead of reaching a page"
    if _GUI.search(text):
        return "gives GUI-level steps"
    return check_dates(text, today, require_date)


def task_id(site: RealSite, text: str) -> str:
    return f"llm-{site.name.replace(' ', '-').replace('.', '-')}-{hashlib.sha256(normalise(text).encode()).hexdigest()[:10]}"


def accept(replies: dict[str, list[str]], site: RealSite, today: dt.date, wanted: dict[str, int],
           dedup: Deduper, report: GenerationReport, require_date: bool = True) -> None:
    """Move valid, new tasks from one parsed reply into the report, up to `wanted` per difficulty."""
    carts = sum(bool(_CART.search(t.intent)) for t in report.accepted)
    for d in DIFFICULTIES:
        for text in replies.get(d, []):
            reason = check_rules(text, today, require_date)
            if reason is None and wanted.get(d, 0) <= 0:
                reason = f"more {d} tasks than asked"
            if reason is None and _CART.search(text) and (carts + 1) * 2 > sum(wanted.values()) + len(report.accepted):
                reason = "more than half of the tasks would be cart-like"
            if reason is None and not dedup.add(text):
                reason = "duplicates a task already made for this site"
            if reason:
                report.rejected.append((text, reason))
                continue
            carts += bool(_CART.search(text))
            wanted[d] -= 1
            report.accepted.append(Task(task_id=task_id(site, text), site=site.host, start_url=site.url,
                                        intent=text, difficulty=d, source="llm-generated"))


async def llm_generate(client, site: RealSite, today: dt.date, per_difficulty: dict[str, int],
                       existing: list[Task] = (), rounds: int = 3, temperature: float = 0.8,
                       max_tokens: int = 1500, examples: dict[str, list[str]] | None = None) -> GenerationReport:
    """New tasks for `site`, asking up to `rounds` times until each difficulty has its count.

    `client` is a policies.client.ChatClient (anything with `async chat(messages, ...)`); `examples`
    (task texts by difficulty) replace the built-in seed tasks.
    Server errors propagate (policies.errors); unreadable replies are counted and retried.
    """
    report = GenerationReport()
    wanted = {d: int(per_difficulty.get(d, 0)) for d in DIFFICULTIES}
    made = [t.intent for t in existing]
    dedup = Deduper(made)
    require_date = site.vertical != "routes"
    for _ in range(rounds):
        if not any(v > 0 for v in wanted.values()):
            break
        inp = PromptInputs(site=site, today=today, per_difficulty={d: v for d, v in wanted.items() if v > 0},
                           examples=examples or seed_examples(site, today), existing=made + [t.intent for t in report.accepted])
        result = await client.chat(build_messages(inp), temperature=temperature, max_tokens=max_tokens)
        report.replies += 1
        try:
            parsed = parse_reply(result.text)
        except LLMTaskError as e:
            report.unreadable += 1
            report.rejected.append((result.text[:200], str(e)))
            continue
        accept(parsed, site, today, wanted, dedup, report, require_date)
    return report
