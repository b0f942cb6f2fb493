"""The rule judge: deterministic per-constraint checks on the accessibility tree and the decoded URL.

Why: it costs microseconds, needs no model, and is the second opinion that
agreement filtering pairs with an LLM judge. Each constraint reads its
evidence in tiers, strongest first, and stops at the first tier that shows
any value for it: search state in the URL (keyed query values, then the
path), then widgets that hold a state (a field's value, a checked filter, a
pressed chip), then what the page states (headings, summaries, a listing's
own details). So a stale value lower down cannot override the URL, and most
steps never touch the tree. Page contents count for nothing on a home or
bot-check page: a typed value is not a search until the site has run it.
`made_selection` comes from the page kind (listing and review pages).
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any, Callable

from judge import rule_cues as C
from judge.base import TREE_URL, JudgeInputs, verdict
from judge.dates import DateMention, Locale, find_dates
from judge.page import PageView, _enc, line_at
from judge.places import canonical_place, code_rx, fold, place_rx
from judge.values import CATEGORY_SYNONYMS, category, kind_of, matches, to_bool, to_int, to_number
from rollwright.schema import Constraint, ConstraintVerdict, Step, Task, Verdict

Check = tuple[Any, bool]  # (agent_state, matching)
F0: frozenset[str] = frozenset()


def page_kind(v: PageView) -> str:
    """home | results | listing | review | botcheck | other: the URL path first, page cues when it says nothing."""
    path = v.path
    if C.BOTCHECK_PATH.search(path) or v.has(C.BOTCHECK_CUES):
        return "botcheck"
    if C.REVIEW_PATH.search(path):
        return "review"
    segs = v.path_segments
    if C.LISTING_PATH.search(path) or any(C.ITEM_SEGMENT.fullmatch(x) and not C.DATE_SEGMENT.fullmatch(x)
                                          for x in segs[1:] if segs):
        return "listing"
    if path in ("", "/") and not v.params:
        return "home"
    if "[alert]" in v.tree and not v.has(C.RESULTS_CUES):
        return "home"  # a search form sent back with an error: no search ran, whatever the URL says
    if C.RESULTS_PATH.search(path):
        return "results"
    low = v.lower_bytes
    if sum(_enc(c) in low for c in C.REVIEW_CUES) >= 2:
        return "review"
    results = v.has(C.RESULTS_CUES)
    if not results and v.has(C.LISTING_CUES):
        return "listing"
    if results:
        return "results"
    return "home" if path in ("", "/") or len(segs) == 1 and not v.params else "other"


def _place_in(canon: str, raw: str, low: str | None = None) -> int:
    """Position of the first mention of the place (a word form, or a code) in raw text; -1 if none."""
    low = raw.lower() if low is None else low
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


class RuleJudge:
    name = "rule"

    def __init__(self, inputs: JudgeInputs = TREE_URL, locale: Locale | Callable[[str], Locale] | None = None,
                 name: str | None = None):
        self.inputs = inputs
        self._locale = locale
        self.name = name or ("rule" if inputs == TREE_URL else f"rule@{inputs.spec()}")

    def locale_for(self, site: str) -> Locale:
        if callable(self._locale):
            return self._locale(site)
        return self._locale or _site_locale(site)

    async def judge(self, task: Task, step: Step, history: list[Step]) -> Verdict:
        return self.judge_sync(task, step, history)

    def source_listing(self, step: Step, history: list[Step]) -> Step | None:
        """On a review page: the listing page of the same item earlier in the trajectory, if any.

        Review pages show the booking (dates, party, total) but rarely the item's own attributes;
        those were stated on the item's listing page, which the agent passed through."""
        if not history or page_kind(PageView(step.url, step.axtree)) != "review":
            return None
        ids = _item_ids(step.url)
        only_reviews_between = True
        for prev in reversed(history):
            k = page_kind(PageView(prev.url, prev.axtree))
            if k == "listing":
                if only_reviews_between or ids & _item_ids(prev.url):
                    return prev
            elif k != "review":
                only_reviews_between = False
        return None

    def history_key(self, step: Step, history: list[Step]) -> str:
        """What of the history this judge's verdict depends on (for the verdict cache)."""
        src = self.source_listing(step, history)
        return "" if src is None else src.url + "\x00" + src.axtree

    def judge_sync(self, task: Task, step: Step, history: list[Step] | None = None) -> Verdict:
        ctx = _Ctx(PageView(step.url, step.axtree, self.inputs.url, self.inputs.tree), self.locale_for(task.site), task)
        src = self.source_listing(step, history) if history and any(map(_item_attr, task.constraints)) else None
        src_ctx = _Ctx(PageView(src.url, src.axtree, self.inputs.url, self.inputs.tree), ctx.locale, task) if src else None
        out = []
        for c in task.constraints:
            state, ok = ctx.check(c)
            if src_ctx is not None and _item_attr(c) and not (ok and c.kind == "price"):
                state, ok = src_ctx.check(c)
            # model_construct: the fields are ours and typed already; validation would double the cost
            out.append(ConstraintVerdict.model_construct(name=c.name, ground_truth=c.value, agent_state=state,
                                                         matching=bool(ok), flagged=None))
        return verdict(self.name, step, out)


