"""The policy contract (STYLE.md): one async `act(task, observation, history) -> Decision`.

A policy never raises for a bad reply: an unparseable answer comes back as a
Decision with `action=None` and `parse_error` set, so the episode records it
and goes on. It raises PolicyError (server down, context exceeded) only when
it could not ask at all; the episode records that on the trajectory.

`current_episode` carries the trajectory's id, seed and step index from
`run_episode` to the policy without widening `act`: a ServerPool uses the id
as its stickiness key, the seed varies sampling per step.
"""

from __future__ import annotations

import contextvars
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from pydantic import BaseModel

from rollwright.schema import Step, Task


class Decision(BaseModel):
    reasoning: str
    action: str | None
    parse_error: str | None = None
    llm_tokens: int = 0
    latency_ms: float = 0.0
    raw: str = ""


@runtime_checkable
class Policy(Protocol):
    name: str

    async def act(self, task: Task, observation: Any, history: list[Step]) -> Decision: ...


@dataclass(frozen=True)
class EpisodeContext:
    traj_id: str
    seed: int = 0
    t: int = 0


current_episode: contextvars.ContextVar[EpisodeContext | None] = contextvars.ContextVar(
    "rollwright_current_episode", default=None)


def tab_lines(observation: Any) -> list[str]:
    """Open tabs as one line each, 'title (url)', the active one marked; tabs may be models or dicts."""
    out = []
    for tab in getattr(observation, "tabs", None) or []:
        get = tab.get if isinstance(tab, dict) else lambda k, d=None, _t=tab: getattr(_t, k, d)
        title = get("title", "") or "(untitled)"
        line = f"{title} ({get('url', '')})"
        out.append(line + (" (active)" if get("active", False) else ""))
    return out


def previous(history: list[Step]) -> tuple[list[str], list[str]]:
    """(actions, reasonings) of the steps that chose an action; parse-error steps are skipped."""
    done = [s for s in history if s.action]
    return [s.action for s in done], [s.reasoning for s in done]
