"""A small eval run of the student written record by record (no Ray, no browser), and a demo-shaped run around it.

The figures it should give are worked out by hand in test_student.py, from
EPISODES below: a change in how the section counts shows there as a number
that no longer matches.
"""

from __future__ import annotations

import os
from typing import Any

from report.synthetic import write_run
from rollwright.schema import ConstraintVerdict, Step, Task, Trajectory, Verdict, traj_id
from rollwright.store import RunStore

POLICY = "student:runs/demo/student"
# site, difficulty, status, end reason, steps, steps whose reply did not parse, final CSR (oracle, rule);
# None: no verdict
EPISODES: list[tuple[str, str, str, str, int, int, float | None, float | None]] = [
    ("harborline", "easy", "stopped", "stop", 3, 0, 1.0, 1.0),
    ("harborline", "medium", "stopped", "stop", 4, 0, 0.5, 1.0),
    ("harborline", "hard", "error", "parse_errors", 3, 3, 0.0, 0.0),
    ("trivista", "easy", "error", "context_exceeded", 2, 0, 0.25, 0.25),
    ("trivista", "easy", "max_steps", "max_steps", 6, 0, 1.0, 0.5),
    ("trivista", "hard", "max_steps", "repeated_action", 5, 1, 0.5, 0.5),
    ("busline", "medium", "error", "server_unavailable", 0, 0, None, None),
    ("busline", "medium", "error", "episode_timeout", 4, 0, 0.75, 0.75),
]
EVAL_SECTION = {"train_sites": "variants:7:20", "eval_sites": "bookingarena-local",
                "train_site_names": ["harborline", "v7-0"], "eval_site_names": ["harborline", "trivista", "busline"],
                "seen": ["harborline"], "unseen": ["busline", "trivista"]}


def _episode(i: int, site: str, diff: str, status: str, end: str, n: int, bad: int, policy: str = POLICY,
             intent: str | None = None) -> Trajectory:
    task = Task(task_id=f"eval-{i:03d}", site=site, start_url=f"http://{site}.test/",
                difficulty=diff,  # type: ignore[arg-type]
                intent=intent or f"On {site}, a room in Paris for two ({i})", constraints=[],
                source="bookingarena-local")
    steps = [Step(t=t, url=f"http://{site}.test/?t={t}", axtree="[1] [button] [Search]",
                  action="stop [done]" if t == n - 1 and end == "stop" else "click [1]",
                  parse_error="no action in the reply" if t < bad else None) for t in range(n)]
    return Trajectory(traj_id=traj_id(task.task_id, policy, 0, 0), task=task, policy=policy, steps=steps,
                      status=status, end_reason=end)  # type: ignore[arg-type]


def _verdicts(tr: Trajectory, judge: str, final: float | None) -> list[Verdict]:
    """A verdict on every step, CSR climbing to `final` on the last one (the one the figures read)."""
    if final is None:
        return []
    n = len(tr.steps)
    return [Verdict(traj_id=tr.traj_id, judge=judge, t=t, csr=final if t == n - 1 else final / 2,
                    constraints=[ConstraintVerdict(name="location", ground_truth="Paris", matching=final >= 1)])
            for t in range(n)]


def write_eval_run(path: str, judges: tuple[str, ...] = ("oracle", "rule"), section: dict[str, Any] | None = None,
                   hostile: dict[str, str] | None = None) -> RunStore:
    """EPISODES as the student's, one scripted episode that the section must leave out, and the `eval` section.

    `hostile` gives one more student episode its intent / site / end reason (the safety test)."""
    store = RunStore(path)
    trajs = [_episode(i, *e[:6]) for i, e in enumerate(EPISODES)]
    trajs.append(_episode(99, "harborline", "easy", "stopped", "stop", 2, 0, policy="scripted"))
    finals = [(e[6], e[7]) for e in EPISODES] + [(1.0, 1.0)]
    if hostile:
        trajs.append(_episode(50, hostile.get("site", "harborline"), "easy", "error",
                              hostile.get("end", "stop"), 2, 0, intent=hostile.get("intent")))
        finals.append((0.0, 0.0))
    verdicts = [v for tr, f in zip(trajs, finals) for j, x in zip(("oracle", "rule"), f) if j in judges
                for v in _verdicts(tr, j, x)]
    store.commit("trajectories", trajs[:4])  # two shards, as a streaming eval commits them
    store.commit("trajectories", trajs[4:])
    store.commit("verdicts", verdicts)
    store.update_summary("eval", section if section is not None else EVAL_SECTION)
    return store


def write_demo_run(path: str, hostile: dict[str, str] | None = None) -> RunStore:
    """What `rollwright demo` leaves: a scripted collect in RUN, the student's eval run in RUN/eval, and
    RUN/summary.json's `eval` section naming that run."""
    store = write_run(path, 6, shard=3, seed=1, shots=False)
    write_eval_run(os.path.join(path, "eval"), hostile=hostile)
    store.update_summary("eval", {**EVAL_SECTION, "run": os.path.join(path, "eval")})
    return store
