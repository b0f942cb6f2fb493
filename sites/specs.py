"""The 20 offline booking sites: who they are, what they sell, and how their pages behave.

Why a catalog: the app renders every site from a few page families (stays,
flights, bus, routes) and reads everything that makes a site itself from its
`SiteSpec`: its widgets (date entry, guests, location), where it keeps search
state in the URL (`url_style`, see `sites.urlstate`), its filters, look and
wording. The task generator reads the same specs to know which constraints a
site can express (`constraints`, names from `rollwright.schema.CONSTRAINT_KINDS`).

Mix (mirrors the paper's with names of our own): 3 hotel aggregators, 3 hotel
chains, 7 vacation-rental sites, 5 flight search sites (two also sell stays),
1 multimodal route finder, 1 bus operator.

Widget kinds:
- date_widget: "calendar" (one-month grid), "calendar2" (two-month grid),
  "selects" (month and day selects), "typed_iso" (YYYY-MM-DD), "typed_us"
  (MM/DD/YYYY), "typed_eu" (DD/MM/YYYY).
- guest_widget: "popover" (steppers in a popover with Done), "stepper"
  (inline steppers), "selects".
- location_widget: "pick" (autocomplete; a suggestion must be picked),
  "suggest" (autocomplete; typed text accepted too), "text" (free text).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Vertical = Literal["hotel_aggregator", "hotel_chain", "vacation_rental", "flights", "route_finder", "bus"]

_STAY_BASE = frozenset({"location", "start_date", "end_date", "guests", "adults", "made_selection", "max_price"})
HOTEL_FILTERS = ("free_cancellation", "breakfast", "pool", "wifi", "parking", "pet_friendly")
RENTAL_FILTERS = ("pet_friendly", "pool", "hot_tub", "kitchen", "wifi", "parking", "ski_in_out", "free_cancellation")
FLIGHT_BASE = frozenset(
    {"origin", "destination", "departure_date", "return_date", "passengers", "adults", "trip_type", "cabin_class",
     "stops", "airline", "max_price", "made_selection"}
)


@dataclass(frozen=True)
class Theme:
    """The look: CSS custom properties and the layout options the templates switch on.

    `layout` places the results filters (a sidebar, a row of chips, a bar above the results, or a dialog a
    "Filters" button opens); `form_at` places the home page's search form (a hero, a sidebar beside the page's
    other content, or a bar across the top). The defaults are the hand-made sites' look."""

    primary: str
    accent: str
    bg: str = "#ffffff"
    text: str = "#1d1d1f"
    font: str = "system-ui, sans-serif"
    radius: str = "8px"
    layout: Literal["sidebar", "chips", "topbar", "modal"] = "sidebar"
    form_at: Literal["hero", "sidebar", "topbar"] = "hero"
    gap: str = "1rem"  # spacing between controls
    size: str = "16px"  # base font size
    header: str = ""  # header background ("" = the primary colour)


@dataclass(frozen=True)
class SiteSpec:
    name: str
    title: str
    vertical: Vertical
    host: str
    sells: frozenset[str]
    constraints: frozenset[str]
    date_widget: str
    guest_widget: str
    location_widget: str
    url_style: str  # main product's URL style (sites.urlstate)
    theme: Theme
    tagline: str
    stays_url_style: str = ""  # for flight sites that also sell stays
    filters: tuple[str, ...] = ()  # amenity filters offered on results
    children_ages: bool = False
    pets: bool = False
    page_size: int = 10
    brand: str = ""  # hotel chains: the parent brand whose hotels it sells
    search_label: str = "Search"
    signin_nag: bool = False
    bot_weight: float = 1.0  # multiplies the server's bot-check rate (flight meta-search: higher)
    extra: dict = field(default_factory=dict)
    # ---- what site variants (sites.variants) set; the hand-made sites keep the defaults
    stock: str = ""  # the hand-made site whose inventory this site sells ("": its own)
    locale: str = "en-US"  # sites.locales: currency, number and date formats
    words: dict = field(default_factory=dict)  # wording: key -> text, read with `say`
    more_button: bool = False  # results grow with "Show more" instead of pages
    cookie_rate: float = 1.0  # chance a new visitor is shown the cookie banner
    nag_rate: float = 1.0  # chance a results page opens the sign-in modal (where signin_nag)
    variant: tuple[int, int] | None = None  # (seed, index) of a generated site

    @property
    def product(self) -> str:
        """The main product: "stays", "flights", "bus" or "routes"."""
        return {"flights": "flights", "route_finder": "routes", "bus": "bus"}.get(self.vertical, "stays")

    @property
    def inventory_site(self) -> str:
        """The name the inventory knows this site's stock by."""
        return self.stock or self.name

    def say(self, key: str, default: str) -> str:
        """This site's wording for `key` (a label, a button, a heading), or the hand-made sites' `default`."""
        return self.words.get(key, default)


