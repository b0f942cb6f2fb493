"""Prices by date: deterministic functions of a base price, the date and its distance from "today".

Why functions: one formula serves the pages, the task generator (max_price
constraints) and the oracle, so a price never disagrees between them.
"""

from __future__ import annotations

from datetime import date, timedelta

CABIN_FACTOR = {"economy": 1.0, "premium economy": 1.7, "business": 3.6, "first": 6.0}


def _noise(key: int, day: date, spread: float) -> float:
    h = (key * 2654435761 + day.toordinal() * 40503) % 10007
    return 1 + spread * (h / 10007 * 2 - 1)


def nightly(base: float, pid: int, day: date) -> float:
    """The price of the night starting on `day`: weekends +18%, summer and the holidays +15%, ±6% noise."""
    f = 1.18 if day.weekday() in (4, 5) else 1.0
    if day.month in (7, 8) or (day.month == 12 and day.day >= 20):
        f *= 1.15
    return round(base * f * _noise(pid, day, 0.06))


def stay_price(base: float, pid: int, checkin: date, checkout: date) -> tuple[float, float]:
    """(average nightly price, total) for the nights from checkin up to checkout."""
    nights = max(1, (checkout - checkin).days)
    total = sum(nightly(base, pid, checkin + timedelta(i)) for i in range(nights))
    return round(total / nights, 2), float(total)


def fare(base: float, fid: int, day: date, today: date, cabin: str = "economy") -> float:
    """A ticket's price: dearer inside three weeks, on Fridays and Sundays, by cabin, with ±8% noise."""
    ahead = (day - today).days
    f = 1 + max(0, 21 - ahead) / 30
    if day.weekday() in (4, 6):
        f *= 1.12
    return round(base * f * CABIN_FACTOR[cabin] * _noise(fid, day, 0.08), 2)


def bus_fare(base: float, tid: int, day: date, today: date) -> float:
    ahead = (day - today).days
    return round(base * (1 + max(0, 7 - ahead) / 14) * _noise(tid, day, 0.1), 2)
