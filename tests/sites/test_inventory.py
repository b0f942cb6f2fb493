"""The seeded inventory: deterministic, relative to "today", and its queries honour what they are asked."""

from __future__ import annotations

import hashlib
import sqlite3
from datetime import date, timedelta

import pytest

from sites.catalog import SITES, sites_selling
from sites.inventory import Inventory, build_inventory
from sites.models import AMENITIES
from tests.sites.conftest import TODAY


def _digest(path, tables=("properties", "blocked", "flights", "bus_trips", "route_options")) -> str:
    db = sqlite3.connect(path)
    h = hashlib.sha256()
    for t in tables:
        for row in db.execute(f"SELECT * FROM {t} ORDER BY rowid"):
            h.update(repr(row).encode())
    db.close()
    return h.hexdigest()


@pytest.fixture(scope="module")
def inv(server) -> Inventory:
    return server.inventory


def test_same_seed_same_data_other_seed_other_data(tmp_path, server):
    a = tmp_path / "a.sqlite"
    build_inventory(a, seed=0, today=TODAY)
    assert _digest(a) == _digest(server.inventory.path)  # a rebuild gives the very same data
    later = TODAY + timedelta(days=100)
    c = tmp_path / "c.sqlite"
    build_inventory(c, seed=1, today=later)
    assert _digest(c) != _digest(a)
    x = Inventory(c)
    assert (x.today, x.seed) == (later, 1)
    first = sqlite3.connect(c).execute("SELECT min(start) FROM blocked").fetchone()[0]
    assert date.fromisoformat(first) >= later  # availability is laid out from "today" on


def test_city_names_aliases_and_codes(inv):
    assert len(inv.cities()) >= 100
    assert {c.country for c in inv.cities()} >= {"United States", "France", "Japan", "Brazil"}
    for text in ("NYC", "New York City", "new york", "JFK", "New York (JFK)", "Manhattan"):
        assert inv.city(text).name == "New York", text
    assert inv.city("Aspen, CO").name == "Aspen"
    assert inv.city("Zürich").name == inv.city("zurich").name == "Zurich"
    assert inv.city("Washington D.C.").name == "Washington"
    assert inv.city("Atlantis") is None
    assert [c.name for c in inv.suggest("par")][:1] == ["Paris"]


def test_stay_search_honours_every_filter(inv):
    d = TODAY + timedelta(days=40)
    for site in ("staylane", "nestaway"):
        base = inv.search_stays(site, "Aspen", d, d + timedelta(3), adults=2)
        assert base and all(inv.is_available(li.id, d, d + timedelta(3)) for li in base)
        for a in AMENITIES:
            got = inv.search_stays(site, "Aspen", d, d + timedelta(3), adults=2, filters={a: True})
            assert all(li.amenities[a] for li in got)
            assert len(got) == sum(li.amenities[a] for li in base)
        cheap = inv.search_stays(site, "Aspen", d, d + timedelta(3), filters={"max_price": 200})
        assert all(li.nightly_price <= 200 for li in cheap)
        by_price = inv.search_stays(site, "Aspen", d, d + timedelta(3), sort="price")
        assert [li.nightly_price for li in by_price] == sorted(li.nightly_price for li in by_price)


def test_big_groups_need_big_places(inv):
    d = TODAY + timedelta(days=40)
    for li in inv.search_stays("nestaway", "Aspen", d, d + timedelta(2), adults=8):
        assert li.capacity >= 8


def test_each_site_lists_only_its_vertical(inv):
    d = TODAY + timedelta(days=40)
    for spec in sites_selling("stays"):
        items = inv.search_stays(spec.name, "New York", d, d + timedelta(2))
        kinds = {li.kind for li in items}
        if spec.vertical == "vacation_rental":
            assert kinds <= {"rental"}
        else:
            assert kinds <= {"hotel"}
        if spec.vertical == "hotel_chain":
            assert items and all(li.brand.startswith(spec.brand) for li in items)


def test_blocked_dates_are_not_offered(inv):
    db = sqlite3.connect(inv.path)
    pid, start, end = db.execute("SELECT property_id, start, end FROM blocked LIMIT 1").fetchone()
    li = inv.listing(pid)
    ci = date.fromisoformat(start)
    site = inv.listing_sites(pid)[0]
    got = inv.search_stays(site, li.city, ci, ci + timedelta(1), adults=1)
    assert pid not in {x.id for x in got}
    assert inv.listing(pid, ci, ci + timedelta(1)).available is False


