"""URL styles for flight searches.

- flight_path: /flights/NYC-LAX/2027-02-01/2027-02-05/2adults/business?sort=price_a&fs=stops=0;airlines=PX
  (one-way drops the second date; economy drops the cabin segment)
- flight_legs: /Flights-Search?leg1=from:NYC,to:LAX,departure:2/1/2027&leg2=...&passengers=adults:2&trip=roundtrip
- flight_opaque: /travel/flights/search?tfs=<base64>: nothing readable in the URL
- flight_query: /search?from=NYC&to=LAX&depart=ISO&return=ISO&adults=2&cabin=business
- flight_slash: /fly/NYC/LAX/01-02-2027[/05-02-2027]?pax=2&class=business
The chosen itinerary's page and its review page carry the search in the same style, plus the itinerary key.
"""

from __future__ import annotations

from typing import Any
from urllib.parse import urlencode

from sites.urlstate import FLIGHT_SORTS, BadState, FlightState, fmt_date, pack, parse_date, to_int, unpack

CABIN_CODES = {"economy": "economy", "premium economy": "premium", "business": "business", "first": "first"}
_CABIN_BACK = {v: k for k, v in CABIN_CODES.items()}


def _cabin(v: str | None) -> str:
    v = (v or "economy").lower().replace("_", " ")
    return _CABIN_BACK.get(v, v if v in CABIN_CODES else "economy")


def _check(st: FlightState) -> FlightState:
    if not st.origin or not st.dest:
        raise BadState("choose where you fly from and to")
    if st.ret and st.ret < st.depart:
        raise BadState("the return date is before the departure date")
    return st


def _filter_pairs(st: FlightState, names: dict[str, str]) -> list[tuple[str, str]]:
    p = []
    if st.stops >= 0:
        p.append((names["stops"], str(st.stops)))
    if st.airlines:
        p.append((names["airline"], ",".join(sorted(st.airlines))))
    if st.window:
        p.append((names["window"], st.window))
    if st.max_price:
        p.append((names["max_price"], str(st.max_price)))
    if st.sort != "price":
        p.append((names["sort"], st.sort))
    if st.page > 1:
        p.append(("page", str(st.page)))
    return p


def _filters_from(st: FlightState, q: Any, names: dict[str, str]) -> FlightState:
    stops = q.get(names["stops"])
    return st.with_(stops=to_int(stops, -1, 0, 2) if stops not in (None, "") else -1,
                    airlines=frozenset(a for a in q.get(names["airline"], "").split(",") if a),
                    window=q.get(names["window"], "") if q.get(names["window"]) in ("morning", "afternoon", "evening", "night") else "",
                    max_price=to_int(q.get(names["max_price"]), 0, 0, 100000),
                    sort=q.get(names["sort"]) if q.get(names["sort"]) in FLIGHT_SORTS else "price",
                    page=to_int(q.get("page"), 1, 1, 999))


_Q_NAMES = {"stops": "stops", "airline": "airlines", "window": "takeoff", "max_price": "price", "sort": "sort"}


class FlightUrls:
    style = "flight_query"
    results_route = "/search"
    listing_route = "/itinerary/{key}"
    review_route = "/itinerary/{key}/review"
    names = {"stops": "stops", "airline": "airline", "window": "window", "max_price": "max", "sort": "sort"}

    def routes(self) -> list[tuple[str, str]]:
        return [(self.results_route, "results"), (self.listing_route, "listing"), (self.review_route, "review")]

    def base_pairs(self, st: FlightState) -> list[tuple[str, str]]:
        p = [("from", st.origin), ("to", st.dest), ("depart", fmt_date(st.depart))]
        if st.ret:
            p.append(("return", fmt_date(st.ret)))
        return p + [("adults", str(st.adults)), ("cabin", CABIN_CODES[st.cabin])]

    def results(self, st: FlightState) -> str:
        return self.results_route + "?" + urlencode(self.base_pairs(st) + _filter_pairs(st, self.names))

    def listing(self, key: str, st: FlightState) -> str:
        return self.listing_route.format(key=key) + "?" + urlencode(self.base_pairs(st.base()))

    def review(self, key: str, st: FlightState) -> str:
        return self.review_route.format(key=key) + "?" + urlencode(self.base_pairs(st.base()))

    def parse_base(self, path: dict, q: Any) -> FlightState:
        dep = parse_date(q.get("depart"))
        if not dep:
            raise BadState("choose a departure date")
        return FlightState(q.get("from", ""), q.get("to", ""), dep, parse_date(q.get("return")),
                           to_int(q.get("adults"), 1, 1, 9), _cabin(q.get("cabin")))

    def parse(self, path: dict, q: Any) -> FlightState:
        return _check(_filters_from(self.parse_base(path, q), q, self.names))


