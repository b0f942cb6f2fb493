"""Records for judge tests: a New Orleans hotel task and steps with pages written as the tree text webenv emits."""

from __future__ import annotations

from rollwright.schema import Constraint, PageState, Step, Task, Trajectory, traj_id

NOLA = [Constraint(name="location", value="New Orleans", kind="location"),
        Constraint(name="start_date", value="2027-02-08", kind="date"),
        Constraint(name="guests", value=3, kind="count"),
        Constraint(name="made_selection", value=True, kind="selection")]


def task(constraints=None, intent="On hilton.com, find a hotel in New Orleans on February 08 for 3 people",
         site="harborline", task_id="nola", difficulty="easy") -> Task:
    return Task(task_id=task_id, site=site, start_url="http://harborlinehotels.test/", intent=intent,
                difficulty=difficulty, constraints=list(NOLA if constraints is None else constraints))


def step(t: int, action: str, url: str = "http://x.test/", tree: str = "", facts: dict | None = None,
         kind: str = "results", reasoning: str = "") -> Step:
    return Step(t=t, url=url, axtree=tree or f"[1] [heading] [page {t}]", action=action,
                reasoning=reasoning or f"reasoning for step {t}",
                oracle=PageState(site="harborline", kind=kind, facts=facts or {}))


def traj(steps: list[Step], tk: Task | None = None, seed: int = 0) -> Trajectory:
    tk = tk or task()
    return Trajectory(traj_id=traj_id(tk.task_id, "scripted", seed, 0), task=tk, policy="scripted", seed=seed,
                      steps=steps)
