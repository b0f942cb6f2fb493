"""Finding dates in page text and URLs, in the formats booking sites write them.

Why a scanner rather than a parser: a judge looks for a date among many on a
page ("Jan 8, 2027", "2027-01-08", "8 January", "01/08" in the site's
locale), so the unit is a *mention* with its position (the caller reads the
line around it for context: check-in or check-out, selected or not). A
mention may lack its year; `same_day` then compares month and day only.
"""

from __future__ import annotations

import datetime as dt
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal, Union

Locale = Literal["us", "eu"]
LocaleArg = Union[Locale, Callable[[], Locale]]  # a callable is asked only when a numeric date needs the order

MONTHS = {m: i + 1 for i, m in enumerate(
    ["jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec"])}
MONTH_NAMES = ["January", "February", "March", "April", "May", "June", "July", "August", "September",
               "October", "November", "December"]
_MON = r"(jan(?:uary)?|feb(?:ruary)?|mar(?:ch)?|apr(?:il)?|may|june?|july?|aug(?:ust)?|sep(?:t(?:ember)?)?|" \
       r"oct(?:ober)?|nov(?:ember)?|dec(?:ember)?)\.?"
_ORD = r"(?:st|nd|rd|th)?"
_PATTERNS = [
    ("iso", re.compile(r"(?<!\d)(\d{4})-(\d{1,2})-(\d{1,2})(?!\d)")),
    ("mdy", re.compile(r"\b" + _MON + r"\s+(\d{1,2})" + _ORD + r"\b(?:,?\s+(\d{4})\b)?", re.I)),
    ("dmy", re.compile(r"(?<![\d/])(\d{1,2})" + _ORD + r"\s+(?:of\s+)?" + _MON + r"(?:,?\s+(\d{4})\b)?", re.I)),
    ("num", re.compile(r"(?<![\d./])(\d{1,2})/(\d{1,2})(?:/(\d{4}|\d{2}))?(?![\d/])")),
    ("dot", re.compile(r"(?<![\d.])(\d{1,2})\.(\d{1,2})\.(\d{4})(?!\d)")),
    ("dash", re.compile(r"(?<![\d-])(\d{1,2})-(\d{1,2})-(\d{4})(?![\d-])")),
    ("compact", re.compile(r"(?<!\d)(20\d{2})(\d{2})(\d{2})(?!\d)")),
]
# Cheap pre-check: no digit next to a month name or separator means no date at all.
_ANY = re.compile(r"\d[-/.]\d|\d{8}|" + _MON + r"\s+\d|\d\s+(?:of\s+)?" + _MON, re.I)


@dataclass(frozen=True, slots=True)
class DateMention:
    start: int
    end: int
    month: int
    day: int
    year: int | None = None

    def iso(self, default_year: int | None = None) -> str | None:
        y = self.year or default_year
        return f"{y:04d}-{self.month:02d}-{self.day:02d}" if y else None


def _valid(y: int | None, m: int, d: int) -> bool:
    if not (1 <= m <= 12 and 1 <= d <= 31):
        return False
    try:
        dt.date(y or 2028, m, d)  # 2028 is a leap year: Feb 29 without a year stays possible
    except ValueError:
        return False
    return True


def _scan(text: str) -> Iterator[tuple[str, int, int, tuple]]:
    for fmt, rx in _PATTERNS:
        for m in rx.finditer(text):
            yield fmt, m.start(), m.end(), m.groups()


@lru_cache(maxsize=8192)
def _scan_short(text: str) -> tuple[tuple[str, int, int, tuple], ...]:
    """The matches of a short text (a URL's value, a field's): the same few come back on every step."""
    return tuple(_scan(text))


def _valid_matches(text: str, locale: LocaleArg) -> Iterator[tuple[int, int, int | None, int, int]]:
    """(start, end, year, month, day) of every match that is a real date, pattern by pattern, overlaps kept."""
    for fmt, start, end, g in (_scan_short(text) if len(text) <= 200 else _scan(text)):
        if fmt in ("iso", "compact"):
            y, mo, d = int(g[0]), int(g[1]), int(g[2])
        elif fmt == "mdy":
            y, mo, d = (int(g[2]) if g[2] else None), MONTHS[g[0][:3].lower()], int(g[1])
        elif fmt == "dmy":
            y, mo, d = (int(g[2]) if g[2] else None), MONTHS[g[1][:3].lower()], int(g[0])
        else:
            a, b = int(g[0]), int(g[1])
            if fmt in ("num", "dash") and callable(locale):
                locale = locale()
            mo, d = (a, b) if (locale == "us" and fmt in ("num", "dash")) else (b, a)
            y = int(g[2]) if g[2] else None
            if y is not None and y < 100:
                y += 2000
        if _valid(y, mo, d):
            yield start, end, y, mo, d


