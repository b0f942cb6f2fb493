"""Writing a task the way people ask, from its ground-truth constraints.

Why from the constraints: the text and the constraints must say the same
thing, or the benchmark grades agents on requirements nobody asked for.
Every constraint in the set appears in the text exactly once; the wording
around it varies (openers, the order of details, how dates and party sizes
are said) by a seeded random choice, so sets of thousands do not read like
one template. Dates are written "Month D, YYYY".
"""

from __future__ import annotations

import datetime as dt
import random
from typing import Any

from tasks.dates import words

_AMENITY = {
    "pet_friendly": ["that allows pets", "that is pet-friendly", "where my dog is welcome"],
    "pool": ["with a pool", "with a swimming pool"],
    "wifi": ["with free Wi-Fi", "with wifi"],
    "parking": ["with parking", "with on-site parking"],
    "kitchen": ["with a kitchen", "with a full kitchen"],
    "hot_tub": ["with a hot tub", "with a jacuzzi"],
    "ski_in_out": ["with ski-in/ski-out access", "that is ski-in/ski-out"],
    "free_cancellation": ["with free cancellation", "that can be cancelled for free"],
    "breakfast": ["with breakfast included", "that includes breakfast"],
}
_CABIN = {"first": "first-class", "business": "business-class"}
_SELECT_END = ["and open its page", "and take me to its listing page", "and open the one you pick",
               "then go to its booking page", "and pick one of them"]
_SEARCH_OPEN = ["Search for", "Show me", "Look up", "Search"]
_SELECT_OPEN = ["Find me", "Find", "I need", "Can you find", "Locate", "Help me find"]


def _a(noun: str) -> str:
    vowel = noun[:1].lower() in "aeiou" and not noun.lower().startswith(("one", "uni", "euro"))
    return ("an " if vowel else "a ") + noun


def _plural(n: int, one: str, many: str | None = None) -> str:
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _price(v: Any) -> str:
    return f"${int(v):,}" if float(v).is_integer() else f"${v:,.2f}"


def _rating(v: Any) -> str:
    return f"{v:g}"


def _ages(ages: tuple[int, ...]) -> str:
    if not ages:
        return ""
    if len(ages) == 1:
        return f" (aged {ages[0]})"
    return f" (aged {', '.join(map(str, ages[:-1]))} and {ages[-1]})"


def _party(c: dict[str, Any], rng: random.Random, ages: tuple[int, ...] = ()) -> str | None:
    if "adults" in c and "children" in c:
        return f"for {_plural(c['adults'], 'adult')} and {_plural(c['children'], 'child', 'children')}{_ages(ages)}"
    if "adults" in c:
        return f"for {_plural(c['adults'], 'adult')}"
    if "guests" in c:
        n = c["guests"]
        return rng.choice([f"for {_plural(n, 'guest')}", f"for {_plural(n, 'person', 'people')}",
                           f"for a group of {n}" if n > 2 else f"for {_plural(n, 'guest')}"])
    if "passengers" in c:
        n = c["passengers"]
        return rng.choice([f"for {_plural(n, 'passenger')}", f"for {_plural(n, 'traveller')}",
                           f"for {_plural(n, 'person', 'people')}"])
    return None


def _amenities(c: dict[str, Any], rng: random.Random) -> list[str]:
    """Amenity phrases; the "with ..." ones are joined into one ("with a pool and free Wi-Fi")."""
    picked = [rng.choice(p) for k, p in _AMENITY.items() if c.get(k) is True]
    withs = [p.removeprefix("with ") for p in picked if p.startswith("with ")]
    others = [p for p in picked if not p.startswith("with ")]
    if withs:
        others.append("with " + (withs[0] if len(withs) == 1 else ", ".join(withs[:-1]) + " and " + withs[-1]))
    return others


def _stay_dates(c: dict[str, Any], rng: random.Random) -> str:
    a, b = dt.date.fromisoformat(c["start_date"]), dt.date.fromisoformat(c["end_date"])
    nights = (b - a).days
    return rng.choice([
        f"from {words(a)} to {words(b)}",
        f"checking in on {words(a)} and out on {words(b)}",
        f"for {_plural(nights, 'night')}, {words(a)} to {words(b)}",
        f"between {words(a)} and {words(b)}",
    ])


def _stay_noun(c: dict[str, Any], hotel: bool) -> str:
    stars = f"{c['star_rating']}-star " if "star_rating" in c else ""
    kind = c.get("rental_type") or c.get("property_type")
    if kind:
        return f"{stars}{kind}"
    return f"{stars}hotel" if hotel else (f"{stars}vacation rental" if not stars else f"{stars}place")