class PathFlightUrls(FlightUrls):
    style = "flight_path"
    results_route = "/flights/{route}/{rest:path}"
    listing_route = "/flight-details/{key}"
    review_route = "/flight-checkout/{key}"

    def _path(self, st: FlightState) -> str:
        segs = [f"{st.origin}-{st.dest}", fmt_date(st.depart)]
        if st.ret:
            segs.append(fmt_date(st.ret))
        segs.append(f"{st.adults}adults")
        if st.cabin != "economy":
            segs.append(CABIN_CODES[st.cabin])
        return "/flights/" + "/".join(segs)

    def results(self, st: FlightState) -> str:
        fs = []
        if st.stops >= 0:
            fs.append(f"stops={st.stops}")
        if st.airlines:
            fs.append("airlines=" + ",".join(sorted(st.airlines)))
        if st.window:
            fs.append(f"takeoff={st.window}")
        if st.max_price:
            fs.append(f"price={st.max_price}")
        q = [("sort", {"price": "price_a", "duration": "duration_a", "departure": "depart_a"}[st.sort])]
        if fs:
            q.append(("fs", ";".join(fs)))
        if st.page > 1:
            q.append(("page", str(st.page)))
        return self._path(st) + "?" + urlencode(q)

    def base_pairs(self, st: FlightState) -> list[tuple[str, str]]:
        return [("path", self._path(st).removeprefix("/flights/"))]

    def parse_base(self, path: dict, q: Any) -> FlightState:
        route = path.get("route") or ""
        rest = path.get("rest") or ""
        if "path" in q:
            route, _, rest = q["path"].partition("/")
        o, _, d = route.partition("-")
        segs = [s for s in rest.split("/") if s]
        dates = [parse_date(s) for s in segs if parse_date(s)]
        pax = next((to_int(s[:-6], 1, 1, 9) for s in segs if s.endswith("adults")), 1)
        cabin = next((_cabin(s) for s in segs if s in _CABIN_BACK), "economy")
        if not dates:
            raise BadState("choose a departure date")
        return FlightState(o.upper(), d.upper(), dates[0], dates[1] if len(dates) > 1 else None, pax, cabin)

    def parse(self, path: dict, q: Any) -> FlightState:
        st = self.parse_base(path, q)
        kv = dict(p.split("=", 1) for p in q.get("fs", "").split(";") if "=" in p)
        sort = {"price_a": "price", "duration_a": "duration", "depart_a": "departure"}.get(q.get("sort", ""), "price")
        return _check(_filters_from(st, {**kv, "sort": sort, "page": q.get("page")}, _Q_NAMES))


class LegsFlightUrls(FlightUrls):
    style = "flight_legs"
    results_route = "/Flights-Search"
    listing_route = "/Flight-Information/{key}"
    review_route = "/Flight-Checkout/{key}"
    names = {"stops": "stops", "airline": "airline", "window": "departureTime", "max_price": "maxPrice",
             "sort": "sort"}

    def base_pairs(self, st: FlightState) -> list[tuple[str, str]]:
        p = [("leg1", f"from:{st.origin},to:{st.dest},departure:{fmt_date(st.depart, 'us_short')}")]
        if st.ret:
            p.append(("leg2", f"from:{st.dest},to:{st.origin},departure:{fmt_date(st.ret, 'us_short')}"))
        return p + [("passengers", f"adults:{st.adults}"), ("trip", "roundtrip" if st.ret else "oneway"),
                    ("cabinclass", CABIN_CODES[st.cabin]), ("mode", "search")]

    def parse_base(self, path: dict, q: Any) -> FlightState:
        def leg(v: str) -> dict:
            return dict(p.split(":", 1) for p in v.split(",") if ":" in p)

        l1, l2 = leg(q.get("leg1", "")), leg(q.get("leg2", ""))
        dep = parse_date(l1.get("departure"), "us")
        if not dep:
            raise BadState("choose a departure date")
        ret = parse_date(l2.get("departure"), "us") if q.get("trip") == "roundtrip" else None
        pax = to_int(q.get("passengers", "").partition(":")[2], 1, 1, 9)
        return FlightState(l1.get("from", ""), l1.get("to", ""), dep, ret, pax, _cabin(q.get("cabinclass")))


