"""What the teacher is trying to reach: the task's structured constraints, read into one typed goal.

Why a goal object and not the constraint list: the plans ask questions
("how many adults?", "which filters?", "must I open a listing?") whose
answers combine several constraints (guests = adults + children). The error
model perturbs this goal, not the page: a teacher that misread the task acts
consistently on its misreading, as a person or an LLM would.
"""

from __future__ import annotations

import datetime as dt
import re
from dataclasses import dataclass, field, replace
from typing import Any

from rollwright.schema import Task

FILTER_NAMES = ("pet_friendly", "pool", "wifi", "parking", "kitchen", "hot_tub", "ski_in_out", "free_cancellation",
                "breakfast", "rental_type", "property_type", "bedrooms", "star_rating", "min_rating", "max_price",
                "airline", "stops", "operator", "mode")
AMENITIES = ("pet_friendly", "pool", "wifi", "parking", "kitchen", "hot_tub", "ski_in_out", "free_cancellation",
             "breakfast")


@dataclass
class Goal:
    product: str  # "stays" | "flights" | "bus" | "routes"
    location: str | None = None
    origin: str | None = None
    destination: str | None = None
    start: dt.date | None = None
    end: dt.date | None = None
    depart: dt.date | None = None
    ret: dt.date | None = None
    adults: int | None = None
    children: int = 0
    rooms: int | None = None
    passengers: int | None = None
    trip_type: str | None = None
    cabin: str | None = None
    filters: dict[str, Any] = field(default_factory=dict)  # name -> wanted value (amenities True)
    select: bool = False
    book: bool = False  # the task asks for the booking page, not just the listing

    def copy(self, **changes: Any) -> Goal:
        return replace(self, filters=dict(self.filters), **changes)

    @property
    def count_fields(self) -> dict[str, int]:
        """Stepper / select targets by their usual label word."""
        out: dict[str, int] = {}
        if self.product == "stays":
            if self.adults is not None:
                out["adults"] = self.adults
            out["children"] = self.children
            if self.rooms is not None:
                out["rooms"] = self.rooms
        elif self.passengers is not None:
            out["passengers"] = self.passengers
            out["adults"] = self.passengers
        return out


def _date(v: Any) -> dt.date | None:
    try:
        return dt.date.fromisoformat(str(v)[:10])
    except ValueError:
        return None


def _int(v: Any) -> int | None:
    try:
        return int(float(v))
    except (TypeError, ValueError):
        return None


def goal_of(task: Task) -> Goal:
    c = {k.name: k.value for k in task.constraints}
    if "mode" in c or (("origin" in c or "destination" in c) and not any(
            k in c for k in ("departure_date", "passengers", "trip_type", "cabin_class", "airline", "operator",
                             "return_date", "stops"))):
        product = "routes"
    elif "operator" in c or ("origin" in c and _bus_words(task.intent) and not any(
            k in c for k in ("cabin_class", "trip_type", "return_date", "airline", "stops"))):
        product = "bus"
    elif "origin" in c or "destination" in c:
        product = "flights"
    else:
        product = "stays"
    g = Goal(product=product, location=c.get("location"), origin=c.get("origin"), destination=c.get("destination"),
             start=_date(c.get("start_date")), end=_date(c.get("end_date")), depart=_date(c.get("departure_date")),
             ret=_date(c.get("return_date")), rooms=_int(c.get("rooms")), trip_type=c.get("trip_type"),
             cabin=c.get("cabin_class"), select=bool(c.get("made_selection", False)))
    children = _int(c.get("children")) or 0
    adults = _int(c.get("adults"))
    guests = _int(c.get("guests"))
    if adults is None and guests is not None:
        adults = max(1, guests - children)
    g.adults, g.children = adults, children
    g.passengers = _int(c.get("passengers")) or (adults if product != "stays" else None)
    if product == "flights" and not g.trip_type:
        g.trip_type = "round-trip" if g.ret else "one-way"
    for name in FILTER_NAMES:
        if name in c and c[name] is not None and c[name] is not False:
            g.filters[name] = c[name]
    words = task.intent.casefold()
    g.book = g.select and any(w in words for w in ("booking page", "book it", "reserve", "checkout", "continue"))
    return g


def _bus_words(intent: str) -> bool:
    return re.search(r"\b(bus|buses|coach|coaches)\b", intent, re.I) is not None
