"""The teacher's configurable mistakes, so its trajectories have a realistic spread of CSR.

Mistakes a capable LLM agent makes on booking sites (METHOD.md: "a date one
day off" is the typical one), each with its own probability per episode:

    date_off     one date of the task is read one day early or late
    skip_filter  one filter the task asks for is forgotten
    wrong_count  a guest / passenger count is off by one
    wrong_pick   a result is opened without checking it fits
    stray_click  one click on something unrelated (a sort link, a help page), then carry on
    early_stop   stop before the task is finished
    wrong_place  a neighbouring place is picked from a suggestion list ("Park City" for "Paris")

The draw is deterministic per (task, seed): `ErrorModel.draw(task_id, seed)`
returns the same `Mistakes` every time, so a rerun reproduces a trajectory.
Profiles by name: "off" (none), "default" (a minority fully successful, most
partially), "light", "heavy".
"""

from __future__ import annotations

import datetime as dt
import hashlib
import random
from dataclasses import dataclass, field

from policies.scripted.goals import Goal


@dataclass(frozen=True)
class ErrorModel:
    name: str = "default"
    date_off: float = 0.55
    skip_filter: float = 0.6
    wrong_count: float = 0.5
    wrong_pick: float = 0.45
    stray_click: float = 0.2
    early_stop: float = 0.3
    wrong_place: float = 0.15

    @classmethod
    def profile(cls, name: str) -> ErrorModel:
        try:
            return _PROFILES[name]
        except KeyError:
            raise ValueError(f"unknown error profile {name!r}; known: {', '.join(_PROFILES)}") from None

    @property
    def off(self) -> bool:
        return not any((self.date_off, self.skip_filter, self.wrong_count, self.wrong_pick, self.stray_click,
                        self.early_stop, self.wrong_place))

    def rng(self, task_id: str, seed: int) -> random.Random:
        h = hashlib.sha256(f"{self.name}|{task_id}|{seed}".encode()).digest()
        return random.Random(int.from_bytes(h[:8], "big"))

    def draw(self, task_id: str, seed: int) -> Mistakes:
        r = self.rng(task_id, seed)
        rolls = [r.random() for _ in range(7)]
        return Mistakes(date_off=rolls[0] < self.date_off, skip_filter=rolls[1] < self.skip_filter,
                        wrong_count=rolls[2] < self.wrong_count, wrong_pick=rolls[3] < self.wrong_pick,
                        stray_click=rolls[4] < self.stray_click, early_stop=rolls[5] < self.early_stop,
                        wrong_place=rolls[6] < self.wrong_place, salt=r.randrange(1 << 30))


@dataclass
class Mistakes:
    date_off: bool = False
    skip_filter: bool = False
    wrong_count: bool = False
    wrong_pick: bool = False
    stray_click: bool = False
    early_stop: bool = False
    wrong_place: bool = False
    salt: int = 0
    applied: list[str] = field(default_factory=list)  # what was actually changed (for the record and tests)

    def apply(self, goal: Goal) -> Goal:
        """The goal as the mistaken teacher believes it."""
        r = random.Random(self.salt)
        g = goal.copy()
        if self.date_off:
            keys = [k for k in ("start", "end", "depart", "ret") if getattr(g, k) is not None]
            if keys:
                k = r.choice(keys)
                setattr(g, k, getattr(g, k) + dt.timedelta(days=r.choice((-1, 1))))
                if g.start and g.end and g.end <= g.start:
                    setattr(g, k, getattr(goal, k) + dt.timedelta(days=1 if k == "end" else -1))
                self.applied.append(f"date_off:{k}")
        if self.wrong_count:
            if g.product == "stays" and g.adults is not None:
                g.adults = g.adults + 1 if g.adults <= 1 or r.random() < 0.5 else g.adults - 1
                self.applied.append("wrong_count:adults")
            elif g.passengers is not None:
                g.passengers = g.passengers + 1 if g.passengers <= 1 or r.random() < 0.5 else g.passengers - 1
                self.applied.append("wrong_count:passengers")
        if self.skip_filter and g.filters:
            k = r.choice(sorted(g.filters))
            del g.filters[k]
            self.applied.append(f"skip_filter:{k}")
        return g

    def stray_step(self) -> int:
        return 1 + random.Random(self.salt + 1).randrange(4)

    def stop_step(self, planned: int) -> int:
        """The step at which an early stop happens (before the plan would end)."""
        return max(1, int(planned * random.Random(self.salt + 2).uniform(0.35, 0.9)))


_PROFILES: dict[str, ErrorModel] = {
    "off": ErrorModel("off", 0, 0, 0, 0, 0, 0, 0),
    "default": ErrorModel(),
    "light": ErrorModel("light", 0.15, 0.2, 0.15, 0.15, 0.05, 0.08, 0.04),
    "heavy": ErrorModel("heavy", 0.6, 0.7, 0.6, 0.6, 0.3, 0.4, 0.25),
}
