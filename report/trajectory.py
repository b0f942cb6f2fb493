"""One trajectory's page: its task (and relabelled form), then every step with its verdicts.

Screenshots become image files beside the page, named by us, with the
extension their bytes' signature gives (PNG, JPEG, WebP); bytes of any other
kind are not written at all, so no stored blob can be opened as a document.
"""

from __future__ import annotations

import os

from report.curve import csr_svg
from report.figures import TrajFigures
from report.html import file_name, render, write
from report.load import KeptPrefix
from rollwright.schema import Trajectory, Verdict

_SIGNATURES = [(b"\x89PNG\r\n\x1a\n", "png"), (b"\xff\xd8\xff", "jpg")]


def image_kind(data: bytes) -> str | None:
    for sig, ext in _SIGNATURES:
        if data.startswith(sig):
            return ext
    if data[:4] == b"RIFF" and data[8:12] == b"WEBP":
        return "webp"
    return None


def _mark(matching: bool | None, present: bool) -> tuple[str, str]:
    if not present or matching is None:
        return "–", "none"
    return ("✓ met", "ok") if matching else ("✗ not met", "bad")


def _order(traj: Trajectory, verdicts: list[Verdict]) -> list[str]:
    names = [c.name for c in traj.task.constraints]
    for v in verdicts:
        names += [c.name for c in v.constraints if c.name not in names]
    return list(dict.fromkeys(names))


def write_trajectory(out_dir: str, traj: Trajectory, verdicts: list[Verdict], figs: TrajFigures,
                     kept: dict[str, KeptPrefix], judges: list[str], prev_id: str | None, next_id: str | None,
                     run_label: str) -> str:
    """Writes traj/<name>.html (and traj/<name>/: screenshots, CSR curve); returns the page's path."""
    name = file_name(traj.traj_id)
    tdir = os.path.join(out_dir, "traj")
    by_step: dict[int, dict[str, Verdict]] = {}
    for v in verdicts:
        by_step.setdefault(v.t, {})[v.judge] = v  # a later verdict of the same step replaces an earlier one
    names = _order(traj, verdicts)
    main = next((kept[d] for d in ("partial", "success", "all") if d in kept), None)
    kept_steps = main.steps if main else set()
    disagree = set(figs.disagree_steps)
    steps = []
    for s in traj.steps:
        vs = by_step.get(s.t, {})
        rows = []
        for n in names:
            cells = []
            for j in judges:
                v = vs.get(j)
                c = next((x for x in v.constraints if x.name == n), None) if v and v.status == "judged" else None
                mark, cls = _mark(c.matching if c else None, c is not None)
                seen = "" if c is None or c.agent_state is None else f"saw {c.agent_state}"
                if c is not None and c.flagged:
                    seen += f" (flagged: {c.flagged})"
                cells.append((mark, cls, seen))
            rows.append((n, cells))
        notes = [(j, v.error) for j, v in vs.items() if v.error]
        shot, shot_note = None, None
        if s.screenshot:
            ext = image_kind(s.screenshot)
            if ext:
                shot = f"{name}/step-{s.t:03d}.{ext}"
                write(os.path.join(tdir, shot), s.screenshot)
            else:
                shot_note = f"a stored screenshot of {len(s.screenshot)} bytes in no image format the report shows"
        steps.append({"t": s.t, "url": s.url, "tabs": s.tabs, "axtree": s.axtree, "reasoning": s.reasoning,
                      "action": s.action, "action_error": s.action_error, "parse_error": s.parse_error,
                      "shot": shot, "shot_note": shot_note, "kept": s.t in kept_steps, "disagree": s.t in disagree,
                      "verdicts": rows if vs else [], "notes": notes,
                      "csr": {j: (v.csr if v.status == "judged" else None) for j, v in vs.items()},
                      "oracle": s.oracle.model_dump_json(indent=1) if s.oracle else None})
    final_marks = {}
    last = by_step.get(traj.steps[-1].t, {}) if traj.steps else {}
    for j in judges:
        v = last.get(j)
        for n in names:
            c = next((x for x in v.constraints if x.name == n), None) if v and v.status == "judged" else None
            final_marks[(j, n)] = _mark(c.matching if c else None, c is not None)
    write(os.path.join(tdir, name, "csr.svg"),
          csr_svg({j: figs.curves.get(j, []) for j in judges if j in figs.curves}, len(traj.steps),
                  main.last_t if main else None))
    page = render("trajectory.html.j2", title=f"trajectory {traj.traj_id}", root="../", run_label=run_label,
                  t=traj, judges=judges, steps=steps, kept=sorted(kept.items()), final_marks=final_marks,
                  final_csr=figs.final_csr, curve_src=f"{name}/csr.svg", disagree=figs.disagree_steps,
                  kept_last_t=main.last_t if main else None,
                  kept_sets=", ".join(f"{d}: {k.n} examples" for d, k in sorted(kept.items())),
                  prev_href=f"{file_name(prev_id)}.html" if prev_id else None,
                  next_href=f"{file_name(next_id)}.html" if next_id else None)
    path = os.path.join(tdir, f"{name}.html")
    write(path, page)
    return path
