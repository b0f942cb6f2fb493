"""ScriptedTeacher: a heuristic agent for the offline web that satisfies the Policy protocol.

It reads the task's structured constraints (Task.constraints, never the
oracle), looks at each observation's accessibility tree, and answers one
action of the grammar with a reasoning, as an LLM teacher would. It knows no
site by name and no URL but the start page: fields are found by role and
label (policies.scripted.fields), results by their cards.

    teacher = ScriptedTeacher()                 # default error profile -> policy name "scripted:default"
    teacher = ScriptedTeacher(errors="off")     # no mistakes -> policy name "scripted"
    traj = await run_episode(session, teacher, task, seed=3)

State: one small Memory per episode, keyed by the episode's trajectory id
(policies.base.current_episode) so one teacher can serve many concurrent
episodes; it is created on an episode's first step and dropped when the
episode stops (and bounded, for episodes cut off by a step cap).
"""

from __future__ import annotations

import random
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

from policies.base import Decision, current_episode
from policies.scripted.error_model import ErrorModel, Mistakes
from policies.scripted.goals import Goal, goal_of
from policies.scripted.moves import Memory, Move
from policies.scripted.plans import next_move
from policies.scripted.reasoning import explain
from policies.scripted.results import zone
from policies.scripted.tree import Tree
from rollwright.schema import Step, Task

_MAX_EPISODES = 4096


@dataclass
class _Episode:
    goal: Goal
    mistakes: Mistakes
    rng: random.Random
    mem: Memory = field(default_factory=Memory)
    stop_at: int | None = None


class ScriptedTeacher:
    """A Policy (policies.base): `await act(task, observation, history) -> Decision`."""

    def __init__(self, errors: ErrorModel | str | None = "default", seed: int = 0):
        if errors is None:
            errors = "off"
        self.errors = ErrorModel.profile(errors) if isinstance(errors, str) else errors
        self.seed = seed
        self.name = "scripted" if self.errors.off else f"scripted:{self.errors.name}"
        self._episodes: OrderedDict[str, _Episode] = OrderedDict()

    def _episode(self, task: Task, history: list[Step]) -> tuple[str, _Episode]:
        ctx = current_episode.get()
        key = ctx.traj_id if ctx is not None else task.task_id
        seed = (ctx.seed if ctx is not None else 0) + self.seed
        ep = self._episodes.get(key)
        if ep is None or not history:
            mistakes = self.errors.draw(task.task_id, seed)
            goal = mistakes.apply(goal_of(task))
            ep = _Episode(goal, mistakes, self.errors.rng(task.task_id + "#text", seed))
            if mistakes.wrong_place:
                ep.mem.quirks.add("wrong_suggestion")
            if mistakes.early_stop:
                ep.stop_at = mistakes.stop_step(4 + 2 * len(task.constraints))
            self._episodes[key] = ep
            while len(self._episodes) > _MAX_EPISODES:
                self._episodes.popitem(last=False)
        return key, ep

    def mistakes_for(self, task: Task, seed: int = 0) -> Mistakes:
        """The mistakes an episode of `task` with this seed will make (what the error model draws)."""
        m = self.errors.draw(task.task_id, seed + self.seed)
        m.apply(goal_of(task))
        return m

    async def act(self, task: Task, observation: Any, history: list[Step]) -> Decision:
        started = time.perf_counter()
        key, ep = self._episode(task, history)
        tree = Tree(getattr(observation, "axtree", "") or "")
        t = len(history)
        move = self._mistake(ep, tree, t) or next_move(tree, ep.goal, ep.mem, strict_pick=not ep.mistakes.wrong_pick)
        ep.mem.steps += 1
        ep.mem.last_action = move.action
        reasoning = explain(move, ep.rng)
        if move.done or move.action.startswith("stop"):
            self._episodes.pop(key, None)
        return Decision(reasoning=reasoning, action=move.action, latency_ms=(time.perf_counter() - started) * 1000,
                        raw=f"{reasoning}\n```{move.action}```")

    def _mistake(self, ep: _Episode, tree: Tree, t: int) -> Move | None:
        m = ep.mistakes
        if ep.stop_at is not None and t >= ep.stop_at:
            return Move("stop [done]", "early_stop", done=True)
        if m.stray_click and not ep.mem.stray_done and t >= m.stray_step():
            links = [n for n in tree.find_all(("link",)) if zone(tree, n) in ("main nav", "navigation", "contentinfo")
                     and n.name and not n.url.rstrip("/").endswith(":") and n.url not in ("/", "")]
            if links:
                ep.mem.stray_done = True
                pick = ep.rng.choice(links)
                return Move(f"click [{pick.id}]", "stray", {"label": pick.name})
        return None
