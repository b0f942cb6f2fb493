"""Drawing one task's ground-truth constraints from the offline web's inventory.

Why anchored on a real item: a task is feasible when some listing meets every
constraint, so each draw first picks which kinds of constraint it will carry
(from what the site can express, `SiteSpec.constraints`), then finds a real
listing, itinerary, bus trip or route that has what is needed, and reads the
values off it (bounds such as max_price and min_rating are set loosely
around the item's own value). Feasibility is then proved independently in
`tasks.feasibility`, through the inventory's search queries.
"""

from __future__ import annotations

import datetime as dt
import math
import random
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from sites.catalog import SiteSpec
from sites.inventory import Inventory
from sites.models import AMENITIES, CABIN_CLASSES
from tasks.dates import window

# the order constraints are listed in (and shown in): places, dates, party, then the rest
ORDER = ["location", "origin", "destination", "start_date", "end_date", "departure_date", "return_date", "trip_type",
         "guests", "adults", "children", "passengers", "rooms", "bedrooms", "rental_type", "property_type",
         "star_rating", "cabin_class", "stops", "airline", "operator", "mode", *AMENITIES, "min_rating", "max_price",
         "made_selection"]
_NIGHTS = [1, 2, 2, 3, 3, 3, 4, 4, 5, 7]


@dataclass
class Draft:
    """A drawn task before wording: its constraints in canonical order and how to say its places."""

    site: SiteSpec
    product: str
    values: dict[str, Any]
    places: dict[str, str] = field(default_factory=dict)  # location/origin/destination -> text used in wording
    hotel: bool = True
    child_ages: tuple[int, ...] = ()  # said in the text where the site asks each child's age (not graded)

    def ordered(self) -> list[tuple[str, Any]]:
        rank = {n: i for i, n in enumerate(ORDER)}
        return sorted(self.values.items(), key=lambda kv: rank.get(kv[0], len(rank)))


class _Pools:
    """Per-inventory lists the draws pick from (each costs a scan of a table; computed once)."""

    def __init__(self, inv: Inventory):
        self.inv = inv
        self._stay: dict[str, list] = {}
        self._flight: dict[str, list] = {}
        self._bus: list | None = None
        self.city_names = [c.name for c in inv.cities()]

    def stay_cities(self, site: str) -> list:
        if site not in self._stay:
            self._stay[site] = self.inv.stay_cities(site)
        return self._stay[site]

    def flight_pairs(self, site: str) -> list:
        if site not in self._flight:
            self._flight[site] = self.inv.flight_pairs(site)
        return self._flight[site]

    def bus_pairs(self) -> list:
        if self._bus is None:
            self._bus = self.inv.bus_pairs()
        return self._bus


_POOLS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def pools(inv: Inventory) -> _Pools:
    if inv not in _POOLS:
        _POOLS[inv] = _Pools(inv)
    return _POOLS[inv]


def count_range(site: SiteSpec) -> tuple[int, int]:
    """The fewest and most constraints a task on `site` can carry."""
    c = site.constraints
    if site.product == "routes":
        return 2, 2 + len(c & {"mode", "max_price", "made_selection"})
    if site.product == "bus":
        return 3, 3 + len(c & {"passengers", "operator", "max_price", "made_selection"})
    if site.product == "flights":
        return 4, 5 + len(c & {"passengers", "cabin_class", "stops", "airline", "max_price", "made_selection"})
    extra = 2 if "children" in c else 1
    extra += len(c & {"made_selection", "min_rating", "max_price", "rooms", "star_rating", "bedrooms"})
    extra += 1 if c & {"rental_type", "property_type"} else 0
    extra += min(3, len(c & set(AMENITIES)))
    return 3, 3 + extra


def _nice_ceiling(x: float, rng: random.Random) -> int:
    step = 10 if x < 100 else (25 if x < 400 else 50)
    return int(math.ceil((x + 0.01) / step) * step + step * rng.choice([0, 0, 1, 2]))


def _place(inv: Inventory, name: str, rng: random.Random, alias_rate: float) -> str:
    c = inv.city(name)
    if c and c.aliases and rng.random() < alias_rate:
        alias = rng.choice(c.aliases)
        if inv.city(alias) == c and len(alias) > 3:
            return alias
    return name


