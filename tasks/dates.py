"""Dates written in words inside task text: finding them, and writing them back moved.

Why our own reader: task text says "December 25-26", "Jan. 22", "Dec 18th",
"February 14-21, 2024", "6 March to 8 March 2024" or "March 5, 2027". A
refresh must move each of these and leave every other word alone, so a
mention is kept as its parts (month, day, year, each with its span in the
text and its written style) and only those parts are rewritten.
"""

from __future__ import annotations

import calendar
import datetime as dt
import re
from dataclasses import dataclass, field

MONTHS = {m.lower(): i for i, m in enumerate(calendar.month_name) if m}
MONTHS.update({m.lower(): i for i, m in enumerate(calendar.month_abbr) if m})
MONTHS["sept"] = 9
_MON = r"(?P<{n}>" + "|".join(sorted(MONTHS, key=len, reverse=True)) + r")(?P<{n}dot>\.)?"
_DAY = r"(?P<{n}>[0-3]?\d)(?P<{n}sfx>st|nd|rd|th)?"
_YEAR = r"(?P<{n}>(?:19|20)\d\d)"

# month-first: "March 5", "Mar. 5th", "February 14-21, 2024", "Jan 22 to 25", "March 5, 2027"
_MONTH_FIRST = re.compile(
    r"\b" + _MON.format(n="m1") + r"\s+" + _DAY.format(n="d1")
    + r"(?:(?P<sep>\s?[-–]\s?|\s+to\s+)" + _DAY.format(n="d2") + r"(?![\d:])(?!\s+(?:" + "|".join(MONTHS) + r")\b))?"
    + r"(?:(?P<ycomma>,?\s+)" + _YEAR.format(n="y") + r")?\b(?![:/])",
    re.IGNORECASE,
)
# day-first: "6 March", "1 January 2000", "8 March 2024"
_DAY_FIRST = re.compile(
    r"\b" + _DAY.format(n="d1") + r"\s+" + _MON.format(n="m1") + r"(?:(?P<ycomma>,?\s+)" + _YEAR.format(n="y") + r")?\b",
    re.IGNORECASE,
)
_ISO = re.compile(r"\b(?P<iso>\d{4}-\d{2}-\d{2})\b")
# numeric: "20/12/2023" (day first when the first number is over 12), "03/14/2025" (US)
_NUMERIC = re.compile(r"\b(?P<a>[0-3]?\d)/(?P<b>[0-3]?\d)/(?P<y>(?:19|20)\d\d)\b")


@dataclass
class Part:
    """One date inside a mention, with the spans of its written pieces."""

    month: int
    day: int
    year: int | None
    month_span: tuple[int, int] | None  # None: the month is the previous part's ("February 14-21")
    month_style: str  # "full", "abbr", "abbr." (abbreviation with a dot)
    day_span: tuple[int, int]
    suffix: bool
    date: dt.date | None = None  # resolved


@dataclass
class Mention:
    span: tuple[int, int]
    parts: list[Part]
    year_span: tuple[int, int] | None = None
    iso: bool = False
    day_first: bool = False
    numeric: str = ""  # "dmy" or "mdy" for numeric dates
    notes: list[str] = field(default_factory=list)


def _mspan(m: re.Match[str], n: str) -> tuple[int, int]:
    """The month's span, with its dot when written ("Jan.")."""
    return (m.start(n), m.end(n + "dot") if m[n + "dot"] else m.end(n))


def _dspan(m: re.Match[str], n: str) -> tuple[int, int]:
    """The day's span, with its ordinal suffix when written ("25th")."""
    return (m.start(n), m.end(n + "sfx") if m[n + "sfx"] else m.end(n))


def _style(token: str, dot: str | None) -> str:
    if token.lower() in (m.lower() for m in calendar.month_name if m):
        return "full"
    return "abbr." if dot else "abbr"


def find_mentions(text: str) -> list[Mention]:
    """Every date mention in `text`, in order; overlapping matches keep the first."""
    out: list[Mention] = []
    taken: list[tuple[int, int]] = []

    def free(a: int, b: int) -> bool:
        return all(b <= x or a >= y for x, y in taken)

    for m in _MONTH_FIRST.finditer(text):
        mon = MONTHS[m["m1"].lower()]
        d1 = int(m["d1"])
        if not 1 <= d1 <= 31:
            continue
        year = int(m["y"]) if m["y"] else None
        parts = [Part(mon, d1, year, _mspan(m, "m1"), _style(m["m1"], m["m1dot"]), _dspan(m, "d1"), bool(m["d1sfx"]))]
        if m["d2"] and 1 <= int(m["d2"]) <= 31 and int(m["d2"]) >= d1:
            parts.append(Part(mon, int(m["d2"]), year, None, parts[0].month_style, _dspan(m, "d2"), bool(m["d2sfx"])))
        out.append(Mention(m.span(), parts, m.span("y") if m["y"] else None))
        taken.append(m.span())
    for m in _DAY_FIRST.finditer(text):
        if not free(*m.span()) or not 1 <= int(m["d1"]) <= 31:
            continue
        year = int(m["y"]) if m["y"] else None
        parts = [Part(MONTHS[m["m1"].lower()], int(m["d1"]), year, _mspan(m, "m1"), _style(m["m1"], m["m1dot"]),
                      _dspan(m, "d1"), bool(m["d1sfx"]))]
        out.append(Mention(m.span(), parts, m.span("y") if m["y"] else None, day_first=True))
        taken.append(m.span())
    for m in _ISO.finditer(text):
        if not free(*m.span()):
            continue
        try:
            d = dt.date.fromisoformat(m["iso"])
        except ValueError:
            continue
        out.append(Mention(m.span(), [Part(d.month, d.day, d.year, None, "iso", m.span(), False, d)], iso=True))
    for m in _NUMERIC.finditer(text):
        if not free(*m.span()):
            continue
        a, b, y = int(m["a"]), int(m["b"]), int(m["y"])
        order = "dmy" if a > 12 else "mdy"
        d = _valid(y, b, a) if order == "dmy" else _valid(y, a, b)
        if d:
            out.append(Mention(m.span(), [Part(d.month, d.day, y, None, "numeric", m.span(), False, d)],
                               iso=True, numeric=order))
    return sorted(out, key=lambda x: x.span)


