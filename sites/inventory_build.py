"""Generate the inventory database from a seed and a "today".

Why generated: tasks must stay valid over time, so availability and prices
are laid out relative to `today` (a horizon of HORIZON_DAYS from it), and a
rebuild with the same (seed, today) gives the same bytes of data, so a task
written against it stays true. Deterministic per city/airport pair: each
draws from its own `random.Random` keyed by seed and ids, never from global
state. The builder takes well under the "few seconds" budget.

Tables: meta, cities, aliases, airports, airlines, properties (with a bitmask
of the sites that list each), blocked (booked date ranges per property),
flights (schedules; prices by date are computed in `sites.pricing`),
bus_trips, route_options.
"""

from __future__ import annotations

import json
import random
import sqlite3
from datetime import date, timedelta
from pathlib import Path

from sites.geo import norm, slugify
from sites.geo_data import city_rows
from sites.names import airline_table, hotel_name, rental_name
from sites.specs import SITES
from sites.transport_build import bus_rows, flight_rows, route_rows

VERSION = 5
HORIZON_DAYS = 400
SITE_BIT = {s.name: 1 << i for i, s in enumerate(SITES)}

_SCHEMA = """
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE cities(id INTEGER PRIMARY KEY, name TEXT, country TEXT, region TEXT, region_code TEXT, lat REAL,
  lon REAL, metro TEXT, continent TEXT, tags TEXT, aliases TEXT);
CREATE TABLE aliases(norm TEXT PRIMARY KEY, city_id INTEGER);
CREATE TABLE airports(code TEXT PRIMARY KEY, name TEXT, city_id INTEGER, main INTEGER);
CREATE TABLE airlines(code TEXT PRIMARY KEY, name TEXT, region TEXT, budget INTEGER);
CREATE TABLE properties(id INTEGER PRIMARY KEY, city_id INTEGER, name TEXT, slug TEXT, kind TEXT,
  property_type TEXT, brand TEXT, chain TEXT, stars INTEGER, rating REAL, reviews INTEGER, bedrooms INTEGER,
  bathrooms INTEGER, capacity INTEGER, base_price REAL, amenities TEXT, description TEXT, address TEXT,
  sites INTEGER);
CREATE INDEX prop_city ON properties(city_id);
CREATE TABLE blocked(property_id INTEGER, start TEXT, end TEXT);
CREATE INDEX blocked_prop ON blocked(property_id);
CREATE TABLE flights(id INTEGER PRIMARY KEY, airline TEXT, number TEXT, origin TEXT, dest TEXT, dep_min INTEGER,
  dur_min INTEGER, stops INTEGER, via TEXT, days_mask INTEGER, base_price REAL, has_first INTEGER, sites INTEGER);
CREATE INDEX flights_od ON flights(origin, dest);
CREATE TABLE bus_trips(id INTEGER PRIMARY KEY, origin_id INTEGER, dest_id INTEGER, operator TEXT, service TEXT,
  dep_min INTEGER, dur_min INTEGER, base_price REAL, days_mask INTEGER);
CREATE INDEX bus_od ON bus_trips(origin_id, dest_id);
CREATE TABLE route_options(id INTEGER PRIMARY KEY, origin_id INTEGER, dest_id INTEGER, mode TEXT,
  duration_min INTEGER, price_low REAL, price_high REAL, transfers INTEGER, carrier TEXT, summary TEXT,
  distance_km INTEGER);
CREATE INDEX routes_od ON route_options(origin_id, dest_id);
"""


def _rng(seed: int, *keys: object) -> random.Random:
    return random.Random(f"{seed}:" + ":".join(map(str, keys)))


def _cost_factor(c: dict) -> float:
    t = c["tags"]
    f = 1.0 + 0.35 * ("ski" in t) + 0.2 * ("beach" in t)
    if c["country"] in {"Switzerland", "Norway", "Iceland", "United Kingdom", "Denmark"}:
        f *= 1.3
    if c["continent"] in {"sea", "af", "sa", "id"} or c["country"] in {"Mexico", "Hungary", "Poland", "Turkey"}:
        f *= 0.6
    return f


