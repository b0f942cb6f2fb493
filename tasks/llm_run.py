"""Running LLM task generation over sites and keeping the results in one JSONL file.

Why a file that is read first: "tasks already made for the site" is an input
of the prompt, and reruns must add to a set rather than repeat it, so the
output file is also the memory. Each site's accepted tasks are written as
soon as its requests finish; a failure on a later site loses nothing.
"""

from __future__ import annotations

import datetime as dt
from collections import Counter
from pathlib import Path
from typing import Any

from rollwright.schema import Task
from tasks.errors import LLMTaskError, TaskError
from tasks.files import load_task_file, write_task_file
from tasks.llm_generate import llm_generate
from tasks.realweb import REAL_SITES, RealSite, site_for_url


def sites_for(spec: str) -> list[RealSite]:
    return list(REAL_SITES) if spec.strip().lower() == "all" else [site_for_url(spec)]


def examples_from(path: Path) -> dict[str, list[str]]:
    """Few-shot examples from a task file: intents grouped by difficulty (unlabelled ones count as medium)."""
    out: dict[str, list[str]] = {"easy": [], "medium": [], "hard": []}
    for t in load_task_file(path):
        out[t.difficulty or "medium"].append(t.intent)
    return out


async def run_llm_generation(site: str, client: Any, per_difficulty: int, out: Path, today: dt.date,
                             rounds: int = 3, examples: Path | None = None, *, llm_url: str,
                             client_errors: tuple[type[Exception], ...] = ()) -> str:
    """Generate for each site, append to `out`, and return a one-paragraph summary.

    `client` (a policies.client.ChatClient) and the errors it raises come from the caller: tasks sits below
    policies, so the command that stands on both opens the client, names its errors and closes it. Any of
    `client_errors` stops the run as a TaskError naming the server (`llm_url`) and the site it failed on."""
    if per_difficulty < 1 or rounds < 1:
        raise TaskError("--per-difficulty and --rounds must be at least 1")
    shots = examples_from(examples) if examples else None
    tasks: list[Task] = load_task_file(out) if Path(out).exists() else []
    accepted, reasons, lines = 0, Counter(), []
    for s in sites_for(site):
        existing = [t for t in tasks if t.site == s.host]
        try:
            rep = await llm_generate(client, s, today, {d: per_difficulty for d in ("easy", "medium", "hard")},
                                     existing=existing, rounds=rounds, examples=shots)
        except client_errors as e:
            raise TaskError(f"LLM server at {llm_url} failed for {s.name}: {e}") from None
        known = {t.task_id for t in tasks}
        new = [t for t in rep.accepted if t.task_id not in known]
        tasks += new
        write_task_file(out, tasks)
        accepted += len(new)
        reasons.update(r.split(":")[0] for _, r in rep.rejected)
        lines.append(f"{s.name}: {len(new)} new, {len(rep.rejected)} rejected, {rep.replies} replies")
    if accepted == 0 and reasons:
        top = ", ".join(f"{r} ({n})" for r, n in reasons.most_common(3))
        raise LLMTaskError(f"no task was accepted; most common reasons: {top}")
    why = "; ".join(f"{r} ({n})" for r, n in reasons.most_common(4)) or "none"
    return "\n".join(lines + [f"{accepted} new tasks written to {out} ({len(tasks)} in the file); rejected: {why}"])
