"""The run's figures laid out as the paper's tables: rows of text cells, percentages with one decimal.

Why plain cells: the HTML templates only place text (autoescaped), and the
tests read the same strings back from the page that `summary.json` holds.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


def pct(x: float | None) -> str:
    """A rate as the paper prints it: 29.9 (percent, one decimal); '-' when there is none."""
    return "-" if x is None else f"{100 * x:.1f}"


def num(x: float | int | None, digits: int = 1) -> str:
    if x is None:
        return "-"
    return str(x) if isinstance(x, int) else f"{x:,.{digits}f}"


@dataclass
class Cell:
    text: str
    href: str | None = None  # only ever a path this package built (a trajectory or run page)
    cls: str = ""


@dataclass
class Table:
    title: str
    columns: list[str]
    rows: list[list[Cell]] = field(default_factory=list)
    note: str = ""
    id: str = ""

    def add(self, *cells: Any, cls: str = "") -> None:
        self.rows.append([c if isinstance(c, Cell) else Cell(str(c)) for c in cells])
        if cls:
            for c in self.rows[-1]:
                c.cls = c.cls or cls


def judge_names(judged: dict[str, Any]) -> list[str]:
    """Judges in reading order: the oracle (the reference) first."""
    names = list(judged.get("judges") or {})
    return sorted(names, key=lambda n: (n != "oracle", n))


def summary_table(counts: dict[str, Any], judged: dict[str, Any], summary: dict[str, Any],
                  usd_per_mtok: float | None = None) -> Table:
    t = Table("Summary", ["", "value"], id="summary")
    st = ", ".join(f"{k} {v}" for k, v in sorted(counts["statuses"].items())) or "-"
    t.add("trajectories", counts["trajectories"])
    t.add("steps", counts["steps"])
    t.add("statuses", st)
    for name in judge_names(judged):
        j = judged["judges"][name]
        t.add(f"judge {name}: SR / CSR (%)", f"{pct(j['sr'])} / {pct(j['csr'])}")
    for name, acc in (judged.get("accuracy_vs_oracle") or {}).items():
        t.add(f"judge accuracy: {name} vs oracle (%)", pct((acc.get("all") or {}).get("accuracy")))
    t.add("usable prefixes", f"{counts['usable_prefixes']} of {counts['trajectories']} trajectories")
    t.add("examples", f"{counts['examples']} ({counts['relabelled']} hindsight-relabelled)")
    if counts.get("curation_errors"):
        t.add("curation errors", f"{counts['curation_errors']} trajectories")
    col = summary.get("collect") or {}
    if col:
        t.add("collect time (last invocation)", f"{num(col.get('wall_s'))} s over {col.get('invocations', 1)} invocation(s)")
        t.add("steps/s (last invocation)", num(col.get("steps_per_s"), 2))
    tr = summary.get("train") or {}
    if tr.get("wall_s") is not None:
        t.add("training time", f"{num(tr.get('wall_s'))} s")
    tok = counts["tokens"]
    if tok["trajectories"]:
        cost = f"{num(tok['per_trajectory'])} LLM tokens per trajectory ({num(tok['per_step'])} per step)"
        if usd_per_mtok is not None:
            cost += f", ${tok['per_trajectory'] * usd_per_mtok / 1e6:.4f} at ${usd_per_mtok}/M tokens"
        t.add("cost per trajectory", cost)
    else:
        t.add("cost per trajectory", "no token counts in this run (scripted teacher)")
    return t


def judges_table(judged: dict[str, Any]) -> Table:
    t = Table("SR and CSR per judge (%)", ["judge", "trajectories", "unjudged", "SR", "CSR", "steps judged"],
              id="judges")
    for name in judge_names(judged):
        j = judged["judges"][name]
        t.add(name, j["judged"], j["unjudged"], pct(j["sr"]), pct(j["csr"]), j["steps"] - j["steps_unjudged"])
    return t


def breakdown_table(judged: dict[str, Any], key: str, label: str, order: list[str] | None = None,
                    trained_on: set[str] | None = None) -> Table:
    """The paper's per-site layout: one row per group, SR and CSR (%) per judge, the average last.

    `trained_on` (the student's train sites, from summary.json's `eval` section) adds a column marking each
    site seen or unseen in its training: the paper's claim is about the unseen ones."""
    names = judge_names(judged)
    cols = [label, "n"] + [f"{n} {m}" for n in names for m in ("SR", "CSR")] + (["in training"] if trained_on is not None else [])
    t = Table(f"SR / CSR by {label} (%)", cols, id=f"by-{label}")
    groups = sorted({g for n in names for g in judged["judges"][n].get(key, {})},
                    key=lambda g: (order.index(g) if order and g in order else len(order or []), g))
    for g in groups:
        cells: list[Any] = [g, max((judged["judges"][n].get(key, {}).get(g, {}).get("n", 0) for n in names), default=0)]
        for n in names:
            r = judged["judges"][n].get(key, {}).get(g) or {}
            cells += [pct(r.get("sr")), pct(r.get("csr"))]
        if trained_on is not None:
            cells.append("seen" if g in trained_on else "unseen")
        t.add(*cells)
    avg: list[Any] = ["Average", judged.get("trajectories", 0)]
    for n in names:
        avg += [pct(judged["judges"][n]["sr"]), pct(judged["judges"][n]["csr"])]
    t.add(*avg, *([""] if trained_on is not None else []), cls="total")
    return t