def _stays(filters: tuple[str, ...], *more: str) -> frozenset[str]:
    return _STAY_BASE | set(filters) | set(more)


SITES: list[SiteSpec] = [
    # ---- hotel aggregators / OTAs
    SiteSpec("staylane", "StayLane", "hotel_aggregator", "staylane.test", frozenset({"stays"}),
             _stays(HOTEL_FILTERS, "children", "rooms", "star_rating", "min_rating", "property_type"),
             "calendar2", "popover", "pick", "ota_query", Theme("#0b3d91", "#febb02", layout="sidebar"),
             "Rooms everywhere, prices you can compare.", filters=HOTEL_FILTERS, children_ages=True,
             search_label="Search stays"),
    SiteSpec("roomhopper", "RoomHopper", "hotel_aggregator", "roomhopper.test", frozenset({"stays"}),
             _stays(HOTEL_FILTERS, "children", "rooms", "star_rating", "min_rating"),
             "calendar", "selects", "suggest", "ota_camel", Theme("#c8102e", "#1f1f5c", font="Georgia, serif",
                                                                    layout="topbar"),
             "Hop into a better room tonight.", filters=HOTEL_FILTERS, children_ages=True, signin_nag=True),
    SiteSpec("trivista", "Trivista", "hotel_aggregator", "trivista.test", frozenset({"stays"}),
             _stays(("free_cancellation", "breakfast", "pool", "wifi", "parking"), "rooms", "star_rating",
                    "min_rating"),
             "typed_eu", "stepper", "text", "opaque_stays", Theme("#007fad", "#f48f00", radius="2px", layout="chips"),
             "One search, every hotel site.", filters=("free_cancellation", "breakfast", "pool", "wifi", "parking"),
             search_label="Compare prices"),
    # ---- hotel chains
    SiteSpec("marlowe", "Marlowe Hotels & Resorts", "hotel_chain", "marlowehotels.test", frozenset({"stays"}),
             _stays(("pool", "pet_friendly", "breakfast", "free_cancellation"), "rooms"),
             "selects", "selects", "text", "chain_find", Theme("#002c51", "#b8975a", font="'Times New Roman', serif"),
             "Stay with intention.", filters=("pool", "pet_friendly", "breakfast", "free_cancellation"),
             brand="Marlowe", search_label="Find a hotel"),
    SiteSpec("harborline", "Harborline Hotels", "hotel_chain", "harborlinehotels.test", frozenset({"stays"}),
             _stays(("pool", "parking", "wifi", "pet_friendly"), "children", "rooms"),
             "typed_us", "popover", "pick", "chain_path", Theme("#00573f", "#e2b13c", radius="0px", layout="topbar"),
             "Harbour-side comfort in 40 cities.", filters=("pool", "parking", "wifi", "pet_friendly"),
             brand="Harborline", search_label="Check availability", signin_nag=True),
    SiteSpec("kestrel", "Kestrel Inns", "hotel_chain", "kestrelinns.test", frozenset({"stays"}),
             _stays(("breakfast", "parking", "wifi", "pool"), "rooms"),
             "calendar", "selects", "suggest", "chain_query", Theme("#5b2c83", "#f2c14e", layout="chips"),
             "Simple rooms, friendly prices.", filters=("breakfast", "parking", "wifi", "pool"), brand="Kestrel"),
    # ---- vacation rentals
    SiteSpec("nestaway", "Nestaway", "vacation_rental", "nestaway.test", frozenset({"stays"}),
             _stays(RENTAL_FILTERS, "children", "bedrooms", "rental_type", "min_rating"),
             "calendar2", "popover", "pick", "rental_path", Theme("#ff385c", "#222222", radius="12px", layout="chips"),
             "Homes that feel like yours.", filters=RENTAL_FILTERS, pets=True, signin_nag=True),
    SiteSpec("cabinly", "Cabinly", "vacation_rental", "cabinly.test", frozenset({"stays"}),
             _stays(("pet_friendly", "hot_tub", "kitchen", "wifi", "parking", "ski_in_out"), "children", "bedrooms",
                    "rental_type"),
             "calendar", "stepper", "suggest", "rental_query", Theme("#245abc", "#0e2c5c", layout="sidebar"),
             "Cabins, cottages and lake houses.", filters=("pet_friendly", "hot_tub", "kitchen", "wifi", "parking",
                                                           "ski_in_out"), pets=True),
    SiteSpec("keyhaven", "KeyHaven", "vacation_rental", "keyhaven.test", frozenset({"stays"}),
             _stays(("pet_friendly", "hot_tub", "pool", "ski_in_out"), "bedrooms"),
             "typed_us", "selects", "text", "managed_us", Theme("#1d3c34", "#dba21c", font="Verdana, sans-serif"),
             "Professionally managed vacation homes.", filters=("pet_friendly", "hot_tub", "pool", "ski_in_out")),
    SiteSpec("dwellcove", "DwellCove", "vacation_rental", "dwellcove.test", frozenset({"stays"}),
             _stays(("pool", "kitchen", "wifi", "pet_friendly", "parking"), "bedrooms", "rental_type"),
             "selects", "popover", "suggest", "rental_slug", Theme("#006d77", "#e29578", radius="16px", layout="topbar"),
             "Coastal homes and city flats.", filters=("pool", "kitchen", "wifi", "pet_friendly", "parking")),
    SiteSpec("hearthstay", "HearthStay", "vacation_rental", "hearthstay.test", frozenset({"stays"}),
             _stays(("hot_tub", "kitchen", "pet_friendly", "ski_in_out", "free_cancellation"), "children", "bedrooms",
                    "rental_type", "min_rating"),
             "calendar2", "popover", "pick", "rental_range", Theme("#8c2f39", "#fcb9b2", layout="sidebar"),
             "Warm places for long weekends.", filters=("hot_tub", "kitchen", "pet_friendly", "ski_in_out",
                                                         "free_cancellation"), children_ages=True),
    SiteSpec("lodgely", "Lodgely", "vacation_rental", "lodgely.test", frozenset({"stays"}),
             _stays(("pool", "hot_tub", "wifi", "kitchen", "parking"), "bedrooms", "rental_type"),
             "typed_iso", "stepper", "text", "rental_datepath", Theme("#3a5a40", "#a3b18a", font="Trebuchet MS, sans-serif",
                                                                    layout="chips"),
             "Lodges, chalets and everything between.", filters=("pool", "hot_tub", "wifi", "kitchen", "parking")),
    SiteSpec("villaroam", "VillaRoam", "vacation_rental", "villaroam.test", frozenset({"stays"}),
             _stays(("pool", "wifi", "kitchen", "pet_friendly", "free_cancellation"), "bedrooms", "rental_type",
                    "min_rating"),
             "selects", "selects", "suggest", "rental_short", Theme("#b5651d", "#2e4057", radius="4px", layout="sidebar"),
             "Villas in the sun.", filters=("pool", "wifi", "kitchen", "pet_friendly", "free_cancellation")),
    # ---- flights
    SiteSpec("skyscout", "SkyScout", "flights", "skyscout.test", frozenset({"flights", "stays"}),
             FLIGHT_BASE | _stays(("free_cancellation", "pool", "wifi", "parking"), "star_rating"),
             "calendar2", "popover", "pick", "flight_path", Theme("#ff690f", "#1a1a1a", layout="sidebar"),
             "Search hundreds of travel sites at once.", stays_url_style="ota_camel",
             filters=("free_cancellation", "pool", "wifi", "parking"), bot_weight=3.0),
    SiteSpec("farepilot", "FarePilot", "flights", "farepilot.test", frozenset({"flights", "stays"}),
             FLIGHT_BASE | _stays(("free_cancellation", "breakfast", "pool"), "rooms"),
             "typed_us", "selects", "suggest", "flight_legs", Theme("#1e243a", "#ffc94d", layout="topbar"),
             "Flights and hotels, bundled or not.", stays_url_style="ota_query",
             filters=("free_cancellation", "breakfast", "pool"), signin_nag=True),
    SiteSpec("jetcompare", "JetCompare", "flights", "jetcompare.test", frozenset({"flights"}), FLIGHT_BASE,
             "calendar", "stepper", "text", "flight_opaque", Theme("#1a73e8", "#188038", radius="20px", layout="chips"),
             "Track and compare fares.", bot_weight=2.0),
    SiteSpec("wingfinder", "WingFinder", "flights", "wingfinder.test", frozenset({"flights"}), FLIGHT_BASE,
             "selects", "popover", "suggest", "flight_query", Theme("#00a698", "#05203c", layout="sidebar"),
             "Cheap flights, found fast.", bot_weight=2.0),
    SiteSpec("aerodeal", "AeroDeal", "flights", "aerodeal.test", frozenset({"flights"}), FLIGHT_BASE,
             "typed_eu", "stepper", "pick", "flight_slash", Theme("#d7263d", "#1b998b", font="Arial, sans-serif",
                                                                  layout="topbar"),
             "Fares without the fuss."),
    # ---- ground
    SiteSpec("wayfarely", "Wayfarely", "route_finder", "wayfarely.test", frozenset({"routes"}),
             frozenset({"origin", "destination", "mode", "max_price", "made_selection"}),
             "typed_iso", "selects", "suggest", "route_map", Theme("#2d3e50", "#1abc9c", layout="topbar"),
             "Get anywhere, by anything."),
    SiteSpec("coachrider", "CoachRider", "bus", "coachrider.test", frozenset({"bus"}),
             frozenset({"origin", "destination", "departure_date", "passengers", "operator", "max_price",
                        "made_selection"}),
             "calendar", "stepper", "pick", "bus_ids", Theme("#0067b1", "#ffd200", layout="sidebar"),
             "Low fares between great cities."),
]
