"""Ground-truth constraints: building them with their kind, and normalising their values.

Why one place: the judges match values by kind (dates as ISO strings, counts as
ints, amenities as booleans, categories in lower case, prices and ratings as
bounds), so every task set must write values the same way. A task file that
breaks these rules is rejected with the constraint's position, not silently
compared wrong later.
"""

from __future__ import annotations

import datetime as dt
import re
from typing import Any

from rollwright.schema import CONSTRAINT_KINDS, Constraint

ISO_DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")


def kind_of(name: str) -> str:
    """The vocabulary's kind for a name; names outside it are free text."""
    return CONSTRAINT_KINDS.get(name, "text")


def normalise_value(kind: str, value: Any) -> Any:
    """The canonical form of `value` for `kind`; raises ValueError saying what is wrong."""
    if kind == "date":
        if isinstance(value, dt.date):
            return value.isoformat()
        if not isinstance(value, str) or not ISO_DATE.match(value):
            raise ValueError(f"must be an ISO date YYYY-MM-DD, got {value!r}")
        dt.date.fromisoformat(value)  # rejects 2027-02-30
        return value
    if kind == "count":
        if isinstance(value, bool) or not isinstance(value, int | float) or int(value) != value or value < 0:
            raise ValueError(f"must be a non-negative integer, got {value!r}")
        return int(value)
    if kind in ("amenity", "selection"):
        if isinstance(value, str) and value.strip().lower() in ("true", "false"):
            return value.strip().lower() == "true"
        if not isinstance(value, bool):
            raise ValueError(f"must be true or false, got {value!r}")
        return value
    if kind in ("price", "rating"):
        if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
            raise ValueError(f"must be a non-negative number, got {value!r}")
        return int(value) if float(value).is_integer() else float(value)
    if kind == "category":
        if not isinstance(value, str) or not value.strip():
            raise ValueError(f"must be a non-empty text, got {value!r}")
        return " ".join(value.strip().lower().split())
    if kind in ("location", "origin", "destination"):
        if not isinstance(value, str) or not value.strip():
            raise ValueError(f"must be a place name, got {value!r}")
        return " ".join(value.strip().split())
    if value is None:
        raise ValueError("must have a value")
    return value


def make(name: str, value: Any, kind: str | None = None) -> Constraint:
    """A constraint with its vocabulary kind and a normalised value."""
    k = kind or kind_of(name)
    return Constraint(name=name, value=normalise_value(k, value), kind=k)


def constraint_key(constraints: list[Constraint]) -> frozenset[tuple[str, str]]:
    """An order-free identity of a constraint set, for deduplication and disjointness."""
    return frozenset((c.name, repr(c.value)) for c in constraints)


def as_dict(constraints: list[Constraint]) -> dict[str, Any]:
    return {c.name: c.value for c in constraints}
