"""The 20 real booking websites of the BookingArena benchmark, and seed tasks for prompting.

Why here: LLM task generation (the method's stage 1) runs per website and
needs each site's start URL and what it sells, so the prompt can ask for
tasks that fit. The seed tasks are our own, written for illustration; their
dates are placeholders filled from the current date when a prompt is built.
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from urllib.parse import urlparse

from tasks.dates import add_months, words


@dataclass(frozen=True)
class RealSite:
    name: str
    url: str
    vertical: str  # "stays", "rentals", "hotel chain", "flights", "routes", "bus"
    sells: str  # a phrase for the prompt: what a visitor can find there

    @property
    def host(self) -> str:
        return urlparse(self.url).netloc


REAL_SITES: list[RealSite] = [
    RealSite("trivago", "https://www.trivago.com/", "stays", "hotel price comparison across booking sites"),
    RealSite("homeaway", "https://www.homeaway.com/", "rentals", "vacation homes and cabins to rent"),
    RealSite("google flights", "https://www.google.com/travel/flights", "flights", "flight search and fare comparison"),
    RealSite("vrbo", "https://www.vrbo.com/", "rentals", "whole vacation homes to rent"),
    RealSite("rome2rio", "https://www.rome2rio.com/", "routes", "ways to travel between two places by train, bus, plane or car"),
    RealSite("orbitz", "https://www.orbitz.com/", "stays", "flights, hotels and rental cars"),
    RealSite("hilton", "https://www.hilton.com/", "hotel chain", "rooms at the chain's own hotels"),
    RealSite("booking", "https://www.booking.com/", "stays", "hotels, apartments and other stays"),
    RealSite("airbnb", "https://www.airbnb.com/", "rentals", "homes and rooms hosted by people"),
    RealSite("travelocity", "https://www.travelocity.com/", "stays", "flights, hotels and packages"),
    RealSite("plumguide", "https://www.plumguide.com/", "rentals", "hand-picked holiday homes"),
    RealSite("ihg", "https://www.ihg.com/", "hotel chain", "rooms at the group's hotel brands"),
    RealSite("hotels.com", "https://www.hotels.com/", "stays", "hotels and other stays"),
    RealSite("vacasa", "https://www.vacasa.com/", "rentals", "professionally managed vacation rentals"),
    RealSite("sonder", "https://www.sonder.com/", "rentals", "apartment-style stays in cities"),
    RealSite("redawning", "https://www.redawning.com/", "rentals", "vacation rentals"),
    RealSite("radissonhotels", "https://www.radissonhotels.com/", "hotel chain", "rooms at the group's hotels"),
    RealSite("momondo", "https://www.momondo.com/", "flights", "flight, hotel and car search"),
    RealSite("megabus", "https://us.megabus.com/", "bus", "intercity bus tickets"),
    RealSite("kayak", "https://www.kayak.com/", "flights", "flight, hotel and car search"),
]

START_URLS: list[str] = [s.url for s in REAL_SITES]


def find_site(key: str) -> RealSite | None:
    """A real site by name, host or URL ("kayak", "www.kayak.com", "https://www.kayak.com/")."""
    k = key.strip().lower().rstrip("/")
    host = urlparse(k).netloc if "://" in k else k
    for s in REAL_SITES:
        if k == s.name or host == s.host or host == s.host.removeprefix("www.") or k == s.url.rstrip("/"):
            return s
    return None


def site_for_url(url: str) -> RealSite:
    """The known site for `url`, or an unlisted one described only by its host."""
    found = find_site(url)
    if found:
        return found
    host = urlparse(url if "://" in url else f"https://{url}").netloc or url
    return RealSite(host, url if "://" in url else f"https://{url}/", "other", "what its pages offer")


# Seed tasks by vertical and difficulty. {d1}/{d2}: two dates a few days apart, 1-4 months ahead.
_SEEDS: dict[str, dict[str, list[str]]] = {
    "stays": {
        "easy": ["Look for hotels in Lisbon from {d1} to {d2} for two adults."],
        "medium": ["Find a hotel in Chicago with free breakfast from {d1} to {d2} for 3 guests and open its page."],
        "hard": ["Find a 4-star hotel in Rome with a pool and free cancellation, rated 8 or more, from {d1} to {d2}, "
                 "for 2 adults and 1 child in one room, under $250 a night, and open its booking page."],
    },
    "rentals": {
        "easy": ["Search for vacation homes in Aspen from {d1} to {d2} for 4 guests."],
        "medium": ["Find a pet-friendly cabin near Lake Tahoe from {d1} to {d2} for 5 guests and open the listing."],
        "hard": ["Find an entire home in Asheville with at least 3 bedrooms, a hot tub and a kitchen, from {d1} to {d2} "
                 "for 6 guests with a dog, under $400 a night, and go to its reservation page."],
    },
    "hotel chain": {
        "easy": ["Check room availability at the chain's hotels in Boston from {d1} to {d2}."],
        "medium": ["Find one of the chain's hotels in Denver for 2 adults from {d1} to {d2} and pick a room."],
        "hard": ["Find a pet-friendly hotel of the chain in New Orleans with parking, from {d1} to {d2}, for 3 adults, "
                 "choose a room with two beds and stop on the page that asks for guest details."],
    },
    "flights": {
        "easy": ["Search for one-way flights from Seattle to Denver on {d1}."],
        "medium": ["Find round-trip flights from Boston to Miami leaving {d1} and returning {d2} for 2 adults, nonstop only."],
        "hard": ["Find a round-trip business-class flight from New York to London, leaving {d1} and returning {d2}, for "
                 "2 adults, at most one stop, under $3,000 per person, and select the cheapest option."],
    },
    "routes": {
        "easy": ["Find ways to get from Paris to Brussels."],
        "medium": ["Compare train and bus options from Madrid to Barcelona on {d1}."],
        "hard": ["Find the cheapest bus route from Milan to Venice on {d1} for 2 people and open its details."],
    },
    "bus": {
        "easy": ["Search for buses from New York to Philadelphia on {d1}."],
        "medium": ["Find a bus from Chicago to Milwaukee on {d1} for 2 passengers leaving in the morning."],
        "hard": ["Find the cheapest bus from Los Angeles to Las Vegas on {d1} for 3 passengers, under $40 each, and "
                 "select it to reach the passenger details page."],
    },
}


def seed_examples(site: RealSite, today: dt.date) -> dict[str, list[str]]:
    """Seed tasks for the site's vertical (stays when unknown), dated from `today`."""
    d1 = add_months(today, 2)
    d2 = d1 + dt.timedelta(days=3)
    seeds = _SEEDS.get(site.vertical, _SEEDS["stays"])
    return {k: [s.format(d1=words(d1), d2=words(d2)) for s in v] for k, v in seeds.items()}