@lru_cache(maxsize=256)
def _site_locale(site: str) -> Locale:
    try:
        from sites.catalog import site_by_name

        return "eu" if site_by_name(site).date_widget == "typed_eu" else "us"
    except Exception:  # noqa: BLE001 - not an offline site: US formats
        return "us"


class _Ctx:
    """The checks for one page; page facts computed once, on first use."""

    def __init__(self, view: PageView, locale: Locale, task: Task):
        self.v, self.locale, self.task = view, locale, task
        self._kind: str | None = None

    @property
    def kind(self) -> str:
        if self._kind is None:
            self._kind = page_kind(self.v)
        return self._kind

    @property
    def searched(self) -> bool:
        return self.kind not in ("home", "botcheck")

    def check(self, c: Constraint) -> Check:
        kind = c.kind if c.kind != "text" else kind_of(c.name)
        if not self.searched and kind not in ("selection", "text"):
            # a home or bot-check page reflects no search: its form and its URL set nothing
            off = kind == "amenity"
            return (False if off else None), matches(kind, c.value, False) if off else False
        return getattr(self, f"_{kind}", self._text)(c)

    @property
    def url_has_state(self) -> bool:
        """The URL spells the search (a date or a place in it): then a filter absent from it is not applied."""
        v = self.v
        return bool(find_dates(v.path + " " + " ".join(x for _, x in v.params), self.locale))

    def _selection(self, c: Constraint) -> Check:
        sel = self.kind in ("listing", "review")
        return sel, matches("selection", c.value, sel)

    # ------------------------------------------------------------ places
    def _keyed_place(self, canon: str, keys: frozenset[str]) -> Check | None:
        vals = self.v.param_values(keys)
        places = [x for x in vals if _place_in(canon, x) >= 0 or canonical_place(x)]
        if not places:
            return None
        hit = next((x for x in places if _place_in(canon, x) >= 0), None)
        return (hit or places[0]), hit is not None

    def _location(self, c: Constraint) -> Check:
        canon = canonical_place(c.value) or str(c.value)
        got = self._keyed_place(canon, C.URL_KEYS.get(c.name, C.URL_KEYS["location"]))
        if got:
            return got
        if _place_in(canon, self.v.path.replace("-", " ")) >= 0:
            return canon, True
        if self.searched and (_place_in(canon, self.v.content, self.v.content_lower) >= 0 or
                              any(_place_in(canon, ln.value) >= 0 for ln in self.v.valued_lines)):
            return canon, True
        return None, False

    def _origin(self, c: Constraint) -> Check:
        return self._endpoint(c, "origin")

    def _destination(self, c: Constraint) -> Check:
        return self._endpoint(c, "destination")

    def _endpoint(self, c: Constraint, role: str) -> Check:
        canon = canonical_place(c.value) or str(c.value)
        got = self._keyed_place(canon, C.URL_KEYS[role])
        if got:
            return got
        other_name = "destination" if role == "origin" else "origin"
        other = next((x.value for x in self.task.constraints if x.name == other_name), None)
        other_canon = (canonical_place(other) or str(other)) if other else None
        path = self.v.path
        p_me = _place_in(canon, path)
        if p_me >= 0:
            p_other = _place_in(other_canon, path) if other_canon else -1
            return canon, p_other < 0 or (p_me < p_other) == (role == "origin")
        if not self.searched:
            return None, False
        for ln in self.v.valued_lines:
            if _place_in(canon, ln.value) >= 0 and _endpoint_slot(fold(ln.name), "", 0) == role:
                return canon, True
        text = self.v.content + "\n" + self.v.buttons
        low = text.lower()
        for m in place_rx(canon)[1].finditer(low):
            s, e = line_at(text, m.start())
            if _endpoint_slot(fold(text[s:m.start()]), fold(text[m.start():e]), 0) == role:
                return canon, True
        return None, False

    # ------------------------------------------------------------ dates
    def _date(self, c: Constraint) -> Check:
        want = str(c.value)
        year = int(want[:4]) if want[:4].isdigit() else None
        for tier in self._date_tiers(c.name):
            ms = tier()
            if ms:
                hit = next((m for m in ms if _same(m, want)), None)
                return (hit or ms[0]).iso(year), hit is not None
        return None, False

    def _date_tiers(self, name: str):
        v, loc = self.v, self.locale
        keys = C.URL_KEYS.get(name, C.URL_KEYS["date"])
        pos = 0 if name in ("start_date", "departure_date", "date") else 1
        labels = C.LABELS.get(name, C.LABELS["date"])

        def keyed():
            got = [m for x in v.param_values(keys) for m in find_dates(x, loc)[:1]]
            for x in v.param_values(C.DATE_LIST_KEYS):
                ms = find_dates(x, loc)
                if len(ms) > pos and len(ms) >= 2:
                    got.append(ms[pos])
            return got

        def path():
            ms = find_dates(v.path, loc)
            return [ms[pos]] if len(ms) > pos else []

        def rivals():
            names = {c.name for c in self.task.constraints}
            return {lab for n, labs in C.LABELS.items() if n != name and n in names for lab in labs} - set(labels)

        def widgets():
            if not self.searched:
                return []
            riv = rivals()
            return [ms[0] for ln in v.valued_lines for ms in [find_dates(ln.value, loc)]
                    if ms and _labelled(fold(ln.name), labels, riv)]

        def text():
            if not self.searched:
                return []
            riv, out = rivals(), []
            body = v.content + "\n" + "\n".join(ln.raw for ln in v.on_lines) + "\n" + v.buttons
            ms = find_dates(body, loc)
            for i, m in enumerate(ms):
                s, e = line_at(body, m.start)
                nxt = ms[i + 1] if i + 1 < len(ms) and ms[i + 1].start < e else None
                prv = ms[i - 1] if i > 0 and ms[i - 1].end > s else None
                if nxt and _RANGE.search(body[m.end:nxt.start]):
                    if pos == 0:
                        out.append(m)
                    continue
                if prv and _RANGE.search(body[prv.end:m.start]):
                    if pos == 1:
                        out.append(m)
                    continue
                ps = body.rfind("\n", 0, max(s - 1, 0)) + 1 if s > 0 else s
                label_from = ps if s - ps < 40 else s  # a short line above ('Check-in') labels this one
                if _labelled(fold(body[max(label_from, m.start - 60):m.start]), labels, riv):
                    out.append(m)
            return out

        return [keyed, path, widgets, text]

    # ------------------------------------------------------------ counts
    def _count(self, c: Constraint) -> Check:
        want = to_int(c.value)
        names = [c.name] + (["passengers", "guests"] if c.name == "adults" else [])  # a party without children
        for name in names:
            for tier in self._count_tiers(name):
                ns = tier()
                if ns:
                    return (want if want in ns else ns[0]), want in ns
        return None, False

    def _count_tiers(self, name: str):
        v = self.v
        nouns = C.COUNT_NOUNS.get(name, (name,))

        def keyed():
            got = [n for n in (_count_value(x) for x in v.param_values(C.URL_KEYS.get(name, F0))) if n is not None]
            if not got and name in ("guests", "passengers"):
                a = [n for n in map(_count_value, v.param_values(C.URL_KEYS["adults"])) if n is not None]
                k = [n for n in map(_count_value, v.param_values(C.URL_KEYS["children"])) if n is not None]
                if a:
                    got = [a[0] + (k[0] if k else 0)]
            return got

        def path():
            text = v.path_lower + " " + " ".join(x.lower() for _, x in v.raw_params if "/" in x)
            return [int(m.group(1)) for m in _count_rx(nouns, digits_only=True).finditer(text)]

        def widgets():
            if not self.searched:
                return []
            rx = _noun_rx(nouns)
            return [n for ln in v.valued_lines if rx.search(ln.name.lower()) for n in [to_int(ln.value)] if n is not None]

        def text():
            if not self.searched:
                return []
            body = v.content_lower + "\n" + v.buttons_lower
            found = [to_int(m.group(1) or m.group(2)) for m in _count_rx(nouns).finditer(body)] \
                if any(n in body for n in nouns) else []
            if name == "guests" and not found:
                for m in _count_rx(C.COUNT_NOUNS["adults"]).finditer(body):
                    s, e = line_at(body, m.start())
                    kids = _count_rx(C.COUNT_NOUNS["children"]).search(body, m.end(), e)
                    found.append(to_int(m.group(1) or m.group(2)) + (to_int(kids.group(1) or kids.group(2)) if kids else 0))
            found = [n for n in found if n is not None]
            if not found and name == "children":
                return [0]  # a search that shows its party and no children has none
            return found

        return [keyed, path, widgets, text]

    # ------------------------------------------------------------ amenities, categories
    def _amenity(self, c: Constraint) -> Check:
        names = C.AMENITY_NAMES.get(c.name, (c.name.replace("_", " "),))
        keys = _amenity_keys(c.name, names)
        on = False
        for k, x in self.v.params:
            if k in keys or k.rstrip("s") in keys or k.replace("included", "") in keys:
                on = on or to_bool(x) is True or (to_int(x) or 0) > 0
            elif any(re.sub(r"[^a-z0-9]", "", t) in keys for t in _TOKENS.split(x.lower()) if t):
                on = True
        if not on:
            rx = _names_rx(names)
            on = any(rx.search(ln.name.lower()) for ln in self.v.on_lines) or any(
                rx.search(b) for b in self.v.buttons_with(_CHIP_WORDS)) or bool(self.v.active_links(rx))
        if not on and self.kind in ("listing", "review"):
            on = self._listing_has(names)
        return on, matches("amenity", c.value, on)

    def _listing_has(self, names) -> bool:
        """A listing's own amenity list: 'Pool: yes' / 'Pool: no', or the name stated and not negated ('No pets')."""
        low = self.v.content_lower
        said = None
        for m in _names_rx(names).finditer(low):
            s, e = line_at(low, m.start())
            after = low[m.end():e]
            yn = re.match(r"\s*[:\-–]\s*(yes|no|included|not available|available|✓|✗)\b", after)
            if yn:
                return yn.group(1) in ("yes", "included", "available", "✓")
            if said is None and not re.search(r"\b(?:no|not|without)\b[^\n]{0,12}$", low[s:m.start()]):
                said = True
        return bool(said)

    def _category(self, c: Constraint) -> Check:
        want = category(c.value)
        rx = _category_rx(want)
        v = self.v
        for x in [*(x for _, x in v.params), *v.path_segments]:
            if category(x) == want or rx.search(x.lower().replace("-", " ").replace("_", " ")):
                return x, True
        for ln in [*v.on_lines, *v.valued_lines]:
            text = ln.value if ln.value else ln.name
            if category(text) == want or rx.search(text.lower()):
                return text, True
        active = v.active_links(rx) if self.searched else []
        if active:
            return active[0], True
        if (self.kind in ("listing", "review") or c.name in _SEARCH_CATEGORIES and self.searched) \
                and rx.search(v.content_lower):
            return want, True
        return None, False

    # ------------------------------------------------------------ bounds
    def _price(self, c: Constraint) -> Check:
        return self._bound(c, "price", lambda s: [float(a or b) for a, b in C.PRICE_RX.findall(s.replace(",", ""))])

    def _rating(self, c: Constraint) -> Check:
        if c.name == "star_rating":
            return self._bound(c, "rating", lambda s: [float(a) if a else float(len(b)) for a, b in C.STARS_RX.findall(s)])
        return self._bound(c, "rating", lambda s: [float(a or b or d) for a, b, d in C.RATING_RX.findall(s)])

    def _bound(self, c: Constraint, kind: str, numbers) -> Check:
        v = self.v

        def keyed():
            out = []
            keys = C.URL_KEYS.get(c.name, F0)
            if kind == "price":
                keys = keys | {k for k, _ in v.params if _PRICE_KEY.search(k)}
            for x in v.param_values(keys):
                nums = [float(n) for n in re.findall(r"\d+(?:\.\d+)?", x)]
                nums = [n for n in nums if n > 0]  # 0 is 'no bound' in search states
                if nums:
                    out.append(max(nums) if kind == "price" else min(nums))
            return out

        word = re.compile("price|budget" if kind == "price" else ("star" if c.name == "star_rating" else
                                                                   "rat|score|review"), re.I)

        def widgets():
            if not self.searched or self.url_has_state:
                return []  # with the search in the URL, a typed bound the URL lacks was never applied
            return [n for ln in v.valued_lines if word.search(ln.name) for n in [to_number(ln.value)] if n is not None]

        def on():
            if not self.searched:
                return []
            got = [n for ln in v.on_lines if kind == "price" or word.search(ln.raw) or c.name == "min_rating"
                   for n in numbers(ln.name)]
            return got or [n for name in v.active_links(_BOUND_LINK[c.name if c.name in _BOUND_LINK else kind])
                           for n in numbers(name)]

        def chips():
            if kind != "price" or not self.searched:
                return []
            return [n for b in v.buttons_with(_UPTO_WORDS) for n in numbers(b)]

        def own():
            if self.kind not in ("listing", "review"):
                return []
            if kind == "price":
                unit = [float((a or b).replace(",", "")) for a, b in C.UNIT_PRICE_RX.findall(v.content)]
                if unit:
                    return unit[:1]
            return [n for n in numbers(v.content)][:1]

        for tier in (keyed, widgets, on, chips, own):
            ns = tier()
            if ns:
                hit = next((n for n in ns if matches(kind, c.value, n, c.name)), None)
                got = hit if hit is not None else ns[0]
                return (int(got) if float(got).is_integer() else got), hit is not None
        return None, False

    def _text(self, c: Constraint) -> Check:
        f = fold(c.value)
        ok = bool(f) and (f in fold(self.v.path + " " + " ".join(x for _, x in self.v.params)) or f in fold(self.v.tree))
        return (c.value if ok else None), ok


