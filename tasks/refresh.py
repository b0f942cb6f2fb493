"""Moving a task's past dates into the booking window (1 to 4 months after today).

Why a whole-task shift: a stay of "March 3-5" must stay two nights, and a
return flight must stay after its departure, so every date of a task (in its
text and in its constraints) moves by one offset. A shift by whole years is
used when it lands in the window (holidays stay holidays); otherwise whole
weeks (weekends stay weekends), placed by a hash of the task id so a set of
tasks does not pile up on one day. Tasks whose dates are all today or later
are left as they are.
"""

from __future__ import annotations

import datetime as dt
import hashlib
from dataclasses import dataclass

from rollwright.schema import Task
from tasks.dates import find_mentions, resolve, rewrite, window

# WebVoyager tasks whose dates are bookings (the others' dates are facts of the past: scores, papers).
WEBVOYAGER_DATED_SITES = frozenset({"Booking", "Google Flights", "Apple"})
# WebVoyager was written around the turn of 2023/2024: a date without a year means its next occurrence after this.
WEBVOYAGER_WRITTEN = dt.date(2023, 12, 1)


@dataclass
class RefreshResult:
    task: Task
    moved: bool
    offset_days: int = 0


def _shift_years(d: dt.date, k: int) -> dt.date | None:
    try:
        return d.replace(year=d.year + k)
    except ValueError:
        return None


def choose_shift(dates: list[dt.date], today: dt.date, key: str) -> tuple[int, int]:
    """(years, days) to add to every date so the earliest lands in the window and the span is kept."""
    lo, hi = window(today)
    first, last = min(dates), max(dates)
    k = lo.year - first.year
    for kk in (k, k + 1):
        a, b = _shift_years(first, kk), _shift_years(last, kk)
        if a and b and lo <= a and b <= hi and all(_shift_years(d, kk) for d in dates):
            return kk, 0
    base = -(-(lo - first).days // 7) * 7  # the first whole-week shift reaching the window
    room = max(0, ((hi - (first + dt.timedelta(base))).days - (last - first).days) // 7)
    h = int(hashlib.sha256(key.encode()).hexdigest()[:8], 16)
    return 0, base + 7 * (h % (room + 1))


def refresh_task(task: Task, today: dt.date, reference: dt.date | None = None) -> RefreshResult:
    """The task with its dates moved into the window when any of them is before today."""
    mentions = find_mentions(task.intent)
    resolve(mentions, reference or today)
    text_dates = [p.date for m in mentions for p in m.parts if p.date]
    cons_dates = [dt.date.fromisoformat(c.value) for c in task.constraints if c.kind == "date" and isinstance(c.value, str)]
    dates = text_dates + cons_dates
    if not dates or min(dates) >= today:
        return RefreshResult(task, False)
    years, days = choose_shift(dates, today, task.task_id)

    def move(d: dt.date) -> dt.date:
        return (_shift_years(d, years) or d) if years else d + dt.timedelta(days=days)

    moved = {i: [move(p.date) for p in m.parts] for i, m in enumerate(mentions) if all(p.date for p in m.parts)}
    intent = rewrite(task.intent, mentions, moved)
    constraints = [
        c.model_copy(update={"value": move(dt.date.fromisoformat(c.value)).isoformat()})
        if c.kind == "date" and isinstance(c.value, str) else c
        for c in task.constraints
    ]
    offset = (move(min(dates)) - min(dates)).days
    return RefreshResult(task.model_copy(update={"intent": intent, "constraints": constraints}), True, offset)


def refresh_tasks(tasks: list[Task], today: dt.date, webvoyager_sites: frozenset[str] = WEBVOYAGER_DATED_SITES
                  ) -> tuple[list[Task], int]:
    """Refresh a list; WebVoyager tasks only on sites whose dates are bookings. Returns (tasks, moved)."""
    out, n = [], 0
    for t in tasks:
        if t.source == "webvoyager":
            if t.site not in webvoyager_sites:
                out.append(t)
                continue
            r = refresh_task(t, today, reference=WEBVOYAGER_WRITTEN)
        else:
            r = refresh_task(t, today)
        out.append(r.task)
        n += r.moved
    return out, n
