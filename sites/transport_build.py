"""Generate flight schedules, bus departures and multimodal route options from the city table.

Why schedules and not dated rows: a flight or bus runs on weekdays in its
`days_mask`; its fare on a date is computed by `sites.pricing` from the base
price and the date's distance from "today", so the database stays small and
every future date in the horizon has departures.
"""

from __future__ import annotations

import random

from sites.geo import ISLANDS, distance_km
from sites.names import AIRLINES, REGION_OF_CONTINENT
from sites.specs import SITES

_HUBS = {"na": ["ORD", "DFW", "ATL", "DEN"], "eu": ["FRA", "AMS", "CDG", "LHR", "IST"], "asia": ["SIN", "HND", "HKG"],
         "me": ["DXB"], "oc": ["SYD"], "sa": ["GIG", "LIM"], "af": ["CAI", "CPT"]}
_FLIGHT_SITES = [i for i, s in enumerate(SITES) if "flights" in s.sells]
BUS_CONTINENTS = {"na", "eu"}


def _rng(seed: int, *keys: object) -> random.Random:
    return random.Random(f"{seed}:" + ":".join(map(str, keys)))


def _airlines_for(ra: str, rb: str) -> list[tuple]:
    if ra == rb:
        return [a for a in AIRLINES if a[2] == ra] + [a for a in AIRLINES if a[2] == "world"]
    return [a for a in AIRLINES if a[2] in (ra, rb) and not a[3]] + [a for a in AIRLINES if a[2] == "world"]


def _days_mask(r: random.Random) -> int:
    if r.random() < 0.7:
        return 127
    days = r.sample(range(7), r.choice([5, 6]))
    return sum(1 << d for d in days)


def flight_rows(seed: int, cities: list[dict]) -> list[tuple]:
    aps = [(code, c, i == 0) for c in cities for i, (code, _) in enumerate(c["airports"])]
    mains = [a for a in aps if a[2]]
    rows: list[tuple] = []
    for oa, oc, omain in aps:
        r = _rng(seed, "flights", oa)  # one generator per origin (seeding one per pair costs more than the rest)
        for da, dc, dmain in (mains if omain else [m for m in mains if m[1]["continent"] == oc["continent"]]):
            if oc["id"] == dc["id"]:
                continue
            dist = distance_km(oc, dc)
            ra, rb = REGION_OF_CONTINENT[oc["continent"]], REGION_OF_CONTINENT[dc["continent"]]
            carriers = _airlines_for(ra, rb)
            n = 2 + int(r.random() * 3) if omain and dmain else 1 + int(r.random() * 2)
            first = len(rows)
            for k in range(n):
                code, _, _, budget = r.choice(carriers)
                stops = 1 if dist > 9000 or (k > 0 and dist > 700 and r.random() < 0.4) else 0
                via = ""
                dur = int(40 + dist / 13.5)
                if stops:
                    hubs = [h for h in _HUBS.get(ra, []) + _HUBS.get(rb, []) if h not in (oa, da)]
                    via = r.choice(hubs) if hubs else "DXB"
                    dur = int(dur * 1.12) + 70 + int(r.random() * 131)
                dep = 360 + 5 * int(r.random() * 192)  # 06:00 to 21:55
                price = round((45 + dist * 0.085) * (0.65 if budget else 1) * (0.85 if stops else 1) * r.uniform(0.85, 1.2), 2)
                sites = 0
                for i in _FLIGHT_SITES:
                    if r.random() < 0.88:
                        sites |= 1 << i
                rows.append([len(rows) + 1, code, f"{code} {100 + int(r.random() * 2900)}", oa, da, dep, dur, stops, via,
                             _days_mask(r), price, int(not budget and dist > 3000 and r.random() < 0.6), sites])
            for i in _FLIGHT_SITES:  # every flight site sells every pair: some flight of it carries the site's bit
                if not any(row[12] & (1 << i) for row in rows[first:]):
                    r.choice(rows[first:])[12] |= 1 << i
    return [tuple(row) for row in rows]


def bus_served(c: dict) -> bool:
    return c["continent"] in BUS_CONTINENTS and c["name"] not in ISLANDS


def bus_rows(seed: int, cities: list[dict]) -> list[tuple]:
    rows: list[tuple] = []
    served = [c for c in cities if bus_served(c)]
    for a in served:
        r = _rng(seed, "bus", a["id"])
        for b in served:
            if a is b or a["continent"] != b["continent"]:
                continue
            dist = distance_km(a, b)
            if dist > 900:
                continue
            partners = ["Greyhawk Lines", "Vela Bus"] if a["continent"] == "na" else ["Bluestar Coaches", "Vela Bus"]
            for _ in range(r.randint(3, 7)):
                op = r.choices(["CoachRider", "CoachRider", *partners], [3, 1, 2, 1])[0]
                express = op == "CoachRider" and r.random() < 0.35
                dur = int((dist * 1.2 / 70) * 60 * (0.85 if express else 1) + 20)
                price = round((5 + dist * 0.06) * r.uniform(0.8, 1.3) * (1.2 if express else 1), 2)
                rows.append((len(rows) + 1, a["id"], b["id"], op, "Express" if express else "Standard",
                             r.randrange(5 * 60, 23 * 60, 15), dur, price, _days_mask(r)))
    return rows


def route_rows(seed: int, cities: list[dict]) -> list[tuple]:
    rows: list[tuple] = []
    for a in cities:
        r = _rng(seed, "route", a["id"])
        for b in cities:
            if a is b:
                continue
            dist = distance_km(a, b)
            land = a["continent"] == b["continent"] and a["name"] not in ISLANDS and b["name"] not in ISLANDS
            road = int(dist * 1.25)
            opts = []
            if a["airports"] and b["airports"] and dist > 250:
                lo = round((45 + dist * 0.085) * 0.65)
                opts.append(("flight", int(40 + dist / 13.5) + 170, lo, round(lo * r.uniform(2.0, 3.2)),
                             0 if dist < 8000 else 1, "several airlines",
                             f"Fly from {a['airports'][0][0]} to {b['airports'][0][0]}"))
            if land and "rail" in a["tags"] and "rail" in b["tags"] and dist < 1600:
                speed = 150 if a["continent"] == "eu" else 110
                lo = round(15 + dist * 0.09)
                opts.append(("train", int(dist * 1.15 / speed * 60) + 20, lo, round(lo * r.uniform(1.6, 2.6)),
                             int(dist > 600), "national rail", f"Train from {a['name']} to {b['name']}"))
            if land and dist < 1500:
                lo = round(8 + dist * 0.05)
                opts.append(("bus", int(road / 70 * 60) + 15, lo, round(lo * r.uniform(1.4, 2.0)), int(dist > 700),
                             "CoachRider and partners", f"Bus from {a['name']} to {b['name']}"))
            if land and dist < 3000:
                lo = round(road * 0.11)
                opts.append(("drive", int(road / 85 * 60), lo, round(lo * 1.5), 0, "",
                             f"Drive {road} km from {a['name']} to {b['name']}"))
            for mode, dur, lo, hi, tr, carrier, summary in opts:
                rows.append((len(rows) + 1, a["id"], b["id"], mode, dur, float(lo), float(hi), tr, carrier,
                             summary, road if mode in ("drive", "bus") else int(dist)))
    return rows
