"""Typed records the inventory returns: cities, stays, flights, bus trips and route options.

Why dataclasses with `facts()`: the pages render them, the task generator
turns them into ground-truth constraints, and the oracle reports them; all
three need the same names (the constraint vocabulary of rollwright.schema),
so each record says once how it reads in that vocabulary.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import date
from typing import Any

AMENITIES = ("pet_friendly", "pool", "wifi", "parking", "kitchen", "hot_tub", "ski_in_out", "free_cancellation",
             "breakfast")
AMENITY_LABELS = {
    "pet_friendly": "Pet friendly", "pool": "Pool", "wifi": "Free Wi-Fi", "parking": "Parking",
    "kitchen": "Kitchen", "hot_tub": "Hot tub", "ski_in_out": "Ski-in/ski-out",
    "free_cancellation": "Free cancellation", "breakfast": "Breakfast included",
}
RENTAL_TYPES = ("entire home", "cabin", "condo", "villa", "apartment", "cottage", "chalet", "private room")
HOTEL_TYPES = ("hotel", "resort", "boutique hotel", "hostel", "apartment hotel")
CABIN_CLASSES = ("economy", "premium economy", "business", "first")
MODES = ("train", "bus", "flight", "drive")


@dataclass(frozen=True)
class City:
    id: int
    name: str
    country: str
    region: str
    region_code: str
    lat: float
    lon: float
    metro: str  # airport/metro code ("NYC") or "" without an airport
    continent: str
    tags: frozenset[str]
    aliases: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """How suggestion lists show it: "Aspen, Colorado, United States"."""
        if self.region and self.region != self.name:
            return f"{self.name}, {self.region}, {self.country}"
        return f"{self.name}, {self.country}"


@dataclass(frozen=True)
class Airport:
    code: str
    name: str
    city_id: int
    city: str


@dataclass(frozen=True)
class Listing:
    """A property, priced for the dates asked (nightly_price/total are None without dates)."""

    id: int
    city: str
    city_id: int
    name: str
    slug: str
    kind: str  # "hotel" or "rental"
    property_type: str  # hotel types or rental types (RENTAL_TYPES / HOTEL_TYPES)
    brand: str
    stars: int  # hotels: 1-5; rentals: 0
    rating: float  # review score out of 10
    reviews: int
    bedrooms: int
    bathrooms: int
    capacity: int  # guests per room (hotels) or per home (rentals)
    base_price: float
    amenities: dict[str, bool]
    description: str
    address: str
    nightly_price: float | None = None
    total_price: float | None = None
    nights: int = 0
    available: bool = True

    @property
    def rental_type(self) -> str | None:
        return self.property_type if self.kind == "rental" else None

    def facts(self) -> dict[str, Any]:
        """This listing's own attributes in the constraint vocabulary (for a listing/review page)."""
        out: dict[str, Any] = {"location": self.city}
        out.update({k: bool(v) for k, v in self.amenities.items()})
        out["property_type"] = self.property_type
        if self.kind == "rental":
            out["rental_type"] = self.property_type
            out["bedrooms"] = self.bedrooms
        else:
            out["star_rating"] = self.stars
        out["min_rating"] = self.rating
        if self.nightly_price is not None:
            out["max_price"] = self.nightly_price
        return out


@dataclass(frozen=True)
class Flight:
    id: int
    airline: str
    airline_code: str
    number: str
    origin: str  # airport code
    dest: str
    origin_city: str
    dest_city: str
    day: date
    dep_min: int  # minutes after midnight, local
    dur_min: int
    stops: int
    via: str
    price: float  # per passenger, cabin priced

    @property
    def stops_label(self) -> str:
        return "nonstop" if self.stops == 0 else f"{self.stops} stop"

    @property
    def arr_min(self) -> int:
        return self.dep_min + self.dur_min


@dataclass(frozen=True)
class Itinerary:
    """One bookable result: an outbound flight and, on round trips, a return on the same airline."""

    key: str  # "<out_id>" or "<out_id>-<ret_id>"
    out: Flight
    ret: Flight | None
    cabin: str
    passengers: int
    price: float  # per passenger, both legs
    total: float

    @property
    def trip_type(self) -> str:
        return "round-trip" if self.ret else "one-way"

    @property
    def airline(self) -> str | list[str]:
        """The carrier's name; a mixed-carrier round trip gives both names, sorted."""
        names = {self.out.airline, *([self.ret.airline] if self.ret else [])}
        return self.out.airline if len(names) == 1 else sorted(names)

    @property
    def stops(self) -> int:
        return max(self.out.stops, self.ret.stops if self.ret else 0)

    def facts(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "origin": self.out.origin_city, "destination": self.out.dest_city,
            "departure_date": self.out.day.isoformat(), "trip_type": self.trip_type, "cabin_class": self.cabin,
            "passengers": self.passengers, "adults": self.passengers, "airline": self.airline,
            "stops": "nonstop" if self.stops == 0 else f"{self.stops} stop", "max_price": self.price,
        }
        if self.ret:
            out["return_date"] = self.ret.day.isoformat()
        return out


@dataclass(frozen=True)
class BusTrip:
    key: str  # "<trip_id>"
    id: int
    operator: str
    service: str
    origin: str
    dest: str
    origin_id: int
    dest_id: int
    day: date
    dep_min: int
    dur_min: int
    price: float  # per passenger
    passengers: int = 1

    @property
    def total(self) -> float:
        return round(self.price * self.passengers, 2)

    def facts(self) -> dict[str, Any]:
        return {"origin": self.origin, "destination": self.dest, "departure_date": self.day.isoformat(),
                "passengers": self.passengers, "operator": self.operator, "max_price": self.price}


@dataclass(frozen=True)
class RouteOption:
    id: int
    origin: str
    dest: str
    mode: str  # train / bus / flight / drive
    duration_min: int
    price_low: float
    price_high: float
    transfers: int
    carrier: str
    summary: str
    distance_km: int = 0

    def facts(self) -> dict[str, Any]:
        return {"origin": self.origin, "destination": self.dest, "mode": self.mode, "max_price": self.price_low}


@dataclass
class StayQuery:
    """A stay search as the task generator and the pages pose it."""

    city: str
    checkin: date
    checkout: date
    adults: int = 2
    children: int = 0
    rooms: int = 1
    filters: dict[str, Any] = field(default_factory=dict)

    @property
    def guests(self) -> int:
        return self.adults + self.children


def fmt_minutes(m: int) -> str:
    """Clock time "07:45" for minutes after midnight (wrapping past midnight)."""
    m %= 24 * 60
    return f"{m // 60:02d}:{m % 60:02d}"


def fmt_duration(m: int) -> str:
    return f"{m // 60}h {m % 60:02d}m"
