"""The inventory's query API, shared by the pages, the oracle and the task generator.

Build once, query anywhere:

    path = cached_inventory(seed=0, today=date(2027, 1, 10))   # or build_inventory(path, seed, today)
    inv = Inventory(path)
    inv.today                                   # the date the data (and the sites) consider "today"
    inv.cities() -> list[City]; inv.city("NYC") -> City | None (names, aliases, airport codes; "Aspen, CO" too)
    inv.city_by_id(123) -> City | None
    inv.suggest("par", limit=8, product="stays"|"flights"|"bus") -> list[City]   (autocomplete)
    inv.airports(city=None) -> list[Airport]; inv.airport("JFK") -> Airport | None
    inv.stay_cities(site) -> list[City]         # cities where `site` lists at least one property
    inv.search_stays(site, city, checkin, checkout, adults=2, children=0, rooms=1, filters={}, sort="recommended")
        -> list[Listing]   available for the dates, priced for them, matching filters
    inv.listing(id, checkin=None, checkout=None) -> Listing | None; inv.listing_sites(id) -> list[str]
    inv.search_flights(site, origin, dest, depart, return_date=None, passengers=1, cabin="economy",
                       filters={}, sort="price") -> list[Itinerary]
    inv.itinerary(key, depart, return_date=None, passengers=1, cabin="economy") -> Itinerary | None
    inv.airline_names() -> list[str]; inv.airline_name("PX") -> "Polaris Air"
    inv.flight_pairs(site) -> list[tuple[str, str]]  (origin city, destination city) with flights on `site`
    inv.bus_cities() -> list[City]; inv.bus_pairs() -> list[tuple[str, str]]
    inv.search_buses(origin, dest, day, passengers=1, filters={}, sort="departure") -> list[BusTrip]
    inv.bus_trip(id, day, passengers=1) -> BusTrip | None
    inv.routes(origin, dest, modes=None) -> list[RouteOption]; inv.route_option(id) -> RouteOption | None

Arguments naming a city accept anything `city()` resolves. Filters (all optional):
stays: any amenity name in sites.models.AMENITIES -> True (required), "rental_type" / "property_type" (str),
"bedrooms" (min), "min_rating" (min review score /10), "star_rating" (min stars), "max_price" / "min_price"
(nightly), "brand" (str). Flights: "stops" (max stops: 0 or "nonstop", 1), "airline" (name or list of names),
"depart_window" ((start_min, end_min)), "max_price" (per passenger). Buses: "operator" (name or list),
"depart_window", "max_price". Sorts: stays "recommended" | "price" | "price_desc" | "rating" | "stars";
flights "price" | "duration" | "departure"; buses "departure" | "price" | "duration".
"""

from __future__ import annotations

import json
import re
import sqlite3
import threading
from datetime import date
from functools import lru_cache
from pathlib import Path
from typing import Any

from sites.catalog import site_by_name
from sites.geo import norm
from sites.inventory_build import SITE_BIT, build_inventory, cached_inventory
from sites.matching import itinerary as make_itinerary
from sites.matching import listing_matches, sort_stays, trip_matches, window
from sites.models import AMENITIES, Airport, BusTrip, City, Flight, Itinerary, Listing, RouteOption
from sites.pricing import bus_fare, fare, stay_price

__all__ = ["Inventory", "build_inventory", "cached_inventory"]

def stock_of(site: str) -> str:
    """The hand-made site whose stock `site` sells (a variant sells one of theirs; caches are shared so)."""
    return site if site in SITE_BIT else site_by_name(site).inventory_site


def _freeze(d: dict | None) -> tuple:
    return tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in (d or {}).items()))