def _hotels(seed: int, c: dict, start_id: int) -> list[tuple]:
    r = _rng(seed, "hotels", c["id"])
    big = "city" in c["tags"]
    chains = [("Marlowe", ["Marlowe Grand", "Marlowe Suites", "Marlowe Express"]),
              ("Harborline", ["Harborline", "Harborline Bay Suites"]),
              ("Kestrel", ["Kestrel Inn", "Kestrel Inn & Suites"])]
    chain_for = {}
    for chain, brands in chains:
        if r.random() < (0.85 if big else 0.45):
            for _ in range(r.randint(2, 4) if big else 1):
                chain_for[len(chain_for)] = (chain, r.choice(brands))
    n = (r.randint(10, 14) if big else r.randint(5, 8)) + len(chain_for)
    rows, used = [], set()
    for i in range(n):
        chain, brand = chain_for.get(i, ("", ""))
        ptype = "hotel" if chain else r.choices(
            ["hotel", "resort", "boutique hotel", "hostel", "apartment hotel"], [6, 1 + 2 * ("beach" in c["tags"]), 2, 1, 1])[0]
        stars = {"hostel": 2, "resort": r.choice([4, 5])}.get(ptype, r.choices([2, 3, 4, 5], [1, 4, 4, 2])[0])
        if brand == "Marlowe Grand":
            stars = 5
        name = hotel_name(r, c["name"], brand, ptype, used)
        pid = start_id + i
        am = {
            "wifi": r.random() < 0.92, "parking": r.random() < (0.75 if not big else 0.5),
            "pool": r.random() < (0.35 + 0.3 * ("beach" in c["tags"]) + 0.1 * (stars >= 4)),
            "pet_friendly": r.random() < 0.3, "breakfast": r.random() < 0.45,
            "free_cancellation": r.random() < 0.6, "kitchen": ptype == "apartment hotel" or r.random() < 0.05,
            "hot_tub": r.random() < (0.1 + 0.3 * ("ski" in c["tags"])),
            "ski_in_out": "ski" in c["tags"] and r.random() < 0.3,
        }
        rating = round(min(9.8, max(5.8, r.gauss(7.6 + 0.35 * (stars - 3), 0.7))), 1)
        price = round((35 + 38 * stars) * _cost_factor(c) * r.uniform(0.8, 1.3) * (0.5 if ptype == "hostel" else 1))
        cap = r.choice([2, 2, 3, 4])
        sites = 0
        for s, p in (("staylane", 0.9), ("roomhopper", 0.8), ("trivista", 0.95), ("skyscout", 0.6), ("farepilot", 0.6)):
            if r.random() < p:
                sites |= SITE_BIT[s]
        if chain:
            sites |= SITE_BIT[chain.lower()]
        desc = f"A {stars}-star {ptype} in {c['name']}" + (f", part of {chain}" if chain else "") + "."
        addr = f"{r.randint(1, 400)} {r.choice(['Harbor', 'Main', 'Park', 'Station', 'Market', 'River'])} Street, {c['name']}"
        rows.append((pid, c["id"], name, f"{slugify(name)}-{pid}", "hotel", ptype, brand, chain, stars, rating,
                     r.randint(20, 4000), 1, 1, cap, price, json.dumps(am), desc, addr, sites))
    return rows


def _rentals(seed: int, c: dict, start_id: int) -> list[tuple]:
    r = _rng(seed, "rentals", c["id"])
    t = c["tags"]
    n = r.randint(18, 26) if t & {"ski", "beach", "cabin"} else r.randint(12, 20)
    if {"ski", "cabin"} & t:
        types, w = ["cabin", "chalet", "entire home", "condo", "cottage", "private room"], [5, 3, 4, 3, 2, 1]
    elif "beach" in t:
        types, w = ["villa", "condo", "entire home", "apartment", "cottage", "private room"], [4, 4, 3, 3, 1, 1]
    else:
        types, w = ["apartment", "entire home", "condo", "private room", "villa", "cottage"], [6, 3, 3, 2, 1, 1]
    rows, used = [], set()
    for i in range(n):
        ptype = r.choices(types, w)[0]
        beds = 1 if ptype == "private room" else r.choices([1, 2, 3, 4, 5, 6], [3, 4, 4, 3, 1, 1])[0]
        cap = max(2, beds * 2 + r.choice([0, 0, 1, 2]))
        am = {
            "kitchen": ptype != "private room" or r.random() < 0.5, "wifi": r.random() < 0.9,
            "parking": r.random() < (0.8 if "city" not in t else 0.45),
            "pool": r.random() < (0.15 + 0.4 * ("beach" in t) + 0.3 * (ptype == "villa")),
            "hot_tub": r.random() < (0.2 + 0.4 * bool({"ski", "cabin"} & t)),
            "pet_friendly": r.random() < 0.38, "ski_in_out": "ski" in t and r.random() < 0.35,
            "free_cancellation": r.random() < 0.5, "breakfast": r.random() < 0.04,
        }
        rating = round(min(9.9, max(6.0, r.gauss(8.4, 0.6))), 1)
        price = round((45 + 55 * beds) * _cost_factor(c) * r.uniform(0.75, 1.35) * (1.4 if ptype in {"villa", "chalet"} else 1))
        name = rental_name(r, c["name"], ptype, am, beds, used)
        pid = start_id + i
        sites = 0
        plan = [("nestaway", 0.85), ("dwellcove", 0.55), ("hearthstay", 0.55), ("lodgely", 0.55), ("keyhaven", 0.4)]
        if ptype in {"cabin", "chalet", "cottage", "entire home"}:
            plan.append(("cabinly", 0.9))
        if ptype in {"villa", "entire home", "condo", "apartment"}:
            plan.append(("villaroam", 0.7))
        for s, p in plan:
            if r.random() < p:
                sites |= SITE_BIT[s]
        desc = f"A {beds}-bedroom {ptype} in {c['name']} for up to {cap} guests."
        addr = f"{r.randint(1, 900)} {r.choice(['Pine', 'Lake', 'Ocean', 'Summit', 'Elm', 'Bay'])} Road, {c['name']}"
        rows.append((pid, c["id"], name, f"{slugify(name)}-{pid}", "rental", ptype, "", "", 0, rating,
                     r.randint(3, 600), beds, max(1, beds - r.choice([0, 1])), cap, price, json.dumps(am), desc,
                     addr, sites))
    return rows


