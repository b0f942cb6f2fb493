"""What a filter means for a stay or an itinerary, and how results sort: one definition for pages and tasks."""

from __future__ import annotations

from typing import Any

from sites.models import AMENITIES, Flight, Itinerary, Listing

WINDOWS = {"morning": (300, 720), "afternoon": (720, 1080), "evening": (1080, 1440), "night": (0, 300)}


def window(w: Any) -> tuple[int, int]:
    return WINDOWS[w] if isinstance(w, str) else (int(w[0]), int(w[1]))


def itinerary(o: Flight, r: Flight | None, cabin: str, passengers: int) -> Itinerary:
    price = round(o.price + (r.price if r else 0), 2)
    return Itinerary(key=f"{o.id}-{r.id}" if r else str(o.id), out=o, ret=r, cabin=cabin, passengers=passengers,
                     price=price, total=round(price * passengers, 2))


def trip_matches(i: Itinerary, f: dict) -> bool:
    stops = f.get("stops")
    if stops is not None and i.stops > (0 if stops in ("nonstop", 0, "0") else int(str(stops)[0])):
        return False
    al = f.get("airline")
    if al and not {i.out.airline, *([i.ret.airline] if i.ret else [])} <= ({al} if isinstance(al, str) else set(al)):
        return False
    if f.get("max_price") is not None and i.price > float(f["max_price"]):
        return False
    if f.get("depart_window"):
        lo, hi = window(f["depart_window"])
        if not lo <= i.out.dep_min < hi:
            return False
    return True


def listing_matches(li: Listing, f: dict) -> bool:
    for k, v in f.items():
        if k in AMENITIES:
            if v and not li.amenities.get(k):
                return False
        elif k in ("rental_type", "property_type"):
            if v and li.property_type != str(v).lower():
                return False
        elif k == "bedrooms" and v and li.bedrooms < int(v):
            return False
        elif k == "min_rating" and v and li.rating < float(v):
            return False
        elif k == "star_rating" and v and li.stars < int(v):
            return False
        elif k == "max_price" and v and (li.nightly_price or 0) > float(v):
            return False
        elif k == "min_price" and v and (li.nightly_price or 0) < float(v):
            return False
        elif k == "brand" and v and li.brand != v:
            return False
    return True


def sort_stays(items: list[Listing], sort: str) -> list[Listing]:
    key = {
        "price": lambda x: (x.nightly_price, x.id), "price_desc": lambda x: (-(x.nightly_price or 0), x.id),
        "rating": lambda x: (-x.rating, x.id), "stars": lambda x: (-x.stars, -x.rating, x.id),
    }.get(sort, lambda x: (-(x.rating * 10 + x.reviews ** 0.3), x.id))
    return sorted(items, key=key)
