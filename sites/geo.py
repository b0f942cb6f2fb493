"""Place names and distances that the inventory, the transport tables and the URL schemes all read.

Why a module of its own: these few helpers sit under everything else in `sites/`, so that the inventory
builder, the flight and bus tables built beside it and the URL schemes can share them without importing
each other.
"""

from __future__ import annotations

import math
import re
import unicodedata

ISLANDS = {"Honolulu", "Santorini", "Palma", "Reykjavik", "Bali"}  # no road reaches them: no buses, no overland routes


def norm(text: str) -> str:
    """Alias key: lower case, accents and punctuation folded ("Zürich" -> "zurich", "D.C." -> "dc")."""
    t = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode().lower()
    t = re.sub(r"[.']", "", t)
    return re.sub(r"[^a-z0-9]+", " ", t).strip()


def slugify(text: str) -> str:
    return norm(text).replace(" ", "-")


def distance_km(a: dict, b: dict) -> float:
    la1, lo1, la2, lo2 = map(math.radians, (a["lat"], a["lon"], b["lat"], b["lon"]))
    h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
    return 6371 * 2 * math.asin(math.sqrt(h))