def _blocked(seed: int, pid: int, kind: str, days: list[str]) -> list[tuple]:
    """Booked ranges of one property; `days[i]` is the ISO date i days after today."""
    r = _rng(seed, "blocked", pid)
    occupancy = 0.08 if kind == "hotel" else 0.3
    rand = r.random  # plain random() calls: randint is ten times slower, and this runs ~500k times
    out, d = [], int(rand() * 11)
    while d < HORIZON_DAYS:
        if rand() < occupancy:
            n = 2 + int(rand() * 6)
            out.append((pid, days[d], days[d + n]))
            d += n
        d += 1 + int(rand() * 6)
    return out


def build_inventory(path: str | Path, seed: int = 0, today: date | None = None) -> None:
    """Write the inventory for (seed, today) to `path` (replacing any file there)."""
    today = today or date.today()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.unlink(missing_ok=True)
    db = sqlite3.connect(tmp)
    db.executescript(_SCHEMA)
    cities = city_rows()
    db.executemany("INSERT INTO meta VALUES (?,?)",
                   [("seed", str(seed)), ("today", today.isoformat()), ("version", str(VERSION))])
    alias_rows: dict[str, int] = {}
    for c in cities:
        db.execute("INSERT INTO cities VALUES (?,?,?,?,?,?,?,?,?,?,?)",
                   (c["id"], c["name"], c["country"], c["region"], c["region_code"], c["lat"], c["lon"], c["metro"],
                    c["continent"], ",".join(sorted(c["tags"])), ";".join(c["aliases"])))
        for a in [c["name"], *c["aliases"], *(code for code, _ in c["airports"]), c["metro"]]:
            if a:
                alias_rows.setdefault(norm(a), c["id"])
        for i, (code, apname) in enumerate(c["airports"]):
            db.execute("INSERT INTO airports VALUES (?,?,?,?)", (code, apname, c["id"], int(i == 0)))
    db.executemany("INSERT INTO aliases VALUES (?,?)", sorted(alias_rows.items()))
    db.executemany("INSERT INTO airlines VALUES (?,?,?,?)", airline_table())
    props, blocked = [], []
    days = [(today + timedelta(i)).isoformat() for i in range(HORIZON_DAYS + 10)]
    for c in cities:
        base = c["id"] * 1000
        for row in _hotels(seed, c, base + 1) + _rentals(seed, c, base + 500):
            props.append(row)
            blocked += _blocked(seed, row[0], row[4], days)
    db.executemany(f"INSERT INTO properties VALUES ({','.join('?' * 19)})", props)
    db.executemany("INSERT INTO blocked VALUES (?,?,?)", blocked)
    db.executemany(f"INSERT INTO flights VALUES ({','.join('?' * 13)})", flight_rows(seed, cities))
    db.executemany(f"INSERT INTO bus_trips VALUES ({','.join('?' * 9)})", bus_rows(seed, cities))
    db.executemany(f"INSERT INTO route_options VALUES ({','.join('?' * 11)})", route_rows(seed, cities))
    db.commit()
    db.close()
    tmp.replace(path)


def cached_inventory(seed: int = 0, today: date | None = None, cache_dir: str | Path | None = None) -> Path:
    """The path of the inventory for (seed, today), built once and reused (atomic rename, so racers are safe)."""
    import tempfile

    today = today or date.today()
    d = Path(cache_dir) if cache_dir else Path(tempfile.gettempdir()) / "rollwright-sites"
    path = d / f"inventory-v{VERSION}-s{seed}-{today.isoformat()}.sqlite"
    if not path.exists():
        tmp = d / f"{path.stem}.{random.getrandbits(32):08x}.sqlite"
        build_inventory(tmp, seed=seed, today=today)
        tmp.replace(path)
    return path
