"""The student-evaluation section of a report: how the trained student did, where, and why its episodes ended.

Why a section of its own: an eval run asks how good the student is and on
which sites (the method's claim is about sites it never saw in training), and
why its episodes ended (a small model's failures are mostly replies that do
not parse and prompts that outgrow its context, which SR alone hides). The
figures come from the light rows and the final CSR the report already holds
per trajectory, so the section costs no pass of its own over the run.

Why a nested report: `rollwright demo` writes its eval as a run of its own
(RUN/eval). The demo's report builds that run's report first and shows its
section, with links into it, so the demo's one page answers the demo.
"""

from __future__ import annotations

import os
from collections import Counter, defaultdict
from collections.abc import Callable, Iterable
from typing import Any

from report.load import LightTraj
from report.tables import Cell, Table, pct

STUDENT = "student:"  # how actors.policy_factory names the student's policy
EVAL_CHILD = "eval"  # where `rollwright demo` writes its eval run, inside its own run folder
_EPS = 1e-9

# What each end reason means, in a reader's words (policies.episode and actors.episode set them).
MEANINGS = {
    "stop": "the student chose stop",
    "parse_errors": "too many replies in a row that did not parse as an action",
    "context_exceeded": "the prompt no longer fit the model's context",
    "max_steps": "the step limit was reached",
    "repeated_action": "the same action again and again, the page unchanged",
    "server_unavailable": "the model server did not answer",
    "request_rejected": "the model server refused the request",
    "policy_error": "the policy failed otherwise",
    "episode_timeout": "the episode ran past its deadline",
    "botcheck": "a bot-check page blocked the episode",
    "env_error": "the page could not be observed",
}


def is_student(policy: str) -> bool:
    return policy.startswith(STUDENT)


def main_judge(judges: Iterable[str]) -> str | None:
    """The oracle when the run has one (it reads the offline web's true state), else the first judge by name."""
    names = sorted(set(judges), key=lambda n: (n != "oracle", n))
    return names[0] if names else None


def seen_marks(summary: dict[str, Any]) -> dict[str, bool]:
    """{site: seen in training} from summary.json's `eval` section (empty when the train sites are unknown)."""
    ev = summary.get("eval") or {}
    return {**{s: True for s in ev.get("seen") or []}, **{s: False for s in ev.get("unseen") or []}}


class _Group:
    def __init__(self) -> None:
        self.episodes = self.judged = 0
        self.csr_sum = self.sr_sum = 0.0

    def add(self, csr: float | None) -> None:
        self.episodes += 1
        if csr is not None:
            self.judged += 1
            self.csr_sum += csr
            self.sr_sum += 1.0 if csr >= 1.0 - _EPS else 0.0

    def out(self) -> dict[str, Any]:
        j = self.judged
        return {"episodes": self.episodes, "judged": j, "sr": self.sr_sum / j if j else None,
                "csr": self.csr_sum / j if j else None}


def figures(lights: list[LightTraj], final_csr: dict[str, dict[str, float | None]], summary: dict[str, Any],
            href: Callable[[str], str]) -> dict[str, Any] | None:
    """The section's figures over the run's student episodes (None when it has none): summary.json's
    `report.student`. `final_csr` is {traj_id: {judge: final CSR, None when unjudged}}."""
    mine = [lt for lt in lights if is_student(lt.policy)]
    if not mine:
        return None
    judge = main_judge(j for lt in mine for j in final_csr.get(lt.traj_id, {}))
    marks = seen_marks(summary)
    overall, by_seen = _Group(), defaultdict(_Group)
    by_site: dict[str, _Group] = defaultdict(_Group)
    by_diff: dict[str, _Group] = defaultdict(_Group)
    ends: Counter = Counter()
    episodes = []
    for lt in mine:
        csr = final_csr.get(lt.traj_id, {}).get(judge) if judge else None
        for g in (overall, by_site[lt.site], by_diff[lt.difficulty]):
            g.add(csr)
        if lt.site in marks:
            by_seen["seen" if marks[lt.site] else "unseen"].add(csr)
        ends[lt.end_reason or "-"] += 1
        episodes.append({"traj_id": lt.traj_id, "href": href(lt.traj_id), "site": lt.site, "difficulty": lt.difficulty,
                         "intent": lt.intent, "end_reason": lt.end_reason or "-", "steps": lt.n_steps,
                         "parse_error_steps": lt.parse_errors, "csr": csr})
    order = ["easy", "medium", "hard"]
    return {
        "run": None, "report": None, "judge": judge, "policies": sorted({lt.policy for lt in mine}),
        **overall.out(),
        "by_site": {s: {**g.out(), "seen": marks.get(s)} for s, g in sorted(by_site.items())},
        "by_difficulty": {d: g.out() for d, g in sorted(
            by_diff.items(), key=lambda x: (order.index(x[0]) if x[0] in order else len(order), x[0]))},
        "by_seen": {k: by_seen[k].out() for k in ("seen", "unseen") if k in by_seen},
        "end_reasons": dict(ends.most_common()),
        "parse_errors": {"episodes_ended": ends.get("parse_errors", 0),
                         "steps": sum(lt.parse_errors for lt in mine), "steps_total": sum(lt.n_steps for lt in mine),
                         "episodes_with_any": sum(1 for lt in mine if lt.parse_errors)},
        "context_exceeded": {"episodes_ended": ends.get("context_exceeded", 0)},
        "episode_pages": episodes,
    }


