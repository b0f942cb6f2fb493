"""Is a task feasible? The items of the inventory that meet every one of its constraints.

Why separate from drawing: the generator builds each task from one real item,
but a test of feasibility should not trust that construction. This module
asks the inventory's own search queries (the ones the sites' pages use), with
the task's constraints as the search and its filters, so a task counts as
feasible only if the offline web would show a matching result.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

from rollwright.schema import Task
from sites.catalog import site_by_name
from sites.inventory import Inventory
from sites.models import AMENITIES

_STAY_FILTERS = {"rental_type", "property_type", "bedrooms", "min_rating", "star_rating", "max_price"}


def _d(v: str | None) -> dt.date | None:
    return dt.date.fromisoformat(v) if v else None


def _lower(v: Any) -> str | None:
    """Categories are compared in lower case (constraint values are normalised so)."""
    return None if v is None else " ".join(str(v).lower().split())


def stay_matches(inv: Inventory, site: str, c: dict[str, Any]) -> list:
    if "guests" in c:
        adults, children = int(c["guests"]), 0
    else:
        adults, children = int(c.get("adults", 2)), int(c.get("children", 0))
    filters = {k: v for k, v in c.items() if k in _STAY_FILTERS or (k in AMENITIES and v is True)}
    found = inv.search_stays(site, c["location"], _d(c["start_date"]), _d(c["end_date"]), adults=adults,
                             children=children, rooms=int(c.get("rooms", 1)), filters=filters)
    for name in AMENITIES:
        if c.get(name) is False:
            found = [li for li in found if not li.amenities.get(name)]
    if "rental_type" in c:
        found = [li for li in found if li.kind == "rental"]
    if "bedrooms" in c:  # the inventory's filter is a minimum; a count constraint is exact
        found = [li for li in found if li.bedrooms == int(c["bedrooms"])]
    return [li for li in found if li.city == c["location"]]


def flight_matches(inv: Inventory, site: str, c: dict[str, Any]) -> list:
    ret = _d(c.get("return_date"))
    if c.get("trip_type") == "one-way" and ret:
        return []
    if c.get("trip_type") == "round-trip" and not ret:
        return []
    filters = {k: c[k] for k in ("stops", "max_price") if k in c}
    found = inv.search_flights(site, c["origin"], c["destination"], _d(c["departure_date"]), ret,
                               passengers=int(c.get("passengers", c.get("adults", 1))),
                               cabin=c.get("cabin_class", "economy"), filters=filters)
    airline = _lower(c.get("airline"))
    stops = None if "stops" not in c else (0 if c["stops"] == "nonstop" else int(str(c["stops"]).split()[0]))
    return [i for i in found if i.out.origin_city == c["origin"] and i.out.dest_city == c["destination"]
            and (airline is None or _lower(i.out.airline) == airline)
            and (stops is None or i.stops == stops)]  # the site's filter is "at most"; the category is exact


def bus_matches(inv: Inventory, c: dict[str, Any]) -> list:
    filters = {k: c[k] for k in ("max_price",) if k in c}
    found = inv.search_buses(c["origin"], c["destination"], _d(c["departure_date"]),
                             passengers=int(c.get("passengers", 1)), filters=filters)
    operator = _lower(c.get("operator"))
    return [t for t in found if operator is None or _lower(t.operator) == operator]


def route_matches(inv: Inventory, c: dict[str, Any]) -> list:
    opts = inv.routes(c["origin"], c["destination"], modes=[c["mode"]] if "mode" in c else None)
    if "max_price" in c:
        opts = [o for o in opts if o.price_low <= float(c["max_price"])]
    return opts


def matches(inv: Inventory, site: str, constraints: dict[str, Any]) -> list:
    """Every inventory item on `site` meeting all constraints (empty: infeasible)."""
    product = site_by_name(site).product
    if product == "stays":
        return stay_matches(inv, site, constraints)
    if product == "flights":
        return flight_matches(inv, site, constraints)
    if product == "bus":
        return bus_matches(inv, constraints)
    return route_matches(inv, constraints)


def is_feasible(inv: Inventory, task: Task) -> bool:
    return bool(matches(inv, task.site, {c.name: c.value for c in task.constraints}))