class OpaqueFlightUrls(FlightUrls):
    style = "flight_opaque"
    results_route = "/travel/flights/search"
    listing_route = "/travel/flights/booking/{key}"
    review_route = "/travel/flights/checkout/{key}"

    def _blob(self, st: FlightState, full: bool) -> str:
        d: dict[str, Any] = {"o": st.origin, "d": st.dest, "t": [fmt_date(st.depart)] + ([fmt_date(st.ret)] if st.ret else []),
                             "p": st.adults, "c": CABIN_CODES[st.cabin]}
        if full:
            d.update(s=st.stops, a=sorted(st.airlines), w=st.window, m=st.max_price, so=st.sort, pg=st.page)
        return pack(d)

    def results(self, st: FlightState) -> str:
        return f"{self.results_route}?tfs={self._blob(st, True)}"

    def base_pairs(self, st: FlightState) -> list[tuple[str, str]]:
        return [("tfs", self._blob(st, False))]

    def parse(self, path: dict, q: Any) -> FlightState:
        d = unpack(q.get("tfs"))
        t = d.get("t") or []
        dep = parse_date(t[0]) if t else None
        if not dep:
            raise BadState("this search link is damaged")
        st = FlightState(str(d.get("o", "")), str(d.get("d", "")), dep, parse_date(t[1]) if len(t) > 1 else None,
                         to_int(d.get("p"), 1, 1, 9), _cabin(d.get("c")))
        q2 = {"stops": d.get("s") if d.get("s", -1) != -1 else None, "airlines": ",".join(d.get("a", [])),
              "takeoff": d.get("w", ""), "price": d.get("m"), "sort": d.get("so"), "page": d.get("pg")}
        return _check(_filters_from(st, q2, _Q_NAMES))

    parse_base = parse


class SlashFlightUrls(FlightUrls):
    style = "flight_slash"
    results_route = "/fly/{o}/{d}/{rest:path}"
    listing_route = "/fare/{key}"
    review_route = "/fare/{key}/passengers"
    names = {"stops": "maxStops", "airline": "carriers", "window": "leave", "max_price": "budget", "sort": "order"}

    def _path(self, st: FlightState) -> str:
        p = f"/fly/{st.origin}/{st.dest}/{fmt_date(st.depart, 'eu_dash')}"
        return p + (f"/{fmt_date(st.ret, 'eu_dash')}" if st.ret else "")

    def results(self, st: FlightState) -> str:
        return self._path(st) + "?" + urlencode([("pax", str(st.adults)), ("class", CABIN_CODES[st.cabin])]
                                                 + _filter_pairs(st, self.names))

    def base_pairs(self, st: FlightState) -> list[tuple[str, str]]:
        return [("trip", self._path(st).removeprefix("/fly/")), ("pax", str(st.adults)),
                ("class", CABIN_CODES[st.cabin])]

    def parse_base(self, path: dict, q: Any) -> FlightState:
        if "trip" in q:
            o, d, *dates = q["trip"].split("/")
        else:
            o, d, dates = path.get("o", ""), path.get("d", ""), str(path.get("rest", "")).split("/")
        ds = [parse_date(x, "eu_dash") for x in dates if x]
        if not ds or not ds[0]:
            raise BadState("choose a departure date")
        return FlightState(o.upper(), d.upper(), ds[0], ds[1] if len(ds) > 1 else None,
                           to_int(q.get("pax"), 1, 1, 9), _cabin(q.get("class")))


FLIGHT_STYLES: dict[str, FlightUrls] = {
    "flight_query": FlightUrls(), "flight_path": PathFlightUrls(), "flight_legs": LegsFlightUrls(),
    "flight_opaque": OpaqueFlightUrls(), "flight_slash": SlashFlightUrls(),
}