def constraint_table(judged: dict[str, Any]) -> Table:
    """The paper's success by constraint: the share of trajectories whose final page met it (%)."""
    from judge.values import kind_of

    names = judge_names(judged)
    t = Table("Success by constraint (%)", ["constraint", "kind"] + [f"{n} ({m})" for n in names for m in ("n", "%")],
              id="by-constraint")
    cons = sorted({c for n in names for c in judged["judges"][n].get("by_constraint", {})})
    main = names[0] if names else None
    if main:
        cons.sort(key=lambda c: -((judged["judges"][main]["by_constraint"].get(c) or {}).get("success_rate") or 0))
    for c in cons:
        cells: list[Any] = [c, kind_of(c)]
        for n in names:
            r = judged["judges"][n].get("by_constraint", {}).get(c) or {}
            cells += [r.get("n", 0), pct(r.get("success_rate"))]
        t.add(*cells)
    return t


def confusion_tables(judged: dict[str, Any]) -> list[Table]:
    """Each judge against the oracle, per constraint kind: the 2x2 counts and the rates (positive: met)."""
    out = []
    for name, acc in (judged.get("accuracy_vs_oracle") or {}).items():
        t = Table(f"{name} against the oracle, per constraint kind",
                  ["kind", "n", "accuracy %", "precision %", "recall %", "TP (both met)", "FP (judge met, oracle not)",
                   "FN (oracle met, judge not)", "TN (both unmet)", "unjudged"], id=f"confusion-{name}")
        kinds = sorted(k for k in acc if k not in ("mistakes", "all"))
        for k in kinds + (["all"] if "all" in acc else []):
            r, cf = acc[k], acc[k]["confusion"]
            t.add(k, r["n"], pct(r["accuracy"]), pct(r["precision"]), pct(r["recall"]),
                  *(cf.get(x, 0) for x in ("tp", "fp", "fn", "tn", "unjudged")), cls="total" if k == "all" else "")
        t.note = "Per step and constraint, on the steps both judged."
        out.append(t)
    return out


def agreement_table(agr: dict[str, Any]) -> Table | None:
    """Where no oracle exists (live runs): each pair of judges, how often they agree on success and on constraints."""
    pairs = (agr or {}).get("pairs") or {}
    if not pairs:
        return None
    t = Table("Judges against each other (no oracle): agreement",
              ["judges", "trajectories both judged", "success agree %", "kappa", "both success", "first only",
               "second only", "neither", "(step, constraint) pairs", "constraints agree %"], id="agreement")
    for pair, e in pairs.items():
        s, c, k = e["success"], e.get("constraints") or {}, e["success"].get("kappa")
        cts = s.get("counts") or {}
        t.add(pair, s["n"], pct(s["rate"]), "-" if k is None else f"{k:.2f}",
              *(cts.get(x, 0) for x in ("both_success", "first_only", "second_only", "neither")),
              c.get("n", "-"), pct(c.get("rate")))
    t.note = ("A CSR judge says success when its final CSR is 1; webvoyager says it outright. Constraints: per "
              "step, for two per-step judges. Agreement, not accuracy: on the live web nothing knows the truth.")
    return t


def mistakes_table(judged: dict[str, Any], href: Any) -> Table | None:
    rows = [(name, m) for name, acc in (judged.get("accuracy_vs_oracle") or {}).items() for m in acc.get("mistakes", [])]
    if not rows:
        return None
    t = Table("Where a judge and the oracle differ (first ones)",
              ["judge", "trajectory", "step", "constraint", "oracle saw", "judge saw", "judge said met"], id="mistakes")
    for name, m in rows[:100]:
        t.add(name, Cell(m["traj_id"], href=href(m["traj_id"])), m["t"], m["name"], _short(m["oracle"]),
              _short(m["judge"]), "yes" if m["judge_matching"] else "no")
    return t


def _short(v: Any, n: int = 80) -> str:
    s = "-" if v is None else str(v)
    return s if len(s) <= n else s[: n - 1] + "…"
