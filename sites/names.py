"""Invented names for properties and airlines (none is a real brand)."""

from __future__ import annotations

import random
from collections.abc import Callable

_HOTEL_WORDS = ["Aster", "Lumen", "Meridian", "Juniper", "Cobalt", "Ivory", "Larkspur", "Beacon", "Solace", "Verdant",
                "Halcyon", "Orchard", "Copper", "Saffron", "Tidewater", "Granite", "Willow", "Emberly", "Northgate",
                "Silverleaf", "Marigold", "Pavilion", "Crescent", "Bellhaven"]
_HOTEL_NOUNS = {"hotel": ["Hotel", "House", "Hotel & Spa"], "resort": ["Resort", "Beach Resort", "Resort & Spa"],
                "boutique hotel": ["Boutique Hotel", "Rooms", "Townhouse"], "hostel": ["Hostel", "Bunkhouse"],
                "apartment hotel": ["Residences", "Aparthotel", "Suites"]}
_RENTAL_ADJ = ["Cozy", "Sunny", "Quiet", "Bright", "Rustic", "Modern", "Charming", "Spacious", "Hidden", "Stylish",
               "Airy", "Secluded", "Classic", "Breezy"]
_RENTAL_NOUN = {"cabin": "Cabin", "chalet": "Chalet", "entire home": "House", "condo": "Condo", "cottage": "Cottage",
                "private room": "Room", "villa": "Villa", "apartment": "Apartment"}
_RENTAL_PLACE = ["by the Lake", "near Downtown", "in the Old Town", "with Mountain Views", "by the Beach",
                 "in the Pines", "on the Hill", "near the Park", "by the River", "with Garden"]

AIRLINES = [  # code, name, home region, budget
    ("PX", "Polaris Air", "na", 0), ("CK", "Cascade Airlines", "na", 0), ("SB", "Sunbelt Air", "na", 1),
    ("AU", "Aurelia Airways", "eu", 0), ("NH", "Nordhavn Air", "eu", 0), ("IW", "Iberwing", "eu", 1),
    ("AL", "Alpina Airlines", "eu", 0), ("LP", "Lotus Pacific", "asia", 0), ("KR", "Kirin Air", "asia", 0),
    ("FG", "Falcon Gulf", "me", 0), ("TS", "Tasman Air", "oc", 0), ("AD", "Andes Sky", "sa", 0),
    ("AW", "Atlas Wings", "af", 0), ("GL", "Globalink", "world", 0),
]
REGION_OF_CONTINENT = {"na": "na", "eu": "eu", "is": "eu", "jp": "asia", "kr": "asia", "sea": "asia", "id": "asia",
                       "me": "me", "au": "oc", "nz": "oc", "sa": "sa", "af": "af"}


def airline_table() -> list[tuple]:
    return list(AIRLINES)


def _unique(used: set[str], make: Callable[[], str]) -> str:
    """A name not in `used` (50 draws, then the last one numbered), added to it: names on one site never repeat."""
    for _ in range(50):
        name = make()
        if name not in used:
            break
    else:
        name = f"{name} {len(used)}"
    used.add(name)
    return name


def hotel_name(r: random.Random, city: str, brand: str, ptype: str, used: set[str]) -> str:
    def make() -> str:
        if brand:
            return f"{brand} {city}" if not used or r.random() < 0.5 else f"{brand} {city} {r.choice(['Central', 'Airport', 'Riverside', 'Old Town', 'Harbour'])}"
        return f"{r.choice(['The ', ''])}{r.choice(_HOTEL_WORDS)} {r.choice(_HOTEL_NOUNS[ptype])}"

    return _unique(used, make)


def rental_name(r: random.Random, city: str, ptype: str, amenities: dict, beds: int, used: set[str]) -> str:
    def make() -> str:
        extra = "with Hot Tub" if amenities.get("hot_tub") and r.random() < 0.4 else r.choice(_RENTAL_PLACE)
        return f"{r.choice(_RENTAL_ADJ)} {beds}BR {_RENTAL_NOUN[ptype]} {extra}" if r.random() < 0.3 else \
            f"{r.choice(_RENTAL_ADJ)} {_RENTAL_NOUN[ptype]} {extra}"

    return _unique(used, make)