_RANGE = re.compile(r"^\s*(?:[–—-]|to|until|→|-&gt;)\s*(?:(?:mon|tue|wed|thu|fri|sat|sun)[a-z]*\.?,?\s*)?$", re.I)
_TOKENS = re.compile(r"[,;|\s]+")
_PRICE_KEY = re.compile(r"(?:price|rate|budget|cost|fare).*(?:max|to|under)|(?:max|under).*(?:price|rate|budget|cost|fare)")
_SEARCH_CATEGORIES = {"trip_type", "cabin_class"}  # search parameters the results summary states
_BOUND_LINK = {"price": re.compile(r"under|up to|max|below|less than|\$"), "max_price": re.compile(r"under|up to|max|below|\$"),
               "min_rating": re.compile(r"rated|rating|score|\+"), "star_rating": re.compile(r"star")}
_CHIP_WORDS = ("remove", "clear", "×", "✕", "✖")
_UPTO_WORDS = ("up to", "under", "max", "below", "less than")
_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve")


_ITEM_CATEGORIES = {"rental_type", "property_type", "airline", "stops", "operator", "mode"}


def _item_attr(c: Constraint) -> bool:
    """Constraints on the item itself (stated on its listing page), not on the search."""
    return c.kind in ("amenity", "rating", "price") or c.name in _ITEM_CATEGORIES or c.name == "bedrooms"


def _item_ids(url: str) -> set[str]:
    v = PageView(url, "")
    toks = set(re.findall(r"(?<![\d-])\d+-\d+(?![\d-])|(?<![\d-])\d{3,}(?![\d-])", v.path))
    return {t for t in toks if not C.DATE_SEGMENT.fullmatch(t)}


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
    if re.search(r"\b(?:from|origin|leaving|departing|depart|departure)\b", tail):
        return "origin"
    if re.search(r"\b(?:to|destination|going|arriving|arrive|arrival)\b", tail) or re.search(r"(?:→|->)\s*$", before):
        return "destination"
    if re.search(r"^\S[\w\s]{0,40}?\s(?:to|→)\s", after + " ") or "→" in after[:60]:
        return "origin"
    return None


def _count_value(x: str) -> int | None:
    if re.fullmatch(r"\d+(?:[_,]\d+)+", x.strip()):  # children ages '1_7' or '5,9'
        return len(re.split(r"[_,]", x.strip()))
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
