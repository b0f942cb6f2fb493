"""Search parameters for each site's main flow, chosen from the inventory so every step has something to click."""

from __future__ import annotations

from datetime import date
from typing import Any
from urllib.parse import urlencode

from sites.catalog import SiteSpec
from sites.models import AMENITY_LABELS

CHECKIN, CHECKOUT = date(2027, 2, 8), date(2027, 2, 11)
STAY_CITIES = ["New York", "Aspen", "Paris", "London", "Chicago", "Miami", "Rome", "Los Angeles"]


def date_params(spec: SiteSpec, name: str, d: date) -> dict[str, str]:
    """How the site's form posts a date (calendars post ISO from a hidden field)."""
    if spec.date_widget == "selects":
        return {f"{name}_month": f"{d.year:04d}-{d.month:02d}", f"{name}_day": str(d.day)}
    fmt = {"typed_us": "%m/%d/%Y", "typed_eu": "%d/%m/%Y"}.get(spec.date_widget, "%Y-%m-%d")
    return {name: d.strftime(fmt)}


def stay_plan(spec: SiteSpec, inv: Any) -> dict[str, Any]:
    """A city with results, an amenity filter that keeps some, and the listing expected first."""
    for name in STAY_CITIES:
        city = inv.city(name)
        base = inv.search_stays(spec.name, city, CHECKIN, CHECKOUT, 2)
        if len(base) < 2:
            continue
        for a in spec.filters:
            kept = inv.search_stays(spec.name, city, CHECKIN, CHECKOUT, 2, filters={a: True})
            if kept and len(kept) < len(base):
                params = {"location": city.name, "location_place": str(city.id), "adults": "2",
                          **date_params(spec, "checkin", CHECKIN), **date_params(spec, "checkout", CHECKOUT)}
                return {"city": city.name, "amenity": a, "label": AMENITY_LABELS[a], "first": kept[0],
                        "url": "/go/stays?" + urlencode(params)}
    raise AssertionError(f"no usable city for {spec.name}")


def flight_url(spec: SiteSpec, origin: str = "NYC", dest: str = "LAX", ret: date | None = CHECKOUT,
               adults: int = 2, cabin: str = "economy") -> str:
    p = {"origin": origin, "origin_place": origin, "dest": dest, "dest_place": dest, "adults": str(adults),
         "cabin": cabin, "trip": "round-trip" if ret else "one-way", **date_params(spec, "depart", CHECKIN)}
    if ret:
        p.update(date_params(spec, "return", ret))
    return "/go/flights?" + urlencode(p)


def bus_url(spec: SiteSpec, inv: Any, a: str = "New York", b: str = "Boston", n: int = 2) -> str:
    o, d = inv.city(a), inv.city(b)
    return "/go/bus?" + urlencode({"origin": o.name, "origin_place": o.id, "dest": d.name, "dest_place": d.id,
                                   "passengers": n, **date_params(spec, "date", CHECKIN)})