_ISO_ONLY = re.compile(r"(\d{4})-(\d{1,2})-(\d{1,2})")  # a whole value such as a URL's checkin=2027-02-08


@lru_cache(maxsize=4096)
def _whole_iso(text: str) -> tuple[DateMention, ...] | None:
    """The mentions in a text that is one ISO date and nothing else (no other pattern can match inside one);
    None for any other text."""
    iso = _ISO_ONLY.fullmatch(text)
    if not iso:
        return None
    y, mo, d = int(iso.group(1)), int(iso.group(2)), int(iso.group(3))
    return (DateMention(0, len(text), mo, d, y),) if _valid(y, mo, d) else ()


class _NeedsOrder(Exception):
    """Raised by `_ask_order`: the text holds a numeric date, so its mentions depend on the page's order."""


def _ask_order() -> Locale:
    raise _NeedsOrder


@lru_cache(maxsize=8192)
def _short_any_order(text: str) -> tuple[DateMention, ...] | None:
    """The mentions of a short text whatever the order of numeric dates (None when it holds one that needs it)."""
    try:
        return tuple(_find(text, _ask_order))
    except _NeedsOrder:
        return None


@lru_cache(maxsize=8192)
def _short_in_order(text: str, locale: Locale) -> tuple[DateMention, ...]:
    return tuple(_find(text, locale))


def whole_iso(text: str) -> bool:
    """Whether `text` is one valid ISO date and nothing else."""
    return len(text) <= 10 and bool(_whole_iso(text))


def find_dates(text: str, locale: LocaleArg = "us") -> list[DateMention]:
    """Every date mention in `text`, in order of position, overlapping matches removed."""
    if len(text) <= 10:  # a URL's or a field's value such as '2027-02-08': read once, then remembered
        whole = _whole_iso(text)
        if whole is not None:
            return list(whole)
    if len(text) <= 64:  # a URL's or a field's value, the same few on every step: remembered too
        if not callable(locale):
            return list(_short_in_order(text, locale))
        got = _short_any_order(text)
        if got is not None:
            return list(got)  # the page's order is asked for only where a numeric date needs it, as below
    return _find(text, locale)


def _find(text: str, locale: LocaleArg) -> list[DateMention]:
    if not _ANY.search(text):
        return []
    found: list[DateMention] = []
    for s, e, y, mo, d in _valid_matches(text, locale):
        if not any(s < x.end and x.start < e for x in found):
            found.append(DateMention(s, e, mo, d, y))
    found.sort(key=lambda x: x.start)
    return found


def has_date(text: str, locale: LocaleArg = "us") -> bool:
    """bool(find_dates(text, locale)) without finding them all: an overlap only drops a mention once another is
    kept, so the first real date decides."""
    for m in _PATTERNS[0][1].finditer(text):  # ISO first: what URLs hold, and a match here is the answer
        if _valid(int(m.group(1)), int(m.group(2)), int(m.group(3))):
            return True
    return bool(_ANY.search(text)) and next(_valid_matches(text, locale), None) is not None


def parse_date(text: str, ref: dt.date | None = None, locale: Locale = "us") -> str | None:
    """The first date in `text` as ISO; a missing year is the first one that puts the date on or after `ref`."""
    if isinstance(text, dt.date):
        return text.isoformat()
    ms = find_dates(str(text), locale)
    if not ms:
        return None
    m = ms[0]
    if m.year:
        return m.iso()
    ref = ref or dt.date.today()
    y = ref.year
    while not _valid(y, m.month, m.day) or dt.date(y, m.month, m.day) < ref:
        y += 1
    return m.iso(y)


def same_day(mention: DateMention, iso: str) -> bool:
    y, mo, d = (int(x) for x in iso.split("-"))
    return mention.month == mo and mention.day == d and (mention.year is None or mention.year == y)


def spoken(iso: str, with_year: bool = True) -> str:
    """'2027-02-08' -> 'February 8, 2027' (the tasks' own style), or 'February 8'."""
    y, mo, d = (int(x) for x in iso.split("-"))
    return f"{MONTH_NAMES[mo - 1]} {d}, {y}" if with_year else f"{MONTH_NAMES[mo - 1]} {d}"