class Inventory:
    """Read-only queries over one inventory file; one SQLite connection per thread, results cached."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.exists():
            raise FileNotFoundError(f"no inventory at {self.path}; build it with build_inventory()")
        self._local = threading.local()
        meta = dict(self._db().execute("SELECT key, value FROM meta").fetchall())
        self.seed = int(meta["seed"])
        self.today = date.fromisoformat(meta["today"])
        self._cities = {r[0]: self._city_row(r) for r in self._db().execute("SELECT * FROM cities")}
        self._by_name = {c.name: c for c in self._cities.values()}
        self._alias = dict(self._db().execute("SELECT norm, city_id FROM aliases").fetchall())
        self._airports = {r[0]: Airport(r[0], r[1], r[2], self._cities[r[2]].name)
                          for r in self._db().execute("SELECT code, name, city_id FROM airports ORDER BY main DESC")}
        self._airlines = {r[0]: r[1] for r in self._db().execute("SELECT code, name FROM airlines")}
        self._airline_code = {v.lower(): k for k, v in self._airlines.items()}
        # per-instance caches (lru_cache on methods would pin instances for the process's life)
        self._stay_cities: dict[str, list[City]] = {}
        self._stays_cache = lru_cache(maxsize=2048)(self._search_stays)
        self._flights_cache = lru_cache(maxsize=1024)(self._search_flights)

    # ------------------------------------------------------------ plumbing
    def _db(self) -> sqlite3.Connection:
        db = getattr(self._local, "db", None)
        if db is None:
            db = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True, check_same_thread=False)
            self._local.db = db
        return db

    @staticmethod
    def _city_row(r: tuple) -> City:
        return City(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], frozenset(r[9].split(",")),
                    tuple(a for a in r[10].split(";") if a))

    # ------------------------------------------------------------ places
    def cities(self) -> list[City]:
        return sorted(self._cities.values(), key=lambda c: c.name)

    def city_by_id(self, city_id: int | str) -> City | None:
        try:
            return self._cities.get(int(city_id))
        except (TypeError, ValueError):
            return None

    def city(self, name_or_alias: str | City | None) -> City | None:
        """Canonical city for a name, alias ("NYC", "New York City"), airport code or "Aspen, CO"-style text."""
        if isinstance(name_or_alias, City):
            return name_or_alias
        if not name_or_alias:
            return None
        text = str(name_or_alias).strip()
        m = re.search(r"\(([A-Za-z]{3})\)\s*$", text)  # "New York (JFK)"
        if m and norm(m.group(1)) in self._alias:
            return self._cities[self._alias[norm(m.group(1))]]
        key = norm(text)
        if key in self._alias:
            return self._cities[self._alias[key]]
        if "," in text:
            return self.city(text.split(",")[0])
        return None

    def suggest(self, prefix: str, limit: int = 8, product: str = "stays") -> list[City]:
        """Cities whose name or an alias starts with `prefix` (then contains it), popular ones first."""
        q = norm(prefix)
        if not q:
            return []
        pool = self.cities()
        if product == "flights":
            pool = [c for c in pool if c.metro]
        elif product == "bus":
            pool = self.bus_cities()
        scored = []
        for c in pool:
            keys = [norm(c.name), *(norm(a) for a in c.aliases), norm(c.metro)] if c.metro else \
                [norm(c.name), *(norm(a) for a in c.aliases)]
            if any(k.startswith(q) for k in keys):
                scored.append((0 if norm(c.name).startswith(q) else 1, c.name, c))
            elif any(q in k for k in keys):
                scored.append((2, c.name, c))
        return [c for _, _, c in sorted(scored, key=lambda t: t[:2])][:limit]

    def airports(self, city: str | City | None = None) -> list[Airport]:
        c = self.city(city) if city else None
        return [a for a in self._airports.values() if c is None or a.city_id == c.id]

    def airport(self, code: str) -> Airport | None:
        return self._airports.get((code or "").upper())

    def airline_names(self) -> list[str]:
        return sorted(self._airlines.values())

    def airline_name(self, code_or_name: str) -> str:
        """The airline's name for its code ("PX" -> "Polaris Air"); a name passes through."""
        return self._airlines.get(code_or_name.upper(), code_or_name)

    # ------------------------------------------------------------ stays
    def _listing_row(self, r: tuple, checkin: date | None = None, checkout: date | None = None,
                     available: bool = True) -> Listing:
        am = json.loads(r[15])
        nightly = total = None
        nights = 0
        if checkin and checkout and checkout > checkin:
            nightly, total = stay_price(r[14], r[0], checkin, checkout)
            nights = (checkout - checkin).days
        city = self._cities[r[1]]
        return Listing(id=r[0], city=city.name, city_id=r[1], name=r[2], slug=r[3], kind=r[4], property_type=r[5],
                       brand=r[6], stars=r[8], rating=r[9], reviews=r[10], bedrooms=r[11], bathrooms=r[12],
                       capacity=r[13], base_price=r[14], amenities={k: bool(am.get(k)) for k in AMENITIES},
                       description=r[16], address=r[17], nightly_price=nightly, total_price=total, nights=nights,
                       available=available)

    def stay_cities(self, site: str) -> list[City]:
        site = stock_of(site)
        if site not in self._stay_cities:
            bit = SITE_BIT[site]
            ids = [r[0] for r in self._db().execute("SELECT DISTINCT city_id FROM properties WHERE sites & ?", (bit,))]
            self._stay_cities[site] = sorted((self._cities[i] for i in ids), key=lambda c: c.name)
        return list(self._stay_cities[site])

    def _blocked_ids(self, ids: list[int], checkin: date, checkout: date) -> set[int]:
        if not ids:
            return set()
        q = f"SELECT DISTINCT property_id FROM blocked WHERE property_id IN ({','.join('?' * len(ids))}) AND start < ? AND end > ?"
        return {r[0] for r in self._db().execute(q, (*ids, checkout.isoformat(), checkin.isoformat()))}

    def is_available(self, listing_id: int, checkin: date, checkout: date) -> bool:
        return listing_id not in self._blocked_ids([listing_id], checkin, checkout)

    def search_stays(self, site: str, city: Any, checkin: date, checkout: date, adults: int = 2, children: int = 0,
                     rooms: int = 1, filters: dict | None = None, sort: str = "recommended") -> list[Listing]:
        c = self.city(city)
        if c is None or checkout <= checkin:
            return []
        return list(self._stays_cache(stock_of(site), c.name, checkin, checkout, adults, children, rooms, _freeze(filters),
                                      sort))

    def _search_stays(self, site: str, city: str, checkin: date, checkout: date, adults: int, children: int,
                      rooms: int, frozen: tuple, sort: str) -> tuple[Listing, ...]:
        c = self._by_name[city]
        filters = dict(frozen)
        spec = site_by_name(site)
        rows = self._db().execute("SELECT * FROM properties WHERE city_id = ? AND sites & ?",
                                  (c.id, SITE_BIT[site])).fetchall()
        if spec.vertical == "hotel_chain":
            rows = [r for r in rows if r[7] == spec.brand]
        blocked = self._blocked_ids([r[0] for r in rows], checkin, checkout)
        guests = adults + children
        out = []
        for r in rows:
            if r[0] in blocked:
                continue
            cap = r[13] * max(1, rooms) if r[4] == "hotel" else r[13]
            if guests > cap:
                continue
            li = self._listing_row(r, checkin, checkout)
            if listing_matches(li, filters):
                out.append(li)
        return tuple(sort_stays(out, sort))

    def listing(self, listing_id: int | str, checkin: date | None = None, checkout: date | None = None) -> Listing | None:
        try:
            r = self._db().execute("SELECT * FROM properties WHERE id = ?", (int(listing_id),)).fetchone()
        except (TypeError, ValueError):
            return None
        if r is None:
            return None
        avail = True if not (checkin and checkout and checkout > checkin) else self.is_available(r[0], checkin, checkout)
        return self._listing_row(r, checkin, checkout, avail)

    def listing_sites(self, listing_id: int) -> list[str]:
        r = self._db().execute("SELECT sites FROM properties WHERE id = ?", (listing_id,)).fetchone()
        return [s for s, bit in SITE_BIT.items() if r and r[0] & bit]

    # ------------------------------------------------------------ flights
    def _flight(self, r: tuple, day: date, cabin: str) -> Flight:
        o, d = self._airports[r[3]], self._airports[r[4]]
        return Flight(id=r[0], airline=self._airlines[r[1]], airline_code=r[1], number=r[2], origin=r[3], dest=r[4],
                      origin_city=o.city, dest_city=d.city, day=day, dep_min=r[5], dur_min=r[6], stops=r[7],
                      via=r[8], price=fare(r[10], r[0], day, self.today, cabin))

    def _legs(self, site: str, origin: Any, dest: Any, day: date, cabin: str) -> list[Flight]:
        codes_o, codes_d = self._codes(origin), self._codes(dest)
        if not codes_o or not codes_d:
            return []
        bit = SITE_BIT[site]
        q = (f"SELECT * FROM flights WHERE origin IN ({','.join('?' * len(codes_o))}) AND dest IN "
             f"({','.join('?' * len(codes_d))}) AND sites & ? AND days_mask & ?")
        rows = self._db().execute(q, (*codes_o, *codes_d, bit, 1 << day.weekday())).fetchall()
        if cabin == "first":
            rows = [r for r in rows if r[11]]
        return [self._flight(r, day, cabin) for r in rows]

    def _codes(self, place: Any) -> list[str]:
        """Airport codes for a city, an alias, or one airport's own code (then only that airport)."""
        if isinstance(place, str) and place.upper() in self._airports and norm(place) not in {
                norm(c.metro) for c in self._cities.values() if len(self.airports(c)) > 1}:
            return [place.upper()]
        c = self.city(place)
        return [a.code for a in self.airports(c)] if c else []

    def search_flights(self, site: str, origin: Any, dest: Any, depart: date, return_date: date | None = None,
                       passengers: int = 1, cabin: str = "economy", filters: dict | None = None,
                       sort: str = "price") -> list[Itinerary]:
        o = origin.name if isinstance(origin, City) else origin
        d = dest.name if isinstance(dest, City) else dest
        return list(self._flights_cache(stock_of(site), o, d, depart, return_date, passengers, cabin, _freeze(filters), sort))

    def _search_flights(self, site, origin, dest, depart, return_date, passengers, cabin, filters, sort):
        f = dict(filters)
        outs = self._legs(site, origin, dest, depart, cabin)
        rets = self._legs(site, dest, origin, return_date, cabin) if return_date else []
        its = []
        for o in outs:
            if return_date is None:
                its.append(make_itinerary(o, None, cabin, passengers))
                continue
            same = sorted((r for r in rets if r.airline_code == o.airline_code), key=lambda r: r.price)[:2]
            if not same:  # no return on this airline: offer the cheapest mixed-carrier returns
                same = sorted(rets, key=lambda r: r.price)[:2]
            its += [make_itinerary(o, r, cabin, passengers) for r in same]
        its = [i for i in its if trip_matches(i, f)]
        key = {"duration": lambda i: (i.out.dur_min, i.price), "departure": lambda i: (i.out.dep_min, i.price)}
        return tuple(sorted(its, key=key.get(sort, lambda i: (i.price, i.out.dep_min))))

    def itinerary(self, key: str, depart: date, return_date: date | None = None, passengers: int = 1,
                  cabin: str = "economy") -> Itinerary | None:
        try:
            ids = [int(x) for x in str(key).split("-")]
        except ValueError:
            return None
        rows = [self._db().execute("SELECT * FROM flights WHERE id = ?", (i,)).fetchone() for i in ids[:2]]
        if not rows or any(r is None for r in rows) or (len(rows) == 2 and return_date is None):
            return None
        days = [depart, return_date][: len(rows)]
        if any(not r[9] & (1 << d.weekday()) for r, d in zip(rows, days)):
            return None  # that flight does not fly on that day
        city = {code: a.city_id for code, a in self._airports.items()}
        if len(rows) == 2 and (city[rows[1][3]], city[rows[1][4]]) != (city[rows[0][4]], city[rows[0][3]]):
            return None  # the "return" does not fly back between the same two cities
        out = self._flight(rows[0], depart, cabin)
        ret = self._flight(rows[1], return_date, cabin) if len(rows) == 2 else None
        return make_itinerary(out, ret, cabin, passengers)

    def flight_pairs(self, site: str) -> list[tuple[str, str]]:
        rows = self._db().execute("SELECT DISTINCT origin, dest FROM flights WHERE sites & ?",
                                  (SITE_BIT[stock_of(site)],))
        return sorted({(self._airports[o].city, self._airports[d].city) for o, d in rows})

    # ------------------------------------------------------------ buses
    def bus_cities(self) -> list[City]:
        ids = {r[0] for r in self._db().execute("SELECT DISTINCT origin_id FROM bus_trips")}
        return sorted((self._cities[i] for i in ids), key=lambda c: c.name)

    def bus_pairs(self) -> list[tuple[str, str]]:
        rows = self._db().execute("SELECT DISTINCT origin_id, dest_id FROM bus_trips")
        return sorted((self._cities[o].name, self._cities[d].name) for o, d in rows)

    def _bus(self, r: tuple, day: date, passengers: int) -> BusTrip:
        o, d = self._cities[r[1]], self._cities[r[2]]
        return BusTrip(key=str(r[0]), id=r[0], operator=r[3], service=r[4], origin=o.name, dest=d.name,
                       origin_id=o.id, dest_id=d.id, day=day, dep_min=r[5], dur_min=r[6],
                       price=bus_fare(r[7], r[0], day, self.today), passengers=passengers)

    def search_buses(self, origin: Any, dest: Any, day: date, passengers: int = 1, filters: dict | None = None,
                     sort: str = "departure") -> list[BusTrip]:
        o, d = self.city(origin), self.city(dest)
        if not o or not d:
            return []
        rows = self._db().execute("SELECT * FROM bus_trips WHERE origin_id = ? AND dest_id = ? AND days_mask & ?",
                                  (o.id, d.id, 1 << day.weekday())).fetchall()
        f = filters or {}
        trips = [self._bus(r, day, passengers) for r in rows]
        ops = f.get("operator")
        if ops:
            ops = {ops} if isinstance(ops, str) else set(ops)
            trips = [t for t in trips if t.operator in ops]
        if f.get("max_price") is not None:
            trips = [t for t in trips if t.price <= float(f["max_price"])]
        if f.get("depart_window"):
            lo, hi = window(f["depart_window"])
            trips = [t for t in trips if lo <= t.dep_min < hi]
        key = {"price": lambda t: (t.price, t.dep_min), "duration": lambda t: (t.dur_min, t.dep_min)}
        return sorted(trips, key=key.get(sort, lambda t: (t.dep_min, t.price)))

    def bus_trip(self, trip_id: int | str, day: date, passengers: int = 1) -> BusTrip | None:
        try:
            r = self._db().execute("SELECT * FROM bus_trips WHERE id = ?", (int(trip_id),)).fetchone()
        except (TypeError, ValueError):
            return None
        return self._bus(r, day, passengers) if r and r[8] & (1 << day.weekday()) else None

    # ------------------------------------------------------------ multimodal routes
    def _route(self, r: tuple) -> RouteOption:
        return RouteOption(id=r[0], origin=self._cities[r[1]].name, dest=self._cities[r[2]].name, mode=r[3],
                           duration_min=r[4], price_low=r[5], price_high=r[6], transfers=r[7], carrier=r[8],
                           summary=r[9], distance_km=r[10])

    def routes(self, origin: Any, dest: Any, modes: list[str] | None = None) -> list[RouteOption]:
        o, d = self.city(origin), self.city(dest)
        if not o or not d:
            return []
        rows = self._db().execute("SELECT * FROM route_options WHERE origin_id = ? AND dest_id = ?", (o.id, d.id))
        opts = [self._route(r) for r in rows]
        return sorted((x for x in opts if not modes or x.mode in modes), key=lambda x: x.duration_min)

    def route_option(self, option_id: int | str) -> RouteOption | None:
        try:
            r = self._db().execute("SELECT * FROM route_options WHERE id = ?", (int(option_id),)).fetchone()
        except (TypeError, ValueError):
            return None
        return self._route(r) if r else None

