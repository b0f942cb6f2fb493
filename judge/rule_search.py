"""Rule checks for what a search sets: places, dates and counts, each read in tiers (URL keys, URL path,
widgets, page text); the first tier that shows a value decides."""

from __future__ import annotations

import re
from functools import lru_cache

from judge import rule_cues as C
from judge.dates import DateMention, find_dates
from judge.page import cached_property, line_at
from judge.places import canonical_place, fold, place_rx
from judge.query_roles import endpoint_of
from judge.rule_text import (
    _AGE_SEP,
    _RANGE,
    Check,
    _count_rx,
    _count_value,
    _endpoint_slot,
    _labelled,
    _noun_rx,
    _place_in,
    _same,
)
from judge.values import to_int
from rollwright.schema import Constraint

_UNSHOWN_DEFAULT = {"children": 0, "rooms": 1}
_CAPACITY = re.compile(r"(?:up to|max(?:imum)?|sleeps|fits)\s*$")


@lru_cache(maxsize=64)
def _label_rx(nouns: tuple[str, ...]) -> re.Pattern:
    n = "|".join(sorted(nouns, key=len, reverse=True))
    # 'Passengers' on one line and '2' alone on the next (a summary's label and value), or 'Adults: 2' in one
    return re.compile(rf"\[(?:{n})\]\n\[[^\]\n]*\] \[[^\]\n]*\] \[(\d{{1,2}})\](?:\n|$)|\b(?:{n})\s?:\s?(\d{{1,2}})\b")


def _labelled_counts(low: str, nouns: tuple[str, ...]) -> list[int]:
    if not any(w in low for w in nouns):
        return []
    return [int(a or b) for a, b in _label_rx(nouns).findall(low)]


class SearchChecks:
    """Mixin of `judge.rule_ctx.Ctx`: needs `v`, `locale`, `task`, `searched`."""

    # ------------------------------------------------------------ places
    def _keyed_place(self, canon: str, role: str | None = None) -> Check | None:
        """The place the query names: any value that is a known place (or holds the one asked for); for one end
        of a trip, the value whose key's words say that end ('from', 'dest'), else the order of two unnamed ones."""
        # a value that starts with a digit ('2', '2027-02-08', '180') names no place
        cands = [(k, x) for k, x in self.v.params
                 if not x[:1].isdigit() and (_place_in(canon, x) >= 0 or canonical_place(x))]
        if not cands:
            return None
        if role is not None:
            named = [x for k, x in cands if endpoint_of(k) == role]
            if named:
                cands = [("", named[0])]
            else:
                other_named = any(endpoint_of(k) not in (None, role) for k, _ in cands)
                loose: list[str] = []
                for k, x in cands:
                    p = canonical_place(x) or x
                    if endpoint_of(k) is None and p not in loose:
                        loose.append(p)
                if len(loose) >= 2:
                    cands = [("", loose[0 if role == "origin" else 1])]
                elif len(loose) == 1 and other_named:
                    cands = [("", loose[0])]
                else:
                    return None
        places = [x for _, x in cands]
        hit = next((x for x in places if _place_in(canon, x) >= 0), None)
        return (hit or places[0]), hit is not None

    def _location(self, c: Constraint) -> Check:
        canon = canonical_place(c.value) or str(c.value)
        got = self._keyed_place(canon)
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
        got = self._keyed_place(canon, role)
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
    @cached_property
    def _url_dates(self) -> list[DateMention]:
        """The dates the query's values hold, read once for every date constraint of the page."""
        loc = self.locale
        return [m for _, x in self.v.params for m in find_dates(x, loc)]

    @cached_property
    def _path_dates(self) -> list[DateMention]:
        return find_dates(self.v.path, self.locale)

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
        pos = 0 if name in ("start_date", "departure_date", "date") else 1
        labels = C.LABELS.get(name, C.LABELS["date"])

        def nth(ms):
            """The first date of a search is the earlier one, whatever the keys are called; a search of one
            date (a one-way trip) has no second."""
            days = sorted({(m.year or 0, m.month, m.day): m for m in ms}.items())
            return [days[pos][1]] if len(days) > pos else []

        def keyed():
            return nth(self._url_dates)

        def path():
            return nth(self._path_dates)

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
            if not out and pos == 0 and name != "end_date":
                # a summary that states a single date ('One way · Thu, Feb 11 · 1 passenger') states the first one
                for i, m in enumerate(ms):
                    s, e = line_at(body, m.start)
                    if all(not (s <= x.start < e) for j, x in enumerate(ms) if j != i) and "·" in body[s:e]:
                        out.append(m)
                        break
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

        def counted(role: str) -> list[int]:
            got = [n for n in map(_count_value, v.role_values(role)) if n is not None]
            if not got and role == "children" and v.role_values("ages"):
                got = [sum(len(_AGE_SEP.split(x.strip())) for x in v.role_values("ages"))]  # one age per child
            return got

        def keyed():
            got = counted(name)
            if not got and name in ("guests", "passengers"):
                a, k = counted("adults"), counted("children")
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
            got = [n for ln in v.valued_lines if rx.search(ln.name.lower()) for n in [to_int(ln.value)] if n is not None]
            # a chosen option that states the count ('3+ bedrooms', checked or pressed)
            return got or [int(m.group(1)) for ln in v.on_lines
                           for m in [_count_rx(nouns, digits_only=True).search(ln.name.lower().replace("+", ""))] if m]

        def text():
            if not self.searched or name == "bedrooms" and self.kind == "results":
                return []  # result cards state each listing's bedrooms, not the search's
            body = v.content_lower + "\n" + v.buttons_lower
            found = [to_int(m.group(1) or m.group(2)) for m in _count_rx(nouns).finditer(body)
                     if not _CAPACITY.search(body, max(0, m.start() - 12), m.start())] \
                if any(n in body for n in nouns) else []  # 'for up to 6 guests' is what a place holds, not the party
            if name == "guests" and not found:
                for m in _count_rx(C.COUNT_NOUNS["adults"]).finditer(body):
                    s, e = line_at(body, m.start())
                    kids = _count_rx(C.COUNT_NOUNS["children"]).search(body, m.end(), e)
                    found.append(to_int(m.group(1) or m.group(2)) + (to_int(kids.group(1) or kids.group(2)) if kids else 0))
            found = [n for n in found if n is not None] or _labelled_counts(v.content_lower, nouns)
            if not found and name in _UNSHOWN_DEFAULT:
                return [_UNSHOWN_DEFAULT[name]]  # a party shown without children has none; one room unless said
            return found

        return [keyed, path, widgets, text]

