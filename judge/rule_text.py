"""Text helpers of the rule judge: the page kind, place and count patterns, label tests (compiled once, cached)."""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any

from judge import rule_cues as C
from judge.dates import DateMention
from judge.page import PageView
from judge.places import code_rx, fold, place_rx
from judge.values import CATEGORY_SYNONYMS, to_int

Check = tuple[Any, bool]  # (agent_state, matching)
F0: frozenset[str] = frozenset()

_RANGE = re.compile(r"^\s*(?:[–—-]|to|until|→|-&gt;)\s*(?:(?:mon|tue|wed|thu|fri|sat|sun)[a-z]*\.?,?\s*)?$", re.I)
_TOKENS = re.compile(r"[,;|.\s]+")
_PIECES = re.compile(r"[-_]+")


@lru_cache(maxsize=4096)
def value_words(value: str) -> frozenset[str]:
    """The folded words a URL value lists ('pool,wifi', 'KITCHEN-WIFI', 'hot_tub.pets'), joined back where a
    name was itself split ('hot_tub' gives 'hottub' as well as 'hot' and 'tub')."""
    out = set()
    for t in _TOKENS.split(value.lower()):
        parts = [_NONALNUM.sub("", p) for p in _PIECES.split(t)]
        parts = [p for p in parts if p][:8]
        for i in range(len(parts)):
            for j in range(i + 1, len(parts) + 1):
                out.add("".join(parts[i:j]))
    return frozenset(out)


_NONALNUM = re.compile(r"[^a-z0-9]")
_PRICE_KEY = re.compile(r"(?:price|rate|budget|cost|fare).*(?:max|to|under)|(?:max|under).*(?:price|rate|budget|cost|fare)")


@lru_cache(maxsize=4096)
def _price_key(k: str) -> bool:
    """A folded query key that names a price bound ('maxprice', 'price_to'): the same few keys on every step."""
    return _PRICE_KEY.search(k) is not None


_SEARCH_CATEGORIES = {"trip_type", "cabin_class"}  # search parameters the results summary states
_BOUND_LINK = {"price": re.compile(r"under|up to|max|below|less than|\$"), "max_price": re.compile(r"under|up to|max|below|\$"),
               "min_rating": re.compile(r"rated|rating|score|\+"), "star_rating": re.compile(r"star")}
_CHIP_WORDS = ("remove", "clear", "×", "✕", "✖")
_UPTO_WORDS = ("up to", "under", "max", "below", "less than")
_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve")
# compiled once: re's own cache lookup cost more than some of these searches
_FROM_WORD = re.compile(r"\b(?:from|origin|leaving|departing|depart|departure)\b")
_TO_WORD = re.compile(r"\b(?:to|destination|going|arriving|arrive|arrival)\b")
_ARROW_END = re.compile(r"(?:→|->)\s*$")
_X_TO_Y = re.compile(r"^\S[\w\s]{0,40}?\s(?:to|→)\s")
_AGES = re.compile(r"\d+(?:[_,]\d+)+")
_AGE_SEP = re.compile(r"[_,]")



_RESULTS_HEADING = re.compile(r"\[heading\] \[[^\]\n]*(?:\b\d[\d,]* (?:propert|home|stay|option|result|flight|journey|"
                              r"trip|hotel|route|rental|way)|\d[\d,]* [\w ]{0,24}\bfound\b|^results$)", re.I)


def _one_article(tree: str) -> bool:
    """Exactly one article on the page (a results page stops the search at its second card)."""
    i = tree.find("] [article] [")
    return i >= 0 and tree.find("] [article] [", i + 13) < 0  # from the end of the first, as str.count counts


def _card_links_out(tree: str) -> bool:
    """The lone article is a result card: a link carries its title (to the item's own page)."""
    i = tree.find("] [article] [")
    name = tree[i + 13:tree.find("]", i + 13)]
    return bool(name) and f"] [link] [{name}]" in tree


