"""The rule judge: deterministic per-constraint checks on the accessibility tree and the decoded URL.

Why: it costs microseconds, needs no model, and is the second opinion that
agreement filtering pairs with an LLM judge. Each constraint kind reads its
evidence in tiers, strongest first: search state in the URL (keyed query
values, then the path), then widgets that hold a state (a checked filter, a
pressed chip, a field's value), then what the page states (headings,
summaries, a listing's own details). The first tier that shows any value for
the constraint decides it, so a stale value lower down cannot override the
URL. Form contents on a home page count for nothing: a typed value is not a
search until the site has run it. `made_selection` comes from the page kind
(listing and review pages), read from path shapes and page cues.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any, Callable

from judge import rule_cues as C
from judge.base import TREE_URL, JudgeInputs, verdict
from judge.dates import DateMention, Locale, find_dates
from judge.page import Line, PageView
from judge.places import canonical_place, fold, place_codes, place_forms
from judge.values import category, kind_of, matches, to_bool, to_int, to_number, CATEGORY_SYNONYMS
from rollwright.schema import Constraint, ConstraintVerdict, Step, Task, Verdict

Check = tuple[Any, bool]  # (agent_state, matching)


def page_kind(v: PageView) -> str:
    """home | results | listing | review | botcheck, from the URL path and page cues."""
    text = v.lower
    if any(c in text for c in C.BOTCHECK_CUES):
        return "botcheck"
    path = v.path
    if C.REVIEW_PATH.search(path) or sum(c in text for c in C.REVIEW_CUES) >= 2:
        return "review"
    if C.LISTING_PATH.search(path):
        return "listing"
    results = bool(C.RESULTS_PATH.search(path)) or any(c in text for c in C.RESULTS_CUES)
    if not results and any(c in text for c in C.LISTING_CUES):
        return "listing"
    if results:
        return "results"
    return "home" if path in ("", "/") else "other"


@lru_cache(maxsize=4096)
def _code_rx(code: str) -> re.Pattern:
    return re.compile(rf"(?<![A-Za-z]){code}(?![A-Za-z])")


def _has_place(canon: str, folded: str, raw: str = "") -> bool:
    padded = f" {folded} "
    if any(f" {f} " in padded for f in place_forms(canon)):
        return True
    return bool(raw) and any(_code_rx(c).search(raw) for c in place_codes(canon))


def _place_pos(canon: str, folded: str, raw: str) -> int:
    best = -1
    for f in place_forms(canon):
        i = f" {folded} ".find(f" {f} ")
        if i >= 0 and (best < 0 or i < best):
            best = i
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
        if self._locale:
            return self._locale
        return _site_locale(site)

    async def judge(self, task: Task, step: Step, history: list[Step]) -> Verdict:
        return self.judge_sync(task, step)

    def judge_sync(self, task: Task, step: Step) -> Verdict:
        view = PageView(step.url, step.axtree, self.inputs.url, self.inputs.tree)
        ctx = _Ctx(view, self.locale_for(task.site), task)
        out = []
        for c in task.constraints:
            state, ok = ctx.check(c)
            out.append(ConstraintVerdict(name=c.name, ground_truth=c.value, agent_state=state, matching=ok))
        return verdict(self.name, step, out)


@lru_cache(maxsize=256)
def _site_locale(site: str) -> Locale:
    try:
        from sites.catalog import site_by_name

        spec = site_by_name(site)
        return "eu" if "eu" in spec.date_widget or spec.url_style.endswith("_eu") else "us"
    except Exception:  # noqa: BLE001 - not an offline site: US formats
        return "us"


class _Ctx:
    """The checks for one page; lazily computed page facts shared by every constraint."""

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
        fn = getattr(self, f"_{kind}", self._text)
        return fn(c)

    # ------------------------------------------------------------ selection
    def _selection(self, c: Constraint) -> Check:
        sel = self.kind in ("listing", "review")
        return sel, matches("selection", c.value, sel)

    # ------------------------------------------------------------ places
    def _location(self, c: Constraint) -> Check:
        canon = canonical_place(c.value) or str(c.value)
        v = self.v
        keyed = v.param_values(C.URL_KEYS.get(c.name, C.URL_KEYS["location"]))
        places = [x for x in keyed if canonical_place(x) or _has_place(canon, fold(x), x)]
        if places:
            hit = next((x for x in places if _has_place(canon, fold(x), x)), None)
            return (hit or places[0]), hit is not None
        if _has_place(canon, fold(v.path.replace("-", " ")), v.path):
            return canon, True
        if self.searched and (_has_place(canon, v.content_fold) or
                              any(_has_place(canon, fold(ln.value)) for ln in v.valued_lines)):
            return canon, True
        return None, False

    def _origin(self, c: Constraint) -> Check:
        return self._endpoint(c, "origin")

    def _destination(self, c: Constraint) -> Check:
        return self._endpoint(c, "destination")

    def _endpoint(self, c: Constraint, role: str) -> Check:
        canon = canonical_place(c.value) or str(c.value)
        v = self.v
        keyed = v.param_values(C.URL_KEYS[role])
        places = [x for x in keyed if canonical_place(x) or _has_place(canon, fold(x), x)]
        if places:
            hit = next((x for x in places if _has_place(canon, fold(x), x)), None)
            return (hit or places[0]), hit is not None
        other_name = "destination" if role == "origin" else "origin"
        other = next((x.value for x in self.task.constraints if x.name == other_name), None)
        other_canon = canonical_place(other) if other else None
        path_f = fold(v.path.replace("-", " / "))
        p_me = _place_pos(canon, path_f, v.path)
        if p_me < 0 and any(_code_rx(code).search(v.path) for code in place_codes(canon)):
            p_me = min(m.start() for code in place_codes(canon) for m in [_code_rx(code).search(v.path)] if m)
            path_f = v.path
        if p_me >= 0:
            p_other = _place_pos(other_canon, path_f, v.path) if other_canon else -1
            if p_other < 0 and other_canon:
                m = [_code_rx(code).search(v.path) for code in place_codes(other_canon)]
                p_other = min((x.start() for x in m if x), default=-1)
            ok = p_other < 0 or (p_me < p_other) == (role == "origin")
            return canon, ok
        if not self.searched:
            return None, False
        pairs = [(fold(ln.name), ln.value or "") for ln in self.v.valued_lines]
        pairs += [("", ln.name) for ln in self.v.content_lines]
        for label, text in pairs:
            f = fold(text)
            pos = _place_pos(canon, f, text)
            if pos < 0:
                continue
            if _endpoint_slot(label or f[:pos], f, pos) == role:
                return canon, True
        return None, False

    # ------------------------------------------------------------ dates
    def _date(self, c: Constraint) -> Check:
        want = str(c.value)
        tiers = self._date_tiers(c.name)
        for tier in tiers:
            if tier:
                hit = next((m for m in tier if _same(m, want)), None)
                m = hit or tier[0]
                return m.iso(int(want[:4]) if want[:4].isdigit() else None), hit is not None
        return None, False

    def _date_tiers(self, name: str) -> list[list[DateMention]]:
        v, loc = self.v, self.locale
        keys = C.URL_KEYS.get(name, C.URL_KEYS["date"])
        keyed = [m for x in v.param_values(keys) for m in find_dates(x, loc)[:1]]
        path = find_dates(v.path, loc)
        pos = 0 if name in ("start_date", "departure_date", "date") else 1
        path_tier = [path[pos]] if len(path) > pos else []
        tree_tier: list[DateMention] = []
        if self.searched:
            labels = C.LABELS.get(name, C.LABELS["date"])
            rivals = {lab for n, labs in C.LABELS.items() if n != name and n in _NAMES_OF(self.task) for lab in labs}
            for ln in v.valued_lines:
                lab = fold(ln.name)
                ms = find_dates(ln.value or "", loc)
                if ms and _labelled(lab, labels, rivals):
                    tree_tier.append(ms[0])
            if not tree_tier:
                tree_tier = self._dates_in_text(labels, rivals, pos)
        return [keyed, path_tier, tree_tier]

    def _dates_in_text(self, labels, rivals, pos: int) -> list[DateMention]:
        out = []
        for ln in self.v.content_lines + self.v.on_lines:
            ms = find_dates(ln.name, self.locale)
            if not ms:
                continue
            if len(ms) >= 2 and re.search(r"[–—-]|\bto\b|→", ln.name[ms[0].end:ms[1].start]):
                out.append(ms[min(pos, 1)])
                continue
            for m in ms:
                before = fold(ln.name[:m.start])
                if _labelled(before[-40:], labels, rivals):
                    out.append(m)
        return out

    # ------------------------------------------------------------ counts
    def _count(self, c: Constraint) -> Check:
        want = to_int(c.value)
        for tier in self._count_tiers(c.name):
            if tier:
                return tier[0] if want not in tier else want, want in tier
        return None, False

    def _count_tiers(self, name: str) -> list[list[int]]:
        v = self.v
        keyed = [n for n in (_count_value(x) for x in v.param_values(C.URL_KEYS.get(name, F0))) if n is not None]
        if not keyed and name in ("guests", "passengers"):
            parts = [[n for n in (_count_value(x) for x in v.param_values(C.URL_KEYS[k])) if n is not None]
                     for k in C.COUNT_ALL_GUESTS]
            if parts[0]:
                keyed = [parts[0][0] + (parts[1][0] if parts[1] else 0)]
        nouns = C.COUNT_NOUNS.get(name, (name,))
        path = [int(m.group(1)) for m in re.finditer(rf"(\d+)\s?(?:{'|'.join(nouns)})\b", v.path, re.I)]
        widgets, text = [], []
        if self.searched:
            for ln in v.valued_lines:
                lab = fold(ln.name)
                if any(re.search(rf"\b{n}\b", lab) for n in nouns):
                    n = to_int(ln.value)
                    if n is not None:
                        widgets.append(n)
            if not widgets:
                rx = _count_rx(nouns)
                for ln in [*v.content_lines, *v.button_lines]:
                    f = fold(ln.name)
                    found = [to_int(m.group(1) or m.group(2)) for m in rx.finditer(f)]
                    if name == "guests" and not found:
                        a = [to_int(m.group(1) or m.group(2)) for m in _count_rx(C.COUNT_NOUNS["adults"]).finditer(f)]
                        k = [to_int(m.group(1) or m.group(2)) for m in _count_rx(C.COUNT_NOUNS["children"]).finditer(f)]
                        if a:
                            found = [a[0] + (k[0] if k else 0)]
                    text += [n for n in found if n is not None]
        return [keyed, path, widgets, text]

    # ------------------------------------------------------------ amenities, categories
    def _amenity(self, c: Constraint) -> Check:
        names = C.AMENITY_NAMES.get(c.name, (fold(c.name.replace("_", " ")),))
        keys = {re.sub(r"[^a-z0-9]", "", n) for n in (*names, c.name)}
        v = self.v
        on = False
        for k, x in v.params:
            if k in keys or k.rstrip("s") in keys or k.replace("included", "") in keys:
                b = to_bool(x)
                on = on or b is True or (to_int(x) or 0) > 0
            elif any(re.sub(r"[^a-z0-9]", "", t) in keys for t in re.split(r"[,;|\s]+", x.lower()) if t):
                on = True
        if not on:
            on = any(_names_it(fold(ln.name), names) for ln in v.on_lines) or self._chip(names)
        return on, matches("amenity", c.value, on)

    def _chip(self, names) -> bool:
        """A removable chip ('Pool ×', 'Remove filter: Pool') is an applied filter."""
        for raw in self.v.lines:
            low = raw.lower()
            if ("remove" in low or "×" in raw or "✕" in raw or "clear" in low) and "[button]" in low:
                f = fold(low)
                if _names_it(f, names):
                    return True
        return False

    def _category(self, c: Constraint) -> Check:
        want = category(c.value)
        forms = {fold(want)} | {fold(s) for k, vs in CATEGORY_SYNONYMS.items() if fold(k) == want for s in vs}
        v = self.v
        for x in [*(x for _, x in v.params), *v.path_segments]:
            if category(x) == want or any(f" {f} " in f" {fold(x)} " for f in forms):
                return x, True
        for ln in [*v.on_lines, *v.valued_lines]:
            text = ln.value if ln.value else ln.name
            if category(text) == want or any(f" {f} " in f" {fold(text)} " for f in forms):
                return text, True
        if self.kind in ("listing", "review") and any(f" {f} " in f" {v.content_fold} " for f in forms):
            return want, True
        return None, False

    # ------------------------------------------------------------ bounds
    def _price(self, c: Constraint) -> Check:
        return self._bound(c, lambda s: [float(a or b) for a, b in C.PRICE_RX.findall(s.replace(",", ""))])

    def _rating(self, c: Constraint) -> Check:
        if c.name == "star_rating":
            get = lambda s: [float(a) if a else float(len(b)) for a, b in C.STARS_RX.findall(s)]  # noqa: E731
        else:
            get = lambda s: [float(a or b or d) for a, b, d in C.RATING_RX.findall(s)]  # noqa: E731
        return self._bound(c, get)

    def _bound(self, c: Constraint, numbers) -> Check:
        kind = "price" if c.name == "max_price" or c.kind == "price" else "rating"
        v = self.v
        keyed = []
        for x in v.param_values(C.URL_KEYS.get(c.name, F0)):
            nums = [float(n) for n in re.findall(r"\d+(?:\.\d+)?", x)]
            if nums:
                keyed.append(max(nums) if kind == "price" else min(nums))
        tiers = [keyed]
        if self.searched:
            word = "price" if kind == "price" else ("star" if c.name == "star_rating" else "rat|score|review")
            tiers.append([to_number(ln.value) for ln in v.valued_lines if re.search(word, ln.name, re.I)
                          and to_number(ln.value) is not None])
            tiers.append([n for ln in v.on_lines for n in numbers(ln.name)])
            if kind == "price":
                tiers.append([n for raw in v.lines if re.search(r"up to|under|max|below|less than", raw, re.I)
                              and "[button]" in raw for n in numbers(raw)])
            if self.kind in ("listing", "review"):
                tiers.append([n for ln in v.content_lines for n in numbers(ln.name)][:1])
        for tier in tiers:
            if tier:
                hit = next((n for n in tier if matches(kind, c.value, n, c.name)), None)
                got = hit if hit is not None else tier[0]
                return (int(got) if float(got).is_integer() else got), hit is not None
        return None, False

    def _text(self, c: Constraint) -> Check:
        f = fold(c.value)
        ok = bool(f) and (f in self.v.url_fold or f in fold(self.v.tree))
        return (c.value if ok else None), ok


F0: frozenset[str] = frozenset()


def _NAMES_OF(task: Task) -> set[str]:
    return {c.name for c in task.constraints}


def _same(m: DateMention, iso: str) -> bool:
    try:
        y, mo, d = (int(x) for x in iso.split("-"))
    except ValueError:
        return False
    return m.month == mo and m.day == d and (m.year is None or m.year == y)


def _labelled(text: str, labels, rivals) -> bool:
    """The label text names this slot (its last label word is ours, not a rival's)."""
    best, best_rival = -1, -1
    padded = f" {text} "
    for lab in labels:
        i = padded.rfind(f" {lab} ") if " " not in lab else padded.rfind(lab)
        best = max(best, i)
    for lab in rivals:
        if lab in labels:
            continue
        i = padded.rfind(f" {lab} ") if " " not in lab else padded.rfind(lab)
        best_rival = max(best_rival, i)
    return best >= 0 and best > best_rival


def _endpoint_slot(label: str, line: str, pos: int) -> str | None:
    if re.search(r"\b(?:from|origin|leaving|departing|depart)\b", label[-30:]):
        return "origin"
    if re.search(r"\b(?:to|destination|going|arriving|arrive)\b", label[-30:]):
        return "destination"
    after = line[pos:]
    if re.search(r"^\s*\S[^→]*?(?:→| to | )", after) and re.search(r"→|\bto\b", after[:60]):
        return "origin"
    return None


def _count_value(x: str) -> int | None:
    if re.fullmatch(r"\d+(?:[_,]\d+)+", x.strip()):  # children ages '1_7' or '5,9'
        return len(re.split(r"[_,]", x.strip()))
    return to_int(x)


@lru_cache(maxsize=64)
def _count_rx(nouns: tuple[str, ...]) -> re.Pattern:
    words = "|".join(sorted(_WORDS, key=len, reverse=True))
    n = "|".join(sorted(nouns, key=len, reverse=True))
    return re.compile(rf"\b(?:(\d+)|({words}))\s(?:{n})\b")


_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve")


def _names_it(folded: str, names) -> bool:
    padded = f" {folded} "
    return any(f" {n} " in padded for n in names)