def eval_child(run: str, summary: dict[str, Any]) -> str | None:
    """The eval run a demo wrote beside its records: RUN/eval, else where summary.json's `eval.run` says."""
    if "://" not in run:
        here = os.path.join(run, EVAL_CHILD)
        if os.path.isdir(os.path.join(here, "trajectories")):
            return here
    named = (summary.get("eval") or {}).get("run")
    if named and named.rstrip("/") != run.rstrip("/") and ("://" in named or os.path.isdir(named)):
        return named
    return None


def moved(fig: dict[str, Any], child_run: str, child_dir: str, out_dir: str) -> dict[str, Any]:
    """A nested run's figures with its links made relative to the report that shows them."""
    prefix = os.path.relpath(child_dir, out_dir).replace(os.sep, "/") + "/"
    pages = [{**e, "href": prefix + e["href"]} for e in fig["episode_pages"]]
    return {**fig, "run": child_run, "report": prefix + "index.html", "episode_pages": pages}


def _group_table(title: str, tid: str, label: str, groups: dict[str, dict[str, Any]], total: dict[str, Any],
                 seen: bool) -> Table:
    t = Table(title, [label, "episodes", "judged", "SR", "CSR"] + (["in training"] if seen else []), id=tid)
    for name, g in groups.items():
        mark = {True: "seen", False: "unseen", None: "-"}[g.get("seen")] if seen else None
        t.add(name, g["episodes"], g["judged"], pct(g["sr"]), pct(g["csr"]), *([mark] if seen else []))
    t.add("All", total["episodes"], total["judged"], pct(total["sr"]), pct(total["csr"]), *([""] if seen else []),
          cls="total")
    return t


def _of(k: int, n: int) -> str:
    return f"{k} of {n} ({pct(k / n if n else None)}%)"


def tables(fig: dict[str, Any]) -> list[Table]:
    """The section as tables of text cells (the template escapes every one)."""
    n, judge = fig["episodes"], fig["judge"] or "no judge"
    head = Table("The student overall", ["", "value"], id="student")
    if fig["report"]:
        head.add("eval run", Cell(str(fig["run"]), href=fig["report"]))
    head.add("policy", ", ".join(fig["policies"]))
    head.add("judge", judge)
    head.add("episodes", f"{n} ({fig['judged']} judged)")
    head.add(f"SR / CSR, {judge} (%)", f"{pct(fig['sr'])} / {pct(fig['csr'])}")
    for k, g in fig["by_seen"].items():
        head.add(f"SR / CSR on sites {k} in training (%)", f"{pct(g['sr'])} / {pct(g['csr'])} over {g['episodes']}")
    head.note = "SR and CSR over the judged episodes; an episode with no verdict (no step taken) counts as unjudged."
    seen = any(g.get("seen") is not None for g in fig["by_site"].values())
    total = {k: fig[k] for k in ("episodes", "judged", "sr", "csr")}
    out = [head,
           _group_table(f"Student SR / CSR by site, {judge} (%)", "student-by-site", "site", fig["by_site"], total,
                        seen),
           _group_table(f"Student SR / CSR by difficulty, {judge} (%)", "student-by-difficulty", "difficulty",
                        fig["by_difficulty"], total, False)]
    pe, ce = fig["parse_errors"], fig["context_exceeded"]
    err = Table("Why the student failed, plainly", ["", "count"], id="student-errors")
    err.add("episodes ended by replies that did not parse (parse_errors)", _of(pe["episodes_ended"], n))
    err.add("steps whose reply did not parse", _of(pe["steps"], pe["steps_total"]))
    err.add("episodes with at least one reply that did not parse", _of(pe["episodes_with_any"], n))
    err.add("episodes ended because the prompt outgrew the model's context (context_exceeded)",
            _of(ce["episodes_ended"], n))
    ends = Table("How the student's episodes ended", ["end reason", "episodes", "%", "meaning"], id="student-ends")
    for reason, k in fig["end_reasons"].items():
        ends.add(reason, k, pct(k / n if n else None), MEANINGS.get(reason, ""))
    eps = Table("The student's episodes", ["episode", "task", "site", "difficulty", "end reason", "steps",
                                           "steps not parsed", f"CSR {judge} %"], id="student-episodes")
    for e in fig["episode_pages"]:
        eps.add(Cell(e["traj_id"], href=e["href"]), _short(e["intent"]), e["site"], e["difficulty"], e["end_reason"],
                e["steps"], e["parse_error_steps"], pct(e["csr"]))
    return out + [err, ends, eps]


def _short(s: str, n: int = 100) -> str:
    return s if len(s) <= n else s[: n - 1] + "…"