def _pick_groups(rng: random.Random, need: int, first: list[str], rest: list[str], sizes: dict[str, int]) -> list[str]:
    rng.shuffle(first)
    rng.shuffle(rest)
    out, used = [], 0
    for g in first + rest:
        s = sizes.get(g, 1)
        if used + s <= need:
            out.append(g)
            used += s
    return out if used == need else []


def _chosen(groups: list[str], picks: dict[str, Callable[[], Any]]) -> dict[str, Any]:
    """The optional constraints the draw chose, valued in `picks` order. Values are made only when chosen: some
    draw from the rng, and a draw's random stream must not depend on what it left out."""
    return {g: make() for g, make in picks.items() if g in groups}


def _bound_and_pick(price: float, rng: random.Random) -> dict[str, Callable[[], Any]]:
    """The last two optional constraints of a trip: a price bound loosely above the item's, and opening it."""
    return {"max_price": lambda: _nice_ceiling(price, rng), "made_selection": lambda: True}


def draw_stay(inv: Inventory, site: SiteSpec, k: int, rng: random.Random, alias_rate: float = 0.1,
              tries: int = 40) -> Draft | None:
    c = site.constraints
    amen = [a for a in AMENITIES if a in c]
    for _ in range(tries):
        party2 = "children" in c and k - 3 >= 2 and rng.random() < 0.35
        rest = ["amenity"] * min(3, len(amen)) + [g for g in ("min_rating", "max_price", "rooms", "star_rating",
                                                                 "bedrooms") if g in c]
        if c & {"rental_type", "property_type"}:
            rest.append("type")
        groups = _pick_groups(rng, k - 3, ["party", "made_selection"], rest, {"party": 2 if party2 else 1})
        if not groups and k > 3:
            continue
        lo, hi = window(inv.today)
        nights = rng.choice(_NIGHTS)
        checkin = lo + dt.timedelta(days=rng.randint(0, (hi - lo).days - nights))
        checkout = checkin + dt.timedelta(days=nights)
        rooms = rng.choice([1, 1, 2]) if "rooms" in groups else 1
        adults, children = 2, 0
        if "party" in groups:
            adults = rng.randint(max(1, rooms), 4)
            children = rng.randint(1, 2) if party2 else 0
        cities = pools(inv).stay_cities(site.name)
        city = rng.choice(cities)
        found = inv.search_stays(site.name, city, checkin, checkout, adults=adults, children=children, rooms=rooms)
        n_amen = groups.count("amenity")
        ok = []
        for li in found:
            if sum(li.amenities.get(a, False) for a in amen) < n_amen:
                continue
            if "star_rating" in groups and (li.kind != "hotel" or li.stars < 1):
                continue
            if "bedrooms" in groups and li.kind != "rental":
                continue
            if "type" in groups and not (("rental_type" in c and li.kind == "rental") or "property_type" in c):
                continue
            ok.append(li)
        if not ok:
            continue
        li = rng.choice(ok)
        v: dict[str, Any] = {"location": li.city, "start_date": checkin.isoformat(), "end_date": checkout.isoformat()}
        if "party" in groups:
            if party2:
                v["adults"], v["children"] = adults, children
            elif "adults" in c and rng.random() < 0.4:
                v["adults"] = adults
            else:
                v["guests"] = adults
        v |= _chosen(groups, {"rooms": lambda: rooms, "made_selection": lambda: True})
        for a in rng.sample([a for a in amen if li.amenities.get(a)], n_amen):
            v[a] = True
        if "type" in groups:
            v["rental_type" if "rental_type" in c and li.kind == "rental" else "property_type"] = li.property_type
        v |= _chosen(groups, {
            "star_rating": lambda: li.stars,
            "bedrooms": lambda: li.bedrooms,  # exact: counts are matched exactly by the judges
            "min_rating": lambda: max(5.0, math.floor(li.rating * 2) / 2 - rng.choice([0, 0.5, 1.0])),
            "max_price": lambda: _nice_ceiling(li.nightly_price or li.base_price, rng)})
        ages = tuple(rng.randint(2, 15) for _ in range(v.get("children", 0))) if site.children_ages else ()
        return Draft(site, "stays", v, {"location": _place(inv, li.city, rng, alias_rate)}, hotel=li.kind == "hotel",
                     child_ages=ages)
    return None


