"""The rule judge: deterministic per-constraint checks on the accessibility tree and the URL, for any site.

Why: it costs microseconds, needs no model, and is the second opinion that
agreement filtering pairs with an LLM judge. It knows no site (it imports
nothing from `sites/`): it reads what the agent saw with general rules. Each
constraint reads its evidence in tiers, strongest first, and stops at the
first tier that shows any value for it: search state in the URL (query
values that parse as a date, a known place, or a count or bound under a key
whose words name it (`judge.query_roles`); then the path), then widgets that
hold a state (a field's value, a checked filter, a pressed chip), then what
the page states (headings, summaries, a listing's own details). An opaque
URL token is never decoded: the page is read instead. So a stale value lower
down cannot override the URL, and most steps never touch the tree. Page
contents count for nothing on a home or bot-check page: a typed value is not
a search until the site has run it. `made_selection` comes from the page kind
(listing and review pages); numeric dates are read in the order the page
itself shows (`judge.locale_guess`).
"""

from __future__ import annotations

import re
from collections.abc import Callable

from judge import rule_cues as C
from judge.base import TREE_URL, Judge, JudgeInputs, verdict
from judge.dates import Locale
from judge.page import PageView
from judge.rule_ctx import Ctx
from judge.rule_text import page_kind
from rollwright.schema import Constraint, Step, Task, Verdict

__all__ = ["RuleJudge", "page_kind"]


class RuleJudge(Judge):
    name = "rule"

    def __init__(self, inputs: JudgeInputs = TREE_URL, locale: Locale | Callable[[str], Locale] | None = None,
                 name: str | None = None):
        self.inputs = inputs
        self._locale = locale
        self.name = name or ("rule" if inputs == TREE_URL else f"rule@{inputs.spec()}")

    def locale_for(self, site: str) -> Locale | None:
        """The numeric-date order given for `site`, or None: each page then says it (`judge.locale_guess`)."""
        if callable(self._locale):
            return self._locale(site)
        return self._locale

    async def judge(self, task: Task, step: Step, history: list[Step]) -> Verdict:
        return self.judge_sync(task, step, history)

    def source_listing(self, step: Step, history: list[Step]) -> Step | None:
        """On a review page: the listing page of the same item earlier in the trajectory, if any.

        Review pages show the booking (dates, party, total) but rarely the item's own attributes;
        those were stated on the item's listing page, which the agent passed through."""
        if not history or page_kind(PageView(step.url, step.axtree)) != "review":
            return None
        ids = _item_ids(step.url)
        only_reviews_between = True
        for prev in reversed(history):
            k = page_kind(PageView(prev.url, prev.axtree))
            if k == "listing":
                if only_reviews_between or ids & _item_ids(prev.url):
                    return prev
            elif k != "review":
                only_reviews_between = False
        return None

    def history_key(self, step: Step, history: list[Step]) -> str:
        """What of the history this judge's verdict depends on (for the verdict cache)."""
        src = self.source_listing(step, history)
        return "" if src is None else src.url + "\x00" + src.axtree

    def judge_sync(self, task: Task, step: Step, history: list[Step] | None = None) -> Verdict:
        ctx = Ctx(PageView(step.url, step.axtree, self.inputs.url, self.inputs.tree), self.locale_for(task.site), task)
        src = self.source_listing(step, history) if history and any(map(_item_attr, task.constraints)) else None
        src_ctx = Ctx(PageView(src.url, src.axtree, self.inputs.url, self.inputs.tree), self.locale_for(task.site),
                      task) if src else None
        if not task.constraints:
            return verdict(self.name, step, [])
        out, met = [], 0
        for c in task.constraints:
            state, ok = ctx.check(c)
            if src_ctx is not None and _item_attr(c) and not (ok and c.kind == "price"):
                state, ok = src_ctx.check(c)
            met += bool(ok)
            out.append({"name": c.name, "ground_truth": c.value, "agent_state": state, "matching": bool(ok),
                        "flagged": None})
        # the verdicts as dicts: pydantic's compiled validator builds the models faster than Python can, and
        # faster from one dict than through the keyword arguments of __init__
        return Verdict.model_validate({"traj_id": "", "judge": self.name, "t": step.t, "constraints": out,
                                       "csr": met / len(out)})


_ITEM_CATEGORIES = {"rental_type", "property_type", "airline", "stops", "operator", "mode", "trip_type", "cabin_class"}
_ID_TOKEN = re.compile(r"(?<![\d-])\d+-\d+(?![\d-])|(?<![\d-])\d{3,}(?![\d-])")


def _item_attr(c: Constraint) -> bool:
    """Constraints on the item itself (stated on its listing page), not on the search."""
    return c.kind in ("amenity", "rating", "price") or c.name in _ITEM_CATEGORIES or c.name == "bedrooms"


def _item_ids(url: str) -> set[str]:
    v = PageView(url, "")
    toks = set(_ID_TOKEN.findall(v.path))
    return {t for t in toks if not C.DATE_SEGMENT.fullmatch(t)}


