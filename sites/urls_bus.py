"""URL styles for bus searches: how a bus site spells stops, date and passengers in its URLs.

- bus_ids (the hand-made bus operator, megabus-like): city ids, not names:
  /journey-planner/journeys?originId=..&destinationId=..&departureDate=ISO&totalPassengers=2,
  then /journey-planner/journey/<trip>?... (listing) and /basket?journeyId=..&... (review).
Generated sites (`sites.variant_urls`) name the parameters and paths their own way, and spell the stops as
ids, names or slugs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any
from urllib.parse import urlencode

from sites.geo import slugify
from sites.urlstate import BUS_SORTS, BadState, BusState, fmt_date, parse_date, to_int

WINDOW_NAMES = ("morning", "afternoon", "evening", "night")


@dataclass
class BusUrls:
    style: str = "bus_ids"
    results_path: str = "/journey-planner/journeys"
    listing_path: str = "/journey-planner/journey/{id}"
    review_path: str = "/basket"  # the journey id goes in `names["journey"]`
    places: str = "id"  # how stops are spelt: "id", "name" or "slug"
    dates: str = "iso"
    names: dict[str, str] = field(default_factory=lambda: {
        "origin": "originId", "dest": "destinationId", "date": "departureDate", "passengers": "totalPassengers",
        "operator": "operator", "window": "time", "max_price": "maxFare", "sort": "sort", "journey": "journeyId"})

    def routes(self) -> list[tuple[str, str]]:
        return [(self.results_path, "results"), (self.listing_path.replace("{id}", "{id:int}"), "listing"),
                (self.review_path.replace("{id}", "{id:int}"), "review")]

    def _place(self, inv: Any, city_id: int) -> str:
        if self.places == "id":
            return str(city_id)
        c = inv.city_by_id(city_id)
        return c.name if self.places == "name" else slugify(c.name)

    def _city(self, inv: Any, text: str | None) -> Any:
        if not text:
            return None
        if self.places == "id":
            return inv.city_by_id(text)
        return inv.city(text.replace("-", " ") if self.places == "slug" else text)

    def params(self, st: BusState, inv: Any) -> list[tuple[str, Any]]:
        n = self.names
        p: list[tuple[str, Any]] = [(n["origin"], self._place(inv, st.origin_id)), (n["dest"], self._place(inv, st.dest_id)),
                                    (n["date"], fmt_date(st.day, self.dates)), (n["passengers"], st.passengers)]
        p += [(n["operator"], o) for o in sorted(st.operators)]
        if st.window:
            p.append((n["window"], st.window))
        if st.max_price:
            p.append((n["max_price"], st.max_price))
        if st.sort != "departure":
            p.append((n["sort"], st.sort))
        return p

    def results(self, st: BusState, inv: Any) -> str:
        return self.results_path + "?" + urlencode(self.params(st, inv))

    def base(self, st: BusState) -> str:
        """What a journey's own pages carry: the day and the party."""
        return urlencode([(self.names["date"], fmt_date(st.day, self.dates)), (self.names["passengers"], st.passengers)])

    def listing(self, trip_id: int, st: BusState) -> str:
        return self.listing_path.format(id=trip_id) + "?" + self.base(st)

    def review(self, trip_id: int, st: BusState) -> str:
        if "{id}" in self.review_path:
            return self.review_path.format(id=trip_id) + "?" + self.base(st)
        return f"{self.review_path}?{self.names['journey']}={trip_id}&{self.base(st)}"

    def trip_id(self, path: dict, q: Any) -> Any:
        return path["id"] if "id" in path else q.get(self.names["journey"])

    def day_and_party(self, q: Any) -> tuple[Any, int]:
        return parse_date(q.get(self.names["date"]), self.dates), to_int(q.get(self.names["passengers"]), 1, 1, 9)

    def parse(self, q: Any, inv: Any) -> BusState:
        n = self.names
        o, d = self._city(inv, q.get(n["origin"])), self._city(inv, q.get(n["dest"]))
        day = parse_date(q.get(n["date"]), self.dates)
        if not day:
            raise BadState("choose a travel date")
        w = q.get(n["window"], "")
        ops = q.getlist(n["operator"]) if hasattr(q, "getlist") else [q.get(n["operator"])] if q.get(n["operator"]) else []
        return BusState(o.id if o else 0, d.id if d else 0, day, to_int(q.get(n["passengers"]), 1, 1, 9),
                        frozenset(ops), w if w in WINDOW_NAMES else "", to_int(q.get(n["max_price"]), 0, 0, 10000),
                        q.get(n["sort"]) if q.get(n["sort"]) in BUS_SORTS else "departure")


BUS_STYLES: dict[str, BusUrls] = {"bus_ids": BusUrls()}
