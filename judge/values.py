"""Normalising constraint values by kind, and deciding whether an observed value meets one.

Why one module: extraction, every judge, agreement and the metrics must agree
on what "the same value" means, or a judge would be graded against its own
spelling. Dates become ISO strings, counts ints (words too: "three"),
amenities and selection booleans (strings like "True" too), categories lower
case with a few synonyms, prices and ratings numbers (a price bound is met by
anything at or under it, a rating bound by anything at or over it), places
canonical city names.
"""

from __future__ import annotations

import datetime as dt
import re
from functools import lru_cache
from typing import Any

from judge.dates import find_dates, parse_date
from judge.places import canonical_place, fold, same_place
from rollwright.schema import CONSTRAINT_KINDS

WORD_NUMBERS = {w: i for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen "
    "seventeen eighteen nineteen twenty".split())}
WORD_NUMBERS.update({"a couple": 2, "a pair": 2, "single": 1, "solo": 1, "couple": 2, "pair": 2})
_TRUE = {"true", "yes", "y", "1", "met", "matched", "match", "correct", "satisfied", "on", "checked"}
_FALSE = {"false", "no", "n", "0", "not met", "unmatched", "mismatch", "incorrect", "unsatisfied", "off",
          "none", "null", "unchecked", "partial", "partially", "unknown", "n/a"}
_NUM = re.compile(r"-?\d+(?:[.,]\d+)?")
# Category spellings sites and LLMs use for one value.
CATEGORY_SYNONYMS = {
    "entire home": ["entire place", "entire home/apt", "entire home apt", "whole home", "entire rental unit",
                    "entire house"],
    "private room": ["room", "private rooms"],
    "business": ["business class"], "economy": ["economy class", "coach"],
    "premium economy": ["premium economy class", "premium"], "first": ["first class"],
    "nonstop": ["non-stop", "direct", "0 stops", "no stops", "non stop"],
    "1 stop": ["one stop", "1 stop or fewer", "up to 1 stop"],
    "round trip": ["roundtrip", "round-trip", "return"], "one way": ["one-way", "oneway"],
}
_CAT = {fold(s): fold(k) for k, vs in CATEGORY_SYNONYMS.items() for s in [k, *vs]}


def kind_of(name: str) -> str:
    return CONSTRAINT_KINDS.get(canonical_name(name), "text")


def canonical_name(name: str) -> str:
    """'Start Date', 'start-date', 'check_in' -> 'start_date'; unknown names are snake-cased."""
    n = re.sub(r"[^a-z0-9]+", "_", str(name).strip().lower()).strip("_")
    return NAME_ALIASES.get(n, n)


NAME_ALIASES = {
    "check_in": "start_date", "checkin": "start_date", "check_in_date": "start_date", "arrival_date": "start_date",
    "check_out": "end_date", "checkout": "end_date", "check_out_date": "end_date", "departure_date_hotel": "end_date",
    "depart_date": "departure_date", "outbound_date": "departure_date", "return": "return_date",
    "inbound_date": "return_date", "city": "location", "destination_city": "destination", "from": "origin",
    "to": "destination", "departure_location": "origin", "departure_city": "origin", "arrival_city": "destination",
    "number_of_guests": "guests", "guest_count": "guests", "num_guests": "guests", "people": "guests",
    "number_of_adults": "adults", "number_of_rooms": "rooms", "number_of_bedrooms": "bedrooms",
    "number_of_passengers": "passengers", "travelers": "passengers", "travellers": "passengers",
    "pets": "pet_friendly", "pets_allowed": "pet_friendly", "pet_friendly_": "pet_friendly",
    "price": "max_price", "budget": "max_price", "max_budget": "max_price", "price_limit": "max_price",
    "rating": "min_rating", "review_score": "min_rating", "stars": "star_rating", "hotel_class": "star_rating",
    "selection": "made_selection", "class": "cabin_class", "cabin": "cabin_class", "type": "rental_type",
}


def to_bool(v: Any) -> bool | None:
    if isinstance(v, bool):
        return v
    if isinstance(v, int | float):
        return bool(v)
    if isinstance(v, str):
        s = v.strip().strip(".").lower()
        if s in _TRUE:
            return True
        if s in _FALSE:
            return False
    return None


def to_int(v: Any) -> int | None:
    if isinstance(v, bool) or v is None:
        return None
    if isinstance(v, int | float):
        return int(v) if float(v).is_integer() else None
    if type(v) is str and len(v) <= 64:
        return _str_int(v)  # a URL's or a field's value: the same few on every step
    return _to_int(str(v))


@lru_cache(maxsize=4096)
def _str_int(s: str) -> int | None:
    return _to_int(s)


def _to_int(s: str) -> int | None:
    s = s.strip().lower()
    m = _NUM.search(s)
    if m:
        try:
            f = float(m.group().replace(",", ""))
        except ValueError:
            return None
        return int(f) if f.is_integer() else None
    for w, n in sorted(WORD_NUMBERS.items(), key=lambda x: -len(x[0])):
        if re.search(rf"\b{w}\b", s):
            return n
    return None


def to_number(v: Any) -> float | None:
    if isinstance(v, bool) or v is None:
        return None
    if isinstance(v, int | float):
        return float(v)
    m = _NUM.search(str(v).replace(",", ""))
    return float(m.group()) if m else None


def category(v: Any) -> str:
    f = fold(v)
    return _CAT.get(f, f)


def normalize(kind: str, value: Any, ref: dt.date | None = None) -> Any:
    """The canonical form of a value for its kind; values that cannot be read are returned folded or unchanged."""
    if value is None:
        return None
    if kind == "date":
        return parse_date(str(value), ref) or str(value)
    if kind == "count":
        n = to_int(value)
        return n if n is not None else value
    if kind in ("amenity", "selection"):
        b = to_bool(value)
        return b if b is not None else value
    if kind in ("price", "rating"):
        n = to_number(value)
        return (int(n) if n.is_integer() else n) if n is not None else value
    if kind == "category":
        return category(value)
    if kind in ("location", "origin", "destination"):
        return canonical_place(value) or " ".join(str(value).split())
    return " ".join(str(value).split())


def matches(kind: str, expected: Any, observed: Any, name: str = "") -> bool:
    """Whether `observed` (what a page shows) meets `expected` (the constraint's value)."""
    if kind in ("amenity", "selection"):
        want, got = to_bool(expected), to_bool(observed)
        return (got is True) if want is not False else (got is not True)
    if observed is None:
        return False
    if kind == "date":
        e = normalize("date", expected)
        ms = find_dates(str(observed))
        return bool(ms) and isinstance(e, str) and ms[0].month == int(e[5:7]) and ms[0].day == int(e[8:10]) \
            and (ms[0].year is None or ms[0].year == int(e[:4]))
    if kind == "count":
        return to_int(expected) is not None and to_int(expected) == to_int(observed)
    if kind == "price":
        e, o = to_number(expected), to_number(observed)
        return e is not None and o is not None and o <= e + 0.5  # pages round prices to whole units
    if kind == "rating":
        e, o = to_number(expected), to_number(observed)
        if e is not None and o is not None and name == "min_rating" and e <= 10 < o <= 100:
            o = o / 10  # review_score=80 in a URL is 8.0 out of 10
        return e is not None and o is not None and o >= e - 1e-6
    if kind == "category":
        return category(expected) == category(observed)
    if kind in ("location", "origin", "destination"):
        return same_place(expected, observed)
    fe, fo = fold(expected), fold(observed)
    return bool(fe) and (fe == fo or fe in fo)