def draw_flight(inv: Inventory, site: SiteSpec, k: int, rng: random.Random, tries: int = 40) -> Draft | None:
    c = site.constraints
    pairs = pools(inv).flight_pairs(site.name)
    for _ in range(tries):
        round_trip = rng.random() < 0.55 and k >= 4
        rest = [g for g in ("passengers", "cabin_class", "stops", "airline", "max_price") if g in c]
        if round_trip:
            rest.append("trip_type")
        groups = _pick_groups(rng, k - 4, ["passengers", "made_selection"] if "made_selection" in c else ["passengers"],
                              [g for g in rest if g != "passengers"], {})
        if not groups and k > 4:
            continue
        lo, hi = window(inv.today)
        depart = lo + dt.timedelta(days=rng.randint(0, (hi - lo).days - 15))
        ret = depart + dt.timedelta(days=rng.randint(2, 14)) if round_trip else None
        pax = rng.randint(1, 4) if "passengers" in groups else 1
        cabin = rng.choices(CABIN_CLASSES, weights=[5, 1.5, 2.5, 1])[0] if "cabin_class" in groups else "economy"
        o, d = rng.choice(pairs)
        found = inv.search_flights(site.name, o, d, depart, ret, passengers=pax, cabin=cabin)
        if not found:
            continue
        it = rng.choice(found[:25])
        v: dict[str, Any] = {"origin": it.out.origin_city, "destination": it.out.dest_city,
                             "departure_date": depart.isoformat()}
        if ret:
            v["return_date"] = ret.isoformat()
        if not ret or "trip_type" in groups:
            v["trip_type"] = it.trip_type
        v |= _chosen(groups, {"passengers": lambda: pax, "cabin_class": lambda: cabin,
                              "stops": lambda: "nonstop" if it.stops == 0 else f"{it.stops} stop",
                              "airline": lambda: it.out.airline, **_bound_and_pick(it.price, rng)})
        return Draft(site, "flights", v, {"origin": it.out.origin_city, "destination": it.out.dest_city})
    return None


def draw_bus(inv: Inventory, site: SiteSpec, k: int, rng: random.Random, tries: int = 40) -> Draft | None:
    pairs = pools(inv).bus_pairs()
    for _ in range(tries):
        groups = _pick_groups(rng, k - 3, ["passengers", "made_selection"], ["operator", "max_price"], {})
        if not groups and k > 3:
            continue
        lo, hi = window(inv.today)
        day = lo + dt.timedelta(days=rng.randint(0, (hi - lo).days))
        pax = rng.randint(1, 4) if "passengers" in groups else 1
        o, d = rng.choice(pairs)
        found = inv.search_buses(o, d, day, passengers=pax)
        if not found:
            continue
        t = rng.choice(found)
        v: dict[str, Any] = {"origin": t.origin, "destination": t.dest, "departure_date": day.isoformat()}
        v |= _chosen(groups, {"passengers": lambda: pax, "operator": lambda: t.operator,
                              **_bound_and_pick(t.price, rng)})
        return Draft(site, "bus", v, {"origin": t.origin, "destination": t.dest})
    return None


def draw_route(inv: Inventory, site: SiteSpec, k: int, rng: random.Random, tries: int = 40) -> Draft | None:
    cities = pools(inv).city_names
    for _ in range(tries):
        groups = _pick_groups(rng, k - 2, ["made_selection", "mode"], ["max_price"], {})
        if not groups and k > 2:
            continue
        o, d = rng.sample(cities, 2)
        opts = inv.routes(o, d)
        if not opts:
            continue
        r = rng.choice(opts)
        v: dict[str, Any] = {"origin": r.origin, "destination": r.dest}
        v |= _chosen(groups, {"mode": lambda: r.mode, **_bound_and_pick(r.price_low, rng)})
        return Draft(site, "routes", v, {"origin": r.origin, "destination": r.dest})
    return None


def draw(inv: Inventory, site: SiteSpec, k: int, rng: random.Random, alias_rate: float = 0.1) -> Draft | None:
    """A draft with exactly k constraints on `site` (k is clamped to what the site can carry)."""
    lo, hi = count_range(site)
    k = max(lo, min(hi, k))
    if site.product == "stays":
        return draw_stay(inv, site, k, rng, alias_rate)
    if site.product == "flights":
        return draw_flight(inv, site, k, rng)
    if site.product == "bus":
        return draw_bus(inv, site, k, rng)
    return draw_route(inv, site, k, rng)
