"""What an agent sees after each step (DESIGN.md's Observation contract)."""

from __future__ import annotations

from dataclasses import dataclass, field

from rollwright.schema import Tab


@dataclass
class Observation:
    """One look at the active tab.

    axtree: one element per line, `[id] [role] [name] [prop: value, ...]`, page order,
    every frame included; ids are what actions take. action_error: why the last
    action could not be done (the agent's mistake). error: page-level trouble such
    as a deadline that passed. truncated: the tree hit its size cap (a marker line
    says so at the end).
    """

    url: str
    title: str
    tabs: list[Tab] = field(default_factory=list)
    axtree: str = ""
    screenshot: bytes | None = None
    action_error: str | None = None
    error: str | None = None
    truncated: bool = False
