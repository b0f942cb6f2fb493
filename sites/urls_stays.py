"""URL styles for stay searches: how each site spells location, dates, guests and filters.

Styles (REALWEB.md's table, with names of our own):
- ota_query: /searchresults.html?ss=Paris&checkin=ISO&checkout=ISO&group_adults=2&no_rooms=1&group_children=0
  with filters in one `nflt=pool;class=4;review_score=80` parameter.
- ota_camel: /Hotel-Search?destination=..&startDate=..&endDate=..&adults=2&rooms=1&children=1_7,1_9
- opaque_stays: /results?s=<base64 JSON>; the page, not the URL, says what was searched.
- chain_find: /find-hotels/?query=New+Orleans&arrivalDate=..; the review page is
  /en/book/reservation/rooms/?ctyhocn=<id>&arrivalDate=..&room1NumAdults=..
- chain_path: /hotels/<city-slug>/?checkInDate=MM/DD/YYYY..; chain_query: /search?city=..&in=..&out=..
- rental_path: /s/Aspen--CO/homes?checkin=..&amenities[]=4&room_types[]=cabin
- rental_query: /search?destination=Aspen%2C+Colorado&startDate=..&petsIncluded=true
- managed_us: /search?place=/usa/colorado/aspen/&arrival=01/08/2027&departure=01/12/2027
- rental_slug: /rentals/<city-slug>?from=..&to=..; rental_range: /homes?where=..&dates=A_B
- rental_datepath: /stays/<city-slug>/<checkin>/<checkout>?guests=..; rental_short: /search?loc=..&ci=..&co=..
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any
from urllib.parse import urlencode

from sites.geo import slugify
from sites.urlstate import STAY_SORTS, BadState, StayState, fmt_date, pack, parse_date, to_float, to_int, unpack

AMENITY_IDS = {"wifi": "4", "kitchen": "8", "parking": "9", "pool": "7", "hot_tub": "25", "pet_friendly": "12",
               "ski_in_out": "5", "free_cancellation": "fc", "breakfast": "16"}


@dataclass
class StayUrls:
    """One stay URL style. Generic over parameter names; path-bearing styles override a few methods."""

    style: str
    results_path: str
    loc: str | None  # query name of the location, or None when it is in the path
    ci: str
    co: str
    adults: str
    dates: str = "iso"
    children: str = "children"  # count param name; ages go in `ages`
    ages: str = ""  # "" (no ages), or a name repeated per child
    rooms: str = "rooms"
    amen: str = "amenities"
    amen_join: str | None = ","  # None: one repeated parameter per amenity
    amen_code: Callable[[str], str] = lambda a: a
    names: dict[str, str] = field(default_factory=dict)  # rental_type, bedrooms, min_rating, star_rating, max_price...
    sort: str = "sort"
    sort_codes: dict[str, str] = field(default_factory=dict)
    page: str = "page"
    listing_path: str = "/listing/{id}"
    review_path: str = "/book/{id}"
    rating_scale: float = 1.0

    # ---------- paths
    def city_path(self, st: StayState, city: Any) -> str:
        return self.results_path

    def routes(self) -> list[tuple[str, str]]:
        return [(self.results_path, "results"), (_route(self.listing_path), "listing"),
                (_route(self.review_path), "review")]

    # ---------- encode
    def base_params(self, st: StayState, city: Any) -> list[tuple[str, str]]:
        p: list[tuple[str, str]] = []
        if self.loc:
            p.append((self.loc, self.loc_value(city)))
        p += [(self.ci, fmt_date(st.checkin, self.dates)), (self.co, fmt_date(st.checkout, self.dates)),
              (self.adults, str(st.adults))]
        if self.children and (st.children or self.style in {"ota_query", "ota_camel"}):
            p.append((self.children, str(st.children)))
        if self.ages:
            p += [(self.ages, str(a)) for a in st.ages]
        if self.rooms and (st.rooms > 1 or self.style in {"ota_query", "ota_camel", "chain_find"}):
            p.append((self.rooms, str(st.rooms)))
        if st.pets and "pets" in self.names:
            p.append((self.names["pets"], "true" if self.style == "rental_query" else str(st.pets)))
        return p

    def loc_value(self, city: Any) -> str:
        return city.name

    def filter_params(self, st: StayState) -> list[tuple[str, str]]:
        p: list[tuple[str, str]] = []
        am = sorted(st.amenities)
        if am:
            codes = [self.amen_code(a) for a in am]
            p += [(self.amen, self.amen_join.join(codes))] if self.amen_join else [(self.amen, c) for c in codes]
        for k in ("rental_type", "property_type", "bedrooms", "star_rating", "max_price", "brand"):
            v = getattr(st, k)
            if v and k in self.names:
                p.append((self.names[k], str(v)))
        if st.min_rating and "min_rating" in self.names:
            p.append((self.names["min_rating"], f"{st.min_rating * self.rating_scale:g}"))
        if st.sort != "recommended":
            p.append((self.sort, self.sort_codes.get(st.sort, st.sort)))
        if st.page > 1:
            p.append((self.page, str(st.page)))
        return p

    def base_qs(self, st: StayState, city: Any) -> str:
        """The encoded search part, cached: a results page builds dozens of links from one search."""
        return _base_qs(self.style, st.base(), city)

    def results(self, st: StayState, city: Any) -> str:
        f = urlencode(self.filter_params(st))
        return self.city_path(st, city) + "?" + self.base_qs(st, city) + ("&" + f if f else "")

    def listing(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return self.listing_path.format(id=lid, slug=slug) + "?" + self.base_qs(st, city)

    def review(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return self.review_path.format(id=lid, slug=slug) + "?" + self.base_qs(st, city)

    # ---------- decode
    def city_from(self, path: dict, q: Any, inv: Any) -> Any:
        text = q.get(self.loc, "") if self.loc else ""
        return inv.city(text)

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        """The state a URL spells; listing/review URLs may leave the city out (`city_hint`: the listing's)."""
        city = self.city_from(path, q, inv) or (inv.city(city_hint) if city_hint else None)
        if city is None:
            raise BadState("we could not find that destination")
        ci, co = parse_date(q.get(self.ci), self.dates), parse_date(q.get(self.co), self.dates)
        if not ci or not co or co <= ci:
            raise BadState("choose a check-in date before the check-out date")
        rev = {v: k for k, v in self.sort_codes.items()}
        amen = q.getlist(self.amen) if hasattr(q, "getlist") else [q.get(self.amen, "")]
        codes = [c for v in amen for c in (v.split(self.amen_join) if self.amen_join else [v]) if c]
        back = {self.amen_code(a): a for a in AMENITY_IDS}
        n = self.names
        return StayState(
            city=city.name, checkin=ci, checkout=co, adults=to_int(q.get(self.adults), 2, 1, 30),
            children=to_int(q.get(self.children), 0, 0, 10) if self.children else 0,
            ages=tuple(to_int(a, 0, 0, 17) for a in (q.getlist(self.ages) if self.ages else [])),
            rooms=to_int(q.get(self.rooms), 1, 1, 9) if self.rooms else 1,
            pets=int(q.get(n.get("pets", "-"), "") in {"1", "true", "2", "3"}),
            amenities=frozenset(back[c] for c in codes if c in back),
            rental_type=q.get(n.get("rental_type", "-"), "").lower(),
            property_type=q.get(n.get("property_type", "-"), "").lower(),
            bedrooms=to_int(q.get(n.get("bedrooms", "-")), 0, 0, 20),
            min_rating=round(to_float(q.get(n.get("min_rating", "-"))) / self.rating_scale, 1),
            star_rating=to_int(q.get(n.get("star_rating", "-")), 0, 0, 5),
            max_price=to_int(q.get(n.get("max_price", "-")), 0, 0, 100000),
            brand=q.get(n.get("brand", "-"), ""),
            sort=rev.get(q.get(self.sort, ""), "recommended"), page=to_int(q.get(self.page), 1, 1, 999),
        )


@lru_cache(maxsize=4096)
def _base_qs(style: str, base: StayState, city: Any) -> str:
    return urlencode(STAY_STYLES[style].base_params(base, city))


def _route(p: str) -> str:
    return p.replace("{id}", "{id:int}").replace("{slug}", "{slug}")


def listing_id_from(path: dict) -> int | None:
    """The listing id from a route's `id` or the digits that end its `slug`."""
    if "id" in path:
        return int(path["id"])
    m = re.search(r"(\d+)$", str(path.get("slug", "")))
    return int(m.group(1)) if m else None


class NfltUrls(StayUrls):
    """Filters folded into one `nflt` parameter, `;`-separated (`pool;wifi;class=4;review_score=80`)."""

    def filter_params(self, st: StayState) -> list[tuple[str, str]]:
        parts = sorted(st.amenities)
        if st.star_rating:
            parts.append(f"class={st.star_rating}")
        if st.min_rating:
            parts.append(f"review_score={int(st.min_rating * 10)}")
        if st.max_price:
            parts.append(f"price_max={st.max_price}")
        if st.property_type:
            parts.append(f"ht_id={st.property_type}")
        p = [("nflt", ";".join(parts))] if parts else []
        if st.sort != "recommended":
            p.append(("order", st.sort))
        if st.page > 1:
            p.append(("offset", str((st.page - 1) * 10)))
        return p

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        st = super().parse(path, q, inv, city_hint)
        kv = dict(p.split("=", 1) if "=" in p else (p, "1") for p in q.get("nflt", "").split(";") if p)
        return st.with_(
            amenities=frozenset(k for k in kv if k in AMENITY_IDS),
            star_rating=to_int(kv.get("class"), 0, 0, 5), min_rating=to_int(kv.get("review_score"), 0, 0, 100) / 10,
            max_price=to_int(kv.get("price_max"), 0, 0, 100000), property_type=kv.get("ht_id", ""),
            sort=q.get("order", "recommended") if q.get("order") in STAY_SORTS else "recommended",
            page=to_int(q.get("offset"), 0, 0, 9990) // 10 + 1,
        )



class OpaqueStayUrls(StayUrls):
    """Everything in one base64 blob `s`: a meta-search's URL tells nothing readable."""

    def _blob(self, st: StayState, full: bool) -> str:
        d = {"c": st.city, "i": st.checkin.isoformat(), "o": st.checkout.isoformat(), "a": st.adults, "r": st.rooms}
        if full:
            d.update(f=sorted(st.amenities), st=st.star_rating, mr=st.min_rating, mp=st.max_price, so=st.sort,
                     p=st.page)
        return pack(d)

    def results(self, st: StayState, city: Any) -> str:
        return f"{self.results_path}?s={self._blob(st, True)}"

    def listing(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return f"/deal/{lid}?s={self._blob(st.base(), False)}"

    def review(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return f"/deal/{lid}/book?s={self._blob(st.base(), False)}"

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        d = unpack(q.get("s"))
        city = inv.city(d.get("c"))
        ci, co = parse_date(d.get("i")), parse_date(d.get("o"))
        if city is None or not ci or not co or co <= ci:
            raise BadState("this search link is damaged")
        return StayState(city=city.name, checkin=ci, checkout=co, adults=to_int(d.get("a"), 2, 1, 30),
                         rooms=to_int(d.get("r"), 1, 1, 9),
                         amenities=frozenset(a for a in d.get("f", []) if a in AMENITY_IDS),
                         star_rating=to_int(d.get("st"), 0, 0, 5), min_rating=to_float(d.get("mr")),
                         max_price=to_int(d.get("mp"), 0, 0, 100000),
                         sort=d.get("so") if d.get("so") in STAY_SORTS else "recommended",
                         page=to_int(d.get("p"), 1, 1, 999))


class PathCityUrls(StayUrls):
    """The city is a path segment: `/s/Aspen--CO/homes`, `/hotels/new-york/`, `/rentals/new-york`."""

    def city_path(self, st: StayState, city: Any) -> str:
        if self.style == "rental_path":
            seg = f"{city.name.replace(' ', '-')}--{city.region_code or city.country.replace(' ', '-')}"
        else:
            seg = slugify(city.name)
        return self.results_path.replace("{place}", seg)

    def city_from(self, path: dict, q: Any, inv: Any) -> Any:
        seg = str(path.get("place", ""))
        return inv.city(seg.split("--")[0].replace("-", " ")) if seg else None


class ManagedUrls(StayUrls):
    """`place=/usa/colorado/aspen/` with US-format dates, amenities as separate `name=true` flags."""

    def loc_value(self, city: Any) -> str:
        country = "usa" if city.country == "United States" else slugify(city.country)
        return f"/{country}/{slugify(city.region)}/{slugify(city.name)}/"

    def city_from(self, path: dict, q: Any, inv: Any) -> Any:
        parts = [p for p in q.get("place", "").split("/") if p]
        return inv.city(parts[-1].replace("-", " ")) if parts else None

    def filter_params(self, st: StayState) -> list[tuple[str, str]]:
        p = [(a, "true") for a in sorted(st.amenities)]
        if st.bedrooms:
            p.append(("bedrooms", str(st.bedrooms)))
        if st.max_price:
            p.append(("maxRate", str(st.max_price)))
        if st.sort != "recommended":
            p.append(("sort", st.sort))
        if st.page > 1:
            p.append(("page", str(st.page)))
        return p

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        st = super().parse(path, q, inv, city_hint)
        return st.with_(amenities=frozenset(a for a in AMENITY_IDS if q.get(a) == "true"),
                        bedrooms=to_int(q.get("bedrooms"), 0, 0, 20), max_price=to_int(q.get("maxRate"), 0, 0, 100000))


class DatePathUrls(PathCityUrls):
    """Dates as path segments too: `/stays/<city>/<checkin>/<checkout>?guests=4`."""

    def city_path(self, st: StayState, city: Any) -> str:
        return f"/stays/{slugify(city.name)}/{st.checkin.isoformat()}/{st.checkout.isoformat()}"

    def routes(self) -> list[tuple[str, str]]:
        return [("/stays/{place}/{ci}/{co}", "results"), ("/lodge/{id:int}/{ci}/{co}", "listing"),
                ("/lodge/{id:int}/{ci}/{co}/book", "review")]

    def base_params(self, st: StayState, city: Any) -> list[tuple[str, str]]:
        return [(self.adults, str(st.adults))] + ([(self.children, str(st.children))] if st.children else [])

    def listing(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return f"/lodge/{lid}/{st.checkin}/{st.checkout}?" + urlencode(self.base_params(st, city) + [("in", city.name)])

    def review(self, lid: int, slug: str, st: StayState, city: Any) -> str:
        return f"/lodge/{lid}/{st.checkin}/{st.checkout}/book?" + urlencode(self.base_params(st, city) + [("in", city.name)])

    def city_from(self, path: dict, q: Any, inv: Any) -> Any:
        return super().city_from(path, q, inv) if "place" in path else inv.city(q.get("in"))

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        qd = dict(q)
        qd[self.ci], qd[self.co] = path.get("ci", ""), path.get("co", "")
        return super().parse(path, _Q(qd, q), inv, city_hint)


class RangeUrls(StayUrls):
    """Both dates in one parameter: `dates=2027-01-08_2027-01-12`."""

    def base_params(self, st: StayState, city: Any) -> list[tuple[str, str]]:
        p = super().base_params(st, city)
        p = [(k, v) for k, v in p if k not in (self.ci, self.co)]
        p.insert(1, ("dates", f"{st.checkin.isoformat()}_{st.checkout.isoformat()}"))
        return p

    def parse(self, path: dict, q: Any, inv: Any, city_hint: str | None = None) -> StayState:
        a, _, b = q.get("dates", "").partition("_")
        qd = dict(q)
        qd[self.ci], qd[self.co] = a, b
        return super().parse(path, _Q(qd, q), inv, city_hint)


class _Q(dict):
    """A query mapping with overrides that keeps the original's repeated values."""

    def __init__(self, d: dict, orig: Any):
        super().__init__(d)
        self._orig = orig

    def getlist(self, k: str) -> list[str]:
        return self._orig.getlist(k) if hasattr(self._orig, "getlist") else ([self[k]] if k in self else [])


def _upper(a: str) -> str:
    return a.upper()


STAY_STYLES: dict[str, StayUrls] = {
    "ota_query": NfltUrls("ota_query", "/searchresults.html", "ss", "checkin", "checkout", "group_adults",
                          children="group_children", ages="age", rooms="no_rooms", listing_path="/hotel/{slug}.html",
                          review_path="/book/{id}"),
    "ota_camel": StayUrls("ota_camel", "/Hotel-Search", "destination", "startDate", "endDate", "adults",
                          ages="childAge", amen_code=_upper,
                          names={"star_rating": "star", "min_rating": "guestRating", "max_price": "price_max"},
                          sort_codes={"price": "PRICE_LOW_TO_HIGH", "price_desc": "PRICE_HIGH_TO_LOW",
                                      "rating": "REVIEW", "stars": "STAR_RATING"},
                          listing_path="/Hotel-Information/{id}", review_path="/Checkout/{id}"),
    "opaque_stays": OpaqueStayUrls("opaque_stays", "/results", None, "i", "o", "a", listing_path="/deal/{id}",
                                   review_path="/deal/{id}/book"),
    "chain_find": StayUrls("chain_find", "/find-hotels/", "query", "arrivalDate", "departureDate", "room1NumAdults",
                           children="room1NumChildren", rooms="numRooms", amen="amenityIds",
                           names={"brand": "brandCode", "max_price": "maxRate"},
                           listing_path="/hotels/{slug}/", review_path="/en/book/reservation/rooms/{id}"),
    "chain_path": PathCityUrls("chain_path", "/hotels/{place}/", None, "checkInDate", "checkOutDate", "adults",
                               dates="us", amen="amenities", names={"brand": "brand", "max_price": "rateMax"},
                               listing_path="/hotel/{slug}", review_path="/reservation/{id}/review"),
    "chain_query": StayUrls("chain_query", "/search", "city", "in", "out", "adults", amen="amenity", amen_join=None,
                            names={"brand": "brand", "max_price": "max"},
                            listing_path="/inn/{id}", review_path="/inn/{id}/reserve"),
    "rental_path": PathCityUrls("rental_path", "/s/{place}/homes", None, "checkin", "checkout", "adults",
                                amen="amenities[]", amen_join=None, amen_code=lambda a: AMENITY_IDS[a],
                                names={"pets": "pets", "rental_type": "room_types[]", "bedrooms": "min_bedrooms",
                                       "min_rating": "min_rating", "max_price": "price_max"},
                                listing_path="/rooms/{id}", review_path="/book/stays/{id}"),
    "rental_query": StayUrls("rental_query", "/search", "destination", "startDate", "endDate", "adults",
                             amen_code=_upper,
                             names={"pets": "petsIncluded", "rental_type": "propertyType", "bedrooms": "minBedrooms",
                                    "max_price": "maxPrice"},
                             listing_path="/rental/{id}", review_path="/checkout/{id}"),
    "managed_us": ManagedUrls("managed_us", "/search", "place", "arrival", "departure", "adults", dates="us",
                              rooms="", listing_path="/unit/{id}", review_path="/reservation/{id}"),
    "rental_slug": PathCityUrls("rental_slug", "/rentals/{place}", None, "from", "to", "guests", rooms="",
                                amen="has",
                                names={"rental_type": "type", "bedrooms": "beds", "max_price": "max"},
                                listing_path="/rental-home/{slug}", review_path="/rentals/book/{id}"),
    "rental_range": RangeUrls("rental_range", "/homes", "where", "ci", "co", "guests", children="kids", ages="ages",
                              rooms="", amen="features",
                              names={"rental_type": "type", "bedrooms": "bedrooms", "min_rating": "rating",
                                     "max_price": "max_price"},
                              listing_path="/home/{id}", review_path="/home/{id}/book"),
    "rental_datepath": DatePathUrls("rental_datepath", "/stays/{place}/{ci}/{co}", None, "ci", "co", "guests",
                                    children="kids", rooms="", amen="with",
                                    names={"rental_type": "type", "bedrooms": "bedrooms", "max_price": "max"}),
    "rental_short": StayUrls("rental_short", "/search", "loc", "ci", "co", "g", children="", rooms="", amen="am",
                             amen_join=".", names={"rental_type": "t", "bedrooms": "br", "min_rating": "mr",
                                                   "max_price": "mp"},
                             listing_path="/v/{id}", review_path="/v/{id}/request"),
}

