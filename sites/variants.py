"""Site variants: booking sites generated from a seed, served next to the 20 hand-made ones.

    variants(seed=7, n=50)      -> 50 SiteSpecs, the same on any machine for the same seed
    variant(7, 3)               -> one of them; its name ('cedarnest-7-3') says its seed and index,
    variant_named('cedarnest-7-3')  so any process rebuilds it from the name alone (tasks name sites)

Why generated specs and not a second web: a variant is a `SiteSpec` like the
hand-made ones, rendered by the same page families and templates, reading the
same inventory through a hand-made site's stock (`stock`), so the oracle,
the feasibility checks and the task generator work for it unchanged. What
makes it a site of its own is drawn from its seed: name, host and look
(palette, type, spacing, where the search form and the filters sit), its
widgets (calendar, selects or typed dates; steppers, selects or a popover for
guests; an autocomplete that must be picked or one that takes typed text),
its wording (`sites.variant_words`), its locale (`sites.locales`), its URL
scheme (`sites.variant_urls`: parameter names, paths, an opaque state), "Show
more" or pages, and how often it shows a cookie banner, a sign-in modal or a
bot check. Variants sell stays (hotels or rentals), flights or bus journeys.
"""

from __future__ import annotations

import random
import re
from functools import lru_cache

from sites.locales import LOCALES
from sites.specs import FLIGHT_BASE, HOTEL_FILTERS, RENTAL_FILTERS, SiteSpec, Theme
from sites.urls_stays import STAY_STYLES, OpaqueStayUrls
from sites.variant_urls import bus_style, flight_style, stay_style
from sites.variant_words import AMENITY_WORDS, BUS, COMMON, ENDINGS, FLIGHTS, STAYS, STEMS, TAGLINES

_NAME = re.compile(r"^([a-z]+)-(\d+)-(\d+)$")
MAX_INDEX = 100_000

# the hand-made sites whose stock a variant may sell (hotel chains sell one brand only: not a stock to share)
_STOCK = {"hotels": ("staylane", "roomhopper", "trivista"),
          "rentals": ("nestaway", "cabinly", "keyhaven", "dwellcove", "hearthstay", "lodgely", "villaroam"),
          "flights": ("skyscout", "farepilot", "jetcompare", "wingfinder", "aerodeal"),
          "bus": ("coachrider",)}
_KINDS = (("hotels", 0.32), ("rentals", 0.28), ("flights", 0.25), ("bus", 0.15))
_FONTS = ("system-ui, sans-serif", "Georgia, serif", "'Trebuchet MS', sans-serif", "Verdana, sans-serif",
          "'Palatino Linotype', Palatino, serif", "Tahoma, sans-serif", "'Courier New', monospace",
          "'Gill Sans', 'Gill Sans MT', sans-serif", "Arial, sans-serif", "'Times New Roman', serif")


def _colour(rng: random.Random, light: bool = False) -> str:
    """A colour as HSL, dark enough for white text (or light, for a page background)."""
    h = rng.randrange(360)
    if light:
        return f"hsl({h}, {rng.randint(20, 60)}%, {rng.randint(94, 99)}%)"
    return f"hsl({h}, {rng.randint(45, 85)}%, {rng.randint(22, 38)}%)"


def _accent(rng: random.Random) -> str:
    return f"hsl({rng.randrange(360)}, {rng.randint(70, 95)}%, {rng.randint(55, 68)}%)"


def _words(rng: random.Random, pools: dict[str, tuple[str, ...]], title: str, keep_default: float = 0.3) -> dict:
    """One entry per key; the first entry of a pool (the hand-made sites' wording) now and then."""
    out = {}
    for k, pool in pools.items():
        pick = pool[0] if rng.random() < keep_default else rng.choice(pool)
        out[k] = pick.replace("{site}", title)
    return out


def _theme(rng: random.Random, product: str) -> Theme:
    layouts = ("sidebar", "chips", "topbar", "modal") if product == "stays" else ("sidebar", "topbar")
    return Theme(primary=_colour(rng), accent=_accent(rng), bg=rng.choice(["#ffffff", "#ffffff", _colour(rng, True)]),
                 text=rng.choice(["#1d1d1f", "#222222", "#0f1720", "#2b2118"]), font=rng.choice(_FONTS),
                 radius=rng.choice(["0px", "2px", "4px", "8px", "12px", "20px"]), layout=rng.choice(layouts),
                 form_at=rng.choice(["hero", "sidebar", "topbar"]), gap=rng.choice([".5rem", ".8rem", "1rem", "1.5rem"]),
                 size=rng.choice(["14px", "15px", "16px", "17px", "18px"]),
                 header=rng.choice(["bar", "bar", "light", "dark"]))


@lru_cache(maxsize=64)
def _brands(seed: int, product: str) -> list[tuple[str, str]]:
    """Every (stem, ending) of a product in an order of the seed's own: variants of one seed take them in turn,
    so two of its sites share a name only after hundreds of them."""
    combos = [(s, e) for s in STEMS for e in ENDINGS[product]]
    random.Random(f"rollwright-brands:{seed}:{product}").shuffle(combos)
    return combos


def _brand(rng: random.Random, product: str, seed: int, index: int) -> tuple[str, str]:
    combos = _brands(seed, product)
    stem, end = combos[index % len(combos)]
    slug = stem + end
    title = rng.choice([stem.capitalize() + end, stem.capitalize() + end.capitalize(),
                        stem.capitalize() + " " + end.capitalize()])
    return slug, title


