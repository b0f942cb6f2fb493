"""The state oracle: the true semantic state of the page each browser session was last served.

Why: judges are graded, and the benchmark scored, against what the page
really showed, not against what a model read off it. The app records a
`rollwright.schema.PageState` for every HTML page it serves to a request that
carries `X-Rollwright-Session: <id>` (webenv sends it when the caller passes
it in `extra_headers`). Only the last page per session is kept, in a bounded
LRU. Nothing of it is in the page, the accessibility tree, or any URL on the
sites' port: the oracle is served on its own port (127.0.0.1), which no
agent's UrlPolicy allows.

Semantics of `PageState` (the judge matches constraints against these):
- `site`: the site name (catalog); `kind`: "home", "results", "listing",
  "review", "botcheck", "error" (404 / 500 pages) or "other"; `url_path`: the
  path and query served.
- `facts` is keyed by `rollwright.schema.CONSTRAINT_KINDS` names and says what
  the page currently reflects:
  * home / botcheck / error: {"made_selection": False} only (a home page
    reflects no submitted search, whatever its form was prefilled with).
  * results: the search parameters and the filters applied. Stays:
    location (canonical city name), start_date, end_date (ISO), guests
    (adults + children), adults, children, rooms, and, when applied, each
    amenity filter -> True (not applied: absent), rental_type /
    property_type (lower case), bedrooms (minimum), min_rating (review score
    bound, out of 10), star_rating (minimum stars), max_price (nightly
    bound). Flights: origin, destination (canonical city names),
    departure_date, return_date (round trips), trip_type ("one-way" /
    "round-trip"), passengers, adults, cabin_class, and when filtered: stops
    ("nonstop" / "1 stop": the most stops allowed), airline (the name when
    one airline is chosen, the sorted list of names when several),
    max_price (per ticket). Buses:
    origin, destination, departure_date, passengers, operator (when
    filtered), max_price. Routes: origin, destination, mode (when one mode
    is filtered).
  * listing / review: the search parameters carried (dates, guests,
    passengers, cabin) plus the item's own attributes: for a stay every
    amenity True/False, rental_type (rentals), property_type, bedrooms,
    star_rating (hotels: its stars), min_rating (its review score),
    max_price (its nightly price for the dates); for a flight itinerary its
    airline (both names, sorted, on a mixed-carrier round trip), stops, price per passenger (max_price), trip_type, dates; for a
    bus trip its operator, date and fare; for a route option its mode and
    lowest price. `listing` holds the item's full record (id, name, ...).
  * made_selection: True on listing and review pages only, False elsewhere.
"""

from __future__ import annotations

import threading
from collections import OrderedDict

from rollwright.schema import PageState

SESSION_HEADER = "x-rollwright-session"


class OracleStore:
    """Last PageState per session id, bounded (least recently updated sessions dropped first)."""

    def __init__(self, max_sessions: int = 4096):
        self.max_sessions = max_sessions
        self._d: OrderedDict[str, PageState] = OrderedDict()
        self._lock = threading.Lock()

    def put(self, session_id: str, state: PageState) -> None:
        with self._lock:
            self._d[session_id] = state
            self._d.move_to_end(session_id)
            while len(self._d) > self.max_sessions:
                self._d.popitem(last=False)

    def get(self, session_id: str) -> PageState | None:
        with self._lock:
            return self._d.get(session_id)

    def forget(self, session_id: str) -> None:
        with self._lock:
            self._d.pop(session_id, None)

    def __len__(self) -> int:
        return len(self._d)


class OracleClient:
    """Reads the oracle over HTTP (from another process, e.g. a Ray actor)."""

    def __init__(self, oracle_url: str, timeout: float = 5.0):
        self.oracle_url = oracle_url.rstrip("/")
        self.timeout = timeout
        self._client = None

    async def state(self, session_id: str) -> PageState | None:
        import httpx

        if self._client is None:
            self._client = httpx.AsyncClient(timeout=self.timeout)
        r = await self._client.get(f"{self.oracle_url}/state/{session_id}")
        if r.status_code == 404:
            return None
        r.raise_for_status()
        return PageState.model_validate_json(r.content)

    async def aclose(self) -> None:
        if self._client is not None:
            await self._client.aclose()
            self._client = None