def _valid(year: int, month: int, day: int) -> dt.date | None:
    try:
        return dt.date(year, month, day)
    except ValueError:
        return None


def resolve(mentions: list[Mention], reference: dt.date) -> None:
    """Give every part a full date. A part without a year takes the year of the
    nearest later mention that writes one (so "6 March to 8 March 2024" reads as
    2024), else the next occurrence on or after `reference`; dates keep their
    written order, so a later date never lands before an earlier one."""
    years = [(i, m.parts[0].year) for i, m in enumerate(mentions) if m.parts[0].year]
    prev: dt.date | None = None
    for i, m in enumerate(mentions):
        for p in m.parts:
            if p.date is not None:
                prev = p.date
                continue
            year = p.year or next((y for j, y in years if j > i), None)
            if year is not None:
                d = _valid(year, p.month, p.day)
                if d and p.year is None and prev and d < prev:
                    d = _valid(year + 1, p.month, p.day) or d
                if d and p.year is None and not prev and any(j > i for j, _ in years):
                    later = next(mm.parts[0] for mm in mentions[i + 1:] if mm.parts[0].year)
                    nxt = _valid(later.year or year, later.month, later.day)
                    if nxt and d > nxt:
                        d = _valid(year - 1, p.month, p.day) or d
            else:
                base = prev or reference
                d = _valid(base.year, p.month, p.day)
                if d is None or d < base:
                    d = _valid(base.year + 1, p.month, p.day)
            p.date = d
            if d:
                prev = d


def _month_text(month: int, style: str) -> str:
    if style == "full":
        return calendar.month_name[month]
    return calendar.month_abbr[month] + ("." if style == "abbr." and month != 5 else "")


def ordinal(day: int) -> str:
    sfx = "th" if 11 <= day % 100 <= 13 else {1: "st", 2: "nd", 3: "rd"}.get(day % 10, "th")
    return f"{day}{sfx}"


def rewrite(text: str, mentions: list[Mention], moved: dict[int, list[dt.date]]) -> str:
    """Text with mention i's parts replaced by moved[i] (same styles); other text untouched."""
    edits: list[tuple[int, int, str]] = []
    for i, m in enumerate(mentions):
        if i not in moved:
            continue
        new = moved[i]
        if m.numeric:
            d = new[0]
            edits.append((*m.span, f"{d.day:02d}/{d.month:02d}/{d.year}" if m.numeric == "dmy"
                          else f"{d.month:02d}/{d.day:02d}/{d.year}"))
            continue
        if m.iso:
            edits.append((*m.span, new[0].isoformat()))
            continue
        for k, (p, d) in enumerate(zip(m.parts, new)):
            day = ordinal(d.day) if p.suffix else str(d.day)
            if p.month_span:
                edits.append((*p.month_span, _month_text(d.month, p.month_style)))
                edits.append((*p.day_span, day))
            elif d.month != new[k - 1].month:
                edits.append((*p.day_span, f"{_month_text(d.month, p.month_style)} {day}"))
            else:
                edits.append((*p.day_span, day))
        if m.year_span:
            edits.append((*m.year_span, str(new[-1].year)))
    for a, b, s in sorted(edits, reverse=True):
        text = text[:a] + s + text[b:]
    return text


def words(d: dt.date) -> str:
    """The way our own tasks write a date: "March 5, 2027"."""
    return f"{calendar.month_name[d.month]} {d.day}, {d.year}"


def add_months(d: dt.date, n: int) -> dt.date:
    y, m = divmod(d.month - 1 + n, 12)
    y, m = d.year + y, m + 1
    return dt.date(y, m, min(d.day, calendar.monthrange(y, m)[1]))


def window(today: dt.date) -> tuple[dt.date, dt.date]:
    """Booking dates must fall 1 to 4 months after today (inclusive)."""
    return add_months(today, 1), add_months(today, 4)