def page_kind(v: PageView) -> str:
    """home | results | listing | review | botcheck | other: the URL path first, page cues when it says nothing."""
    path = v.path
    if C.BOTCHECK_PATH.search(path) or v.has(C.BOTCHECK_CUES):
        return "botcheck"
    if v.has(C.ERROR_CUES):
        return "error"
    if C.PAYMENT_PATH.search(path):
        return "other"  # past the booking page: payment is not part of a task
    segs = v.path_segments
    if C.REVIEW_PATH.search(path) and not (segs and C.SEARCH_SEGMENT.fullmatch(segs[-1])):
        return "review"  # '/book/123' books; '/book/search' searches
    if C.LISTING_PATH.search(path) or any(C.ITEM_SEGMENT.fullmatch(x) and not C.DATE_SEGMENT.fullmatch(x)
                                          for x in segs[1:] if segs):
        return "listing"
    if path in ("", "/") and not v.params:
        return "home"
    if _one_article(v.tree) and not _RESULTS_HEADING.search(v.tree) and not _card_links_out(v.tree):
        return "listing"  # one item's page: a single article, no count of results, no link to the item's own page
    if not v.params and len(segs) <= 1 and "] [search] [" in v.tree and not _RESULTS_HEADING.search(v.tree):
        return "home"  # a product's front page ('/stays'): a search form, no results
    if "[alert]" in v.tree and not _RESULTS_HEADING.search(v.tree):
        return "home"  # a search form sent back with an error: no search ran, whatever the URL says
    if C.RESULTS_PATH.search(path):
        return "results"
    if v.count_words(C.REVIEW_CUES) >= 2:
        return "review"
    results = v.has(C.RESULTS_CUES)
    if not results and v.has(C.LISTING_CUES):
        return "listing"
    if results:
        return "results"
    return "home" if path in ("", "/") or len(segs) == 1 and not v.params else "other"


def _place_in(canon: str, raw: str, low: str | None = None) -> int:
    """Position of the first mention of the place (a word form, or a code) in raw text; -1 if none."""
    if low is None and len(raw) <= 64:
        return _place_in_value(canon, raw)  # a URL's or a field's value: the same few on every step
    return _find_place(canon, raw, raw.lower() if low is None else low)


@lru_cache(maxsize=4096)
def _place_in_value(canon: str, raw: str) -> int:
    return _find_place(canon, raw, raw.lower())


def _find_place(canon: str, raw: str, low: str) -> int:
    first, rx = place_rx(canon)
    best = -1
    if any(w in low for w in first):
        m = rx.search(low)
        best = m.start() if m else -1
    crx = code_rx(canon)
    if crx is not None:
        m2 = crx.search(raw)
        if m2 and (best < 0 or m2.start() < best):
            best = m2.start()
    return best


def _same(m: DateMention, iso: str) -> bool:
    try:
        y, mo, d = (int(x) for x in iso.split("-"))
    except ValueError:
        return False
    return m.month == mo and m.day == d and (m.year is None or m.year == y)


def _labelled(text: str, labels, rivals) -> bool:
    """The label text names this slot: its last label word is ours, not a rival's."""
    padded = f" {text} "
    best = max((padded.rfind(f" {lab} ") for lab in labels), default=-1)
    rival = max((padded.rfind(f" {lab} ") for lab in rivals), default=-1)
    return best >= 0 and best > rival


def _endpoint_slot(before: str, after: str, _pos: int) -> str | None:
    tail = before[-30:]
    if _FROM_WORD.search(tail):
        return "origin"
    if _TO_WORD.search(tail) or _ARROW_END.search(before):
        return "destination"
    if _X_TO_Y.search(after + " ") or "→" in after[:60]:
        return "origin"
    return None


@lru_cache(maxsize=4096)
def _count_value(x: str) -> int | None:
    if _AGES.fullmatch(x.strip()):  # children ages '1_7' or '5,9'
        return len(_AGE_SEP.split(x.strip()))
    return to_int(x)


@lru_cache(maxsize=64)
def _count_rx(nouns: tuple[str, ...], digits_only: bool = False) -> re.Pattern:
    n = "|".join(sorted(nouns, key=len, reverse=True))
    num = r"(\d+)" if digits_only else r"(?<![\d.])(?:(\d+)|(" + "|".join(_WORDS) + r"))"
    return re.compile(rf"{num}\s?(?:{n})\b")


@lru_cache(maxsize=64)
def _noun_rx(nouns: tuple[str, ...]) -> re.Pattern:
    return re.compile(r"\b(?:" + "|".join(sorted(nouns, key=len, reverse=True)) + r")\b")


@lru_cache(maxsize=64)
def _names_rx(names: tuple[str, ...]) -> re.Pattern:
    alts = [r"[\W_]*".join(re.escape(w) for w in n.split()) for n in sorted(names, key=len, reverse=True)]
    return re.compile(r"(?<![a-z])(?:" + "|".join(alts) + r")(?![a-z])")


@lru_cache(maxsize=64)
def _amenity_keys(name: str, names: tuple[str, ...]) -> frozenset[str]:
    return frozenset(re.sub(r"[^a-z0-9]", "", n) for n in (*names, name))


@lru_cache(maxsize=256)
def _category_rx(want: str) -> re.Pattern:
    forms = {want} | {fold(s) for k, vs in CATEGORY_SYNONYMS.items() if fold(k) == want for s in vs}
    alts = [r"[\W_]*".join(re.escape(w) for w in f.split()) for f in sorted(forms, key=len, reverse=True)]
    return re.compile(r"(?<![a-z])(?:" + "|".join(alts) + r")(?![a-z])")