@lru_cache(maxsize=4096)
def variant(seed: int, index: int) -> SiteSpec:
    """The variant `index` of `seed`: every choice comes from one random stream seeded by both (a string seed
    is hashed the same way by every Python, so the same site on any machine)."""
    if seed < 0 or not 0 <= index < MAX_INDEX:
        raise ValueError(f"a variant needs seed >= 0 and 0 <= index < {MAX_INDEX}, not {seed}, {index}")
    rng = random.Random(f"rollwright-variant:{seed}:{index}")
    kinds, weights = zip(*_KINDS)
    kind = rng.choices(kinds, weights)[0]
    product = "stays" if kind in ("hotels", "rentals") else kind
    stock = rng.choice(_STOCK[kind])
    slug, title = _brand(rng, product, seed, index)
    name = f"{slug}-{seed}-{index}"
    loc = rng.choices(list(LOCALES), [0.5, 0.3, 0.2])[0]
    theme = _theme(rng, product)
    words = _words(rng, COMMON, title)
    date_widget = rng.choice(["calendar", "calendar2", "selects", LOCALES[loc].typed, "typed_iso"])
    guest_widget = rng.choice(["popover", "stepper", "selects"])
    location_widget = rng.choice(["pick", "suggest", "text"])
    common = dict(host=f"{name}.test", theme=theme, tagline=rng.choice(TAGLINES[product]), locale=loc,
                  date_widget=date_widget, guest_widget=guest_widget, location_widget=location_widget,
                  page_size=rng.choice([8, 10, 12, 15]), more_button=rng.random() < 0.35,
                  cookie_rate=rng.choice([0.0, 0.5, 0.8, 1.0]), signin_nag=rng.random() < 0.4,
                  nag_rate=rng.choice([0.3, 0.6, 1.0]), bot_weight=rng.choice([0.5, 1.0, 1.0, 2.0, 3.0]),
                  stock=stock, variant=(seed, index))
    if product == "stays":
        rentals = kind == "rentals"
        offered = RENTAL_FILTERS if rentals else HOTEL_FILTERS
        filters = tuple(a for a in offered if rng.random() < 0.7) or offered[:2]
        words |= _words(rng, STAYS, title)
        words |= {f"amenity.{a}": rng.choice(AMENITY_WORDS[a]) for a in filters}
        words["noun"] = words.pop("noun_homes" if rentals else "noun_hotels")
        words.pop("noun_hotels" if rentals else "noun_homes", None)
        more = {"children"} if rng.random() < 0.75 else set()
        if rentals:
            more |= {x for x in ("bedrooms", "rental_type", "min_rating") if rng.random() < 0.7}
        else:
            more |= {"rooms"} | {x for x in ("star_rating", "min_rating", "property_type") if rng.random() < 0.7}
            if theme.layout == "chips":
                more.discard("property_type")  # a row of chips offers no property types
        constraints = frozenset({"location", "start_date", "end_date", "guests", "adults", "made_selection",
                                 "max_price"} | set(filters) | more)
        style = stay_style(rng, name, loc, rentals, constraints)
        # a site asks each child's age only where its URLs carry the ages (its filter forms resend them)
        ages = "children" in more and rng.random() < 0.4 and bool(getattr(STAY_STYLES[style], "ages", "") or
                                                                 isinstance(STAY_STYLES[style], OpaqueStayUrls))
        return SiteSpec(name, title, "vacation_rental" if rentals else "hotel_aggregator", sells=frozenset({"stays"}),
                        constraints=constraints, url_style=style, filters=filters,
                        children_ages=ages, pets=rentals and rng.random() < 0.5,
                        search_label=words["search"], words=words, **common)
    if product == "flights":
        words |= _words(rng, FLIGHTS, title)
        style = flight_style(rng, name, loc)
        return SiteSpec(name, title, "flights", sells=frozenset({"flights"}), constraints=FLIGHT_BASE,
                        url_style=style, search_label=words["search"], words=words, **common)
    words |= _words(rng, BUS, title)
    style = bus_style(rng, name, loc)
    return SiteSpec(name, title, "bus", sells=frozenset({"bus"}),
                    constraints=frozenset({"origin", "destination", "departure_date", "passengers", "operator",
                                           "max_price", "made_selection"}),
                    url_style=style, search_label=words["search"], words=words, **common)


def variants(seed: int, n: int) -> list[SiteSpec]:
    """The first `n` variants of `seed`."""
    if n < 0:
        raise ValueError("the number of variants must be 0 or more")
    return [variant(seed, i) for i in range(n)]


def parse_name(name: str) -> tuple[int, int] | None:
    """(seed, index) of a variant's name or host label ('cedarnest-7-3'), or None for any other name."""
    m = _NAME.fullmatch(name)
    return (int(m.group(2)), int(m.group(3))) if m and int(m.group(3)) < MAX_INDEX else None


def variant_named(name: str) -> SiteSpec | None:
    """The variant a name stands for, rebuilt from the seed and index in it; None unless it is one's name."""
    got = parse_name(name)
    if got is None:
        return None
    spec = variant(*got)
    return spec if spec.name == name else None


def parse_sites_spec(text: str) -> tuple[int, int] | None:
    """`variants:SEED:N` -> (seed, n), as --train-sites / --sites spell a set of variants; None otherwise."""
    m = re.fullmatch(r"variants:(\d+):(\d+)", text.strip())
    return (int(m.group(1)), int(m.group(2))) if m else None