def test_flights_round_trip_and_filters(inv):
    d = TODAY + timedelta(days=30)
    its = inv.search_flights("skyscout", "NYC", "Los Angeles", d, d + timedelta(4), passengers=2, cabin="business")
    assert its and all(i.ret and i.total == round(i.price * 2, 2) for i in its)
    one = its[0].out.airline
    only = inv.search_flights("skyscout", "NYC", "Los Angeles", d, d + timedelta(4), filters={"airline": one})
    assert all(i.out.airline == i.ret.airline == one == i.facts()["airline"] for i in only)
    assert [i.price for i in its] == sorted(i.price for i in its)
    eco = inv.search_flights("skyscout", "NYC", "Los Angeles", d, d + timedelta(4), cabin="economy")
    assert min(i.price for i in eco) < min(i.price for i in its)
    nonstop = inv.search_flights("skyscout", "NYC", "LAX", d, filters={"stops": 0})
    assert nonstop and all(i.stops == 0 and i.out.dest == "LAX" for i in nonstop)
    jfk = inv.search_flights("skyscout", "JFK", "LAX", d)
    assert jfk and all(i.out.origin == "JFK" for i in jfk)
    for spec in sites_selling("flights"):
        assert inv.search_flights(spec.name, "Paris", "Tokyo", d), spec.name


def test_buses_and_routes(inv):
    d = TODAY + timedelta(days=10)
    trips = inv.search_buses("New York", "Boston", d, 2)
    assert trips and all(t.day == d and t.passengers == 2 for t in trips)
    op = trips[0].operator
    assert all(t.operator == op for t in inv.search_buses("New York", "Boston", d, filters={"operator": op}))
    modes = {r.mode for r in inv.routes("Paris", "London")}
    assert modes >= {"train", "flight", "drive"}
    assert {r.mode for r in inv.routes("Honolulu", "Los Angeles")} == {"flight"}


def test_catalog_mix():
    from collections import Counter

    assert len(SITES) == 20 and len({s.host for s in SITES}) == 20
    assert Counter(s.vertical for s in SITES) == {"hotel_aggregator": 3, "hotel_chain": 3, "vacation_rental": 7,
                                                   "flights": 5, "route_finder": 1, "bus": 1}
    assert sum("stays" in s.sells for s in SITES if s.vertical == "flights") == 2
    from rollwright.schema import CONSTRAINT_KINDS

    for s in SITES:
        assert s.constraints <= set(CONSTRAINT_KINDS), s.name
        assert set(s.filters) <= s.constraints, s.name


def test_items_exist_only_on_days_they_run(inv):
    db = sqlite3.connect(inv.path)
    fid, mask = db.execute("SELECT id, days_mask FROM flights WHERE days_mask != 127 LIMIT 1").fetchone()
    off = next(TODAY + timedelta(i) for i in range(7) if not mask & (1 << (TODAY + timedelta(i)).weekday()))
    on = next(TODAY + timedelta(i) for i in range(7) if mask & (1 << (TODAY + timedelta(i)).weekday()))
    assert inv.itinerary(str(fid), off) is None and inv.itinerary(str(fid), on).out.id == fid
    tid, tmask = db.execute("SELECT id, days_mask FROM bus_trips WHERE days_mask != 127 LIMIT 1").fetchone()
    off = next(TODAY + timedelta(i) for i in range(7) if not tmask & (1 << (TODAY + timedelta(i)).weekday()))
    assert inv.bus_trip(tid, off) is None


def test_a_return_must_fly_back(inv):
    d = TODAY + timedelta(days=30)
    it = inv.search_flights("wingfinder", "NYC", "LAX", d, d + timedelta(3))[0]
    assert inv.itinerary(it.key, d, d + timedelta(3)) is not None
    out_only = inv.search_flights("wingfinder", "NYC", "LAX", d + timedelta(3))[0]
    assert inv.itinerary(f"{it.out.id}-{out_only.out.id}", d, d + timedelta(3)) is None