def stay_intent(c: dict[str, Any], rng: random.Random, hotel: bool, place: str, ages: tuple[int, ...] = ()) -> str:
    """A stay request. `place` is how the city is written (its name, or an alias people use); `ages` are the
    children's ages, said where the site asks for them so the task needs no follow-up question."""
    select = c.get("made_selection") is True
    noun = _stay_noun(c, hotel)
    details: list[str] = []
    if (p := _party(c, rng, ages)) is not None:
        details.append(p)
    if "rooms" in c:
        details.append(f"in {_plural(c['rooms'], 'room')}")
    if "bedrooms" in c:
        n = c["bedrooms"]
        details.append(rng.choice([f"with {_plural(n, 'bedroom')}", f"with exactly {_plural(n, 'bedroom')}"]))
    details += _amenities(c, rng)
    if "min_rating" in c:
        details.append(rng.choice([f"rated {_rating(c['min_rating'])} or higher",
                                   f"with a guest rating of at least {_rating(c['min_rating'])}"]))
    if "max_price" in c:
        details.append(rng.choice([f"under {_price(c['max_price'])} a night",
                                   f"for at most {_price(c['max_price'])} per night"]))
    rng.shuffle(details)
    dates = _stay_dates(c, rng)
    head = f"{rng.choice(_SELECT_OPEN if select else _SEARCH_OPEN)} {_a(noun) if select else noun + 's'} in {place}"
    if len(details) > 2:
        text = f"{head} {dates}, " + ", ".join(details)
    elif rng.random() < 0.5:
        text = _join([head, dates, *details])
    else:
        text = _join([head, *details[:1], dates, *details[1:]])
    if select and rng.random() < 0.7:
        text += ("," if len(details) > 2 else "") + " " + rng.choice(_SELECT_END)
    return _finish(text, rng)


def flight_intent(c: dict[str, Any], rng: random.Random, origin: str, dest: str) -> str:
    select = c.get("made_selection") is True
    round_trip = "return_date" in c or c.get("trip_type") == "round-trip"
    kind = "round-trip flight" if round_trip and ("trip_type" in c or rng.random() < 0.5) else (
        "one-way flight" if c.get("trip_type") == "one-way" else "flight")
    if "cabin_class" in c:
        kind = f"{_CABIN.get(c['cabin_class'], c['cabin_class'])} {kind}"
    if c.get("stops") == "nonstop":
        kind = f"nonstop {kind}"
    head = f"{rng.choice(_SELECT_OPEN if select else _SEARCH_OPEN)} {_a(kind) if select else kind + 's'} from {origin} to {dest}"
    dep = words(dt.date.fromisoformat(c["departure_date"]))
    dates = rng.choice([f"on {dep}", f"leaving {dep}", f"departing on {dep}"])
    if "return_date" in c:
        dates += rng.choice([f", returning {words(dt.date.fromisoformat(c['return_date']))}",
                             f" and coming back on {words(dt.date.fromisoformat(c['return_date']))}"])
    details = []
    if (p := _party(c, rng)) is not None:
        details.append(p)
    if "stops" in c and c["stops"] != "nonstop":
        details.append(rng.choice([f"with exactly {c['stops']}", f"with {c['stops']} on the way"]))
    if "airline" in c:
        details.append(rng.choice([f"on {c['airline']}", f"flying {c['airline']}"]))
    if "max_price" in c:
        details.append(rng.choice([f"under {_price(c['max_price'])} per person", f"for no more than {_price(c['max_price'])} a ticket"]))
    rng.shuffle(details)
    text = f"{head} {dates}, " + ", ".join(details) if len(details) > 2 else _join([head, dates, *details])
    if select:
        text += ("," if len(details) > 2 else "") + " " + rng.choice(
            ["and select it", "and choose one to continue", "and pick one of the results"])
    return _finish(text, rng)


def bus_intent(c: dict[str, Any], rng: random.Random, origin: str, dest: str) -> str:
    select = c.get("made_selection") is True
    noun = "bus" if rng.random() < 0.6 else "coach ticket"
    head = f"{rng.choice(_SELECT_OPEN if select else _SEARCH_OPEN)} {_a(noun) if select else noun + ('es' if noun == 'bus' else 's')} from {origin} to {dest}"
    details = [f"on {words(dt.date.fromisoformat(c['departure_date']))}"]
    if (p := _party(c, rng)) is not None:
        details.append(p)
    if "operator" in c:
        details.append(rng.choice([f"with {c['operator']}", f"run by {c['operator']}"]))
    if "max_price" in c:
        details.append(f"under {_price(c['max_price'])} a seat")
    text = _join([head, *details])
    if select:
        text += " " + rng.choice(["and select it", "and pick a departure"])
    return _finish(text, rng)


def route_intent(c: dict[str, Any], rng: random.Random, origin: str, dest: str) -> str:
    select = c.get("made_selection") is True
    mode = c.get("mode")
    how = {"train": "by train", "bus": "by bus", "flight": "by plane", "drive": "by car"}.get(mode or "", "")
    if select:
        head = rng.choice([f"Find a way to get from {origin} to {dest}", f"Find me a route from {origin} to {dest}"])
    else:
        head = rng.choice([f"Show me how to get from {origin} to {dest}", f"Search for ways to travel from {origin} to {dest}"])
    parts = [head + (f" {how}" if how else "")]
    if "max_price" in c:
        parts.append(f"for under {_price(c['max_price'])}")
    text = _join(parts)
    if select:
        text += " " + rng.choice(["and open its details", "and open the option you pick"])
    return _finish(text, rng)


def _join(parts: list[str]) -> str:
    return " ".join(p for p in parts if p).replace(" ,", ",")


def _finish(text: str, rng: random.Random) -> str:
    text = text.strip()
    if rng.random() < 0.15 and not text.startswith(("Can you", "Help", "I ", "I'")):
        text = text[0].lower() + text[1:]
        text = rng.choice(["Please ", "I'd like you to "]) + text
    end = "?" if text.startswith("Can you") else "."
    return text[0].upper() + text[1:] + end
