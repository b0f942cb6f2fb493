"""One planned step: the action text plus what it is for, so the reasoning can say why in words."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class Move:
    action: str
    why: str  # a key of policies.scripted.reasoning's templates
    detail: dict[str, Any] = field(default_factory=dict)
    done: bool = False  # a stop that ends the episode


@dataclass
class Memory:
    """What the teacher remembers within one episode (the tree cannot show everything, e.g. chip filters)."""

    picked: set[str] = field(default_factory=set)  # location fields whose suggestion was picked
    applied: set[str] = field(default_factory=set)  # filter names applied (or given up on)
    tries: dict[str, int] = field(default_factory=dict)  # attempts per field/filter key
    booked: bool = False
    pages_seen: int = 0
    back_steps: int = 0
    steps: int = 0
    last_action: str = ""
    last_filter: str = ""  # label of the filter the last step applied (to undo one that empties the list)
    quirks: set[str] = field(default_factory=set)  # mistakes the plans carry out themselves (error model)
    stray_done: bool = False
    opened: set[str] = field(default_factory=set)  # listing names already opened

    def attempt(self, key: str, limit: int = 3) -> bool:
        """Count one try at `key`; False once it has been tried `limit` times (give up, move on)."""
        n = self.tries.get(key, 0)
        if n >= limit:
            return False
        self.tries[key] = n + 1
        return True
