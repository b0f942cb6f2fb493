"""The state oracle: the true semantic state of the page each browser session was last served.

Why: judges are graded, and the benchmark scored, against what the page
really showed, not against what a model read off it. The app records a
`rollwright.schema.PageState` for every HTML page it serves to a request that
carries `X-Rollwright-Session: <id>` (webenv sends it when the caller passes
it in `extra_headers`). Only the last page per session is kept, in a bounded
LRU. Nothing of it is in the page, the accessibility tree, or any URL on the
sites' port: the oracle is served on its own port (127.0.0.1), which no
agent's UrlPolicy allows (it pins the sites' origins, host and port).

Why a key as well: loopback is shared. Every process on the machine, another
run's browsers among them, can open the oracle's port, so the oracle answers
only requests that carry its run's key (`OracleKey`), drawn afresh per
server: the `X-Rollwright-Oracle-Key` header, or HTTP Basic credentials with
the key as password. `SitesServer.oracle_url` carries the key as the URL's
credentials (`http://oracle:KEY@127.0.0.1:PORT`), so whoever is handed that
URL (the episode runners, `--sites ...,oracle=URL`, an operator's curl) can
read it and nobody else can; a request without the key gets 403 with no
login prompt.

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

import base64
import binascii
import hmac
import secrets
import threading
from collections import OrderedDict
from typing import Any
from urllib.parse import quote, urlsplit

from rollwright.schema import PageState

SESSION_HEADER = "x-rollwright-session"
KEY_HEADER = "x-rollwright-oracle-key"
MIN_KEY_CHARS = 24


def new_key() -> str:
    return secrets.token_urlsafe(32)


def check_key(key: str) -> str:
    """A key given by an operator: long enough not to be guessed, and safe inside a URL's credentials."""
    if len(key) < MIN_KEY_CHARS or not all(c.isalnum() or c in "-_." for c in key):
        raise ValueError(f"the oracle key must be at least {MIN_KEY_CHARS} characters of letters, digits, '-', "
                         f"'_' or '.'")
    return key


def key_of(headers: dict[bytes, bytes]) -> str | None:
    """The key a request carries: the key header, or the password of its Basic credentials."""
    if KEY_HEADER.encode() in headers:
        return headers[KEY_HEADER.encode()].decode("latin-1")
    scheme, _, value = headers.get(b"authorization", b"").decode("latin-1").partition(" ")
    if scheme.lower() != "basic":
        return None
    try:
        return base64.b64decode(value.strip(), validate=True).decode("utf-8").partition(":")[2]
    except (binascii.Error, UnicodeDecodeError):
        return None


class OracleKey:
    """ASGI wrapper: every request to the wrapped app must carry `key`, or it is answered 403."""

    def __init__(self, app: Any, key: str):
        self.app, self.key = app, key.encode()

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] in ("http", "websocket"):
            got = key_of(dict(scope.get("headers") or []))
            if got is None or not hmac.compare_digest(got.encode(), self.key):
                if scope["type"] == "websocket":
                    await send({"type": "websocket.close", "code": 1008})
                    return
                body = b'{"error":"this request does not carry the oracle key of this run"}'
                await send({"type": "http.response.start", "status": 403,
                            "headers": [(b"content-type", b"application/json"),
                                        (b"content-length", str(len(body)).encode())]})
                await send({"type": "http.response.body", "body": body})
                return
        await self.app(scope, receive, send)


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
    """Reads the oracle over HTTP (from another process, e.g. a Ray actor). `oracle_url` carries the
    key as its credentials (SitesServer.oracle_url); it is sent as the key header."""

    def __init__(self, oracle_url: str, timeout: float = 5.0):
        u = urlsplit(oracle_url.rstrip("/"))
        self.key = u.password or u.username or ""
        self.oracle_url = u._replace(netloc=u.netloc.rpartition("@")[2]).geturl()
        self.timeout = timeout
        self._client = None

    async def state(self, session_id: str) -> PageState | None:
        """The session's state; None when no page was served to it. Raises HttpError when the oracle
        cannot be read (unreachable, or an answer other than 200 or 404)."""
        from sites.keepalive import HttpError, KeepAliveGet

        if self._client is None:  # kept-alive connections, opened in the loop that reads (sites.keepalive)
            self._client = KeepAliveGet(self.oracle_url, {KEY_HEADER: self.key}, self.timeout)
        status, body = await self._client.get(f"/state/{quote(session_id, safe='')}")
        if status == 404:
            return None
        if status != 200:
            raise HttpError(f"the oracle answered {status} for session {session_id[:80]!r}: {body[:200]!r}")
        return PageState.model_validate_json(body)

    async def aclose(self) -> None:
        if self._client is not None:
            await self._client.aclose()
            self._client = None
