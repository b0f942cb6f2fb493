"""Rule checks for filters and an item's own attributes: amenities, categories, price and rating bounds."""

from __future__ import annotations

import re

from judge import rule_cues as C
from judge.dates import has_date
from judge.page import line_at
from judge.places import fold
from judge.query_roles import key_role
from judge.rule_text import (
    _BOUND_LINK,
    _CHIP_WORDS,
    _SEARCH_CATEGORIES,
    _UPTO_WORDS,
    Check,
    _amenity_keys,
    _category_rx,
    _names_rx,
    _price_key,
    value_words,
)
from judge.values import category, matches, to_bool, to_int, to_number
from rollwright.schema import Constraint

_YES_NO = re.compile(r"\s*[:\-–]\s*(yes|no|included|not available|available|✓|✗)\b")
_NEGATED = re.compile(r"\b(?:no|not|without)\b[^\n]{0,12}$")
_NUMBER = re.compile(r"\d+(?:\.\d+)?")
_RETURN_LEG = re.compile(r"\b(?:return|inbound|round.?trip|coming back)\b")
_BOUND_WORD = {"price": re.compile("price|budget", re.I), "star": re.compile("star", re.I),
               "rating": re.compile("rat|score|review", re.I)}  # the label of a field holding a bound


class FilterChecks:
    """Mixin of `judge.rule_ctx.Ctx`: needs `v`, `kind`, `searched`, `url_has_state`."""

    # ------------------------------------------------------------ amenities, categories
    def _amenity(self, c: Constraint) -> Check:
        names = C.AMENITY_NAMES.get(c.name, (c.name.replace("_", " "),))
        keys = _amenity_keys(c.name, names)
        on = False
        for k, x in self.v.params:
            if k in keys or k.rstrip("s") in keys or k.replace("included", "") in keys:
                on = to_bool(x) is True or (to_int(x) or 0) > 0
            else:
                on = not keys.isdisjoint(value_words(x))
            if on:
                break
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
            yn = _YES_NO.match(after)
            if yn:
                return yn.group(1) in ("yes", "included", "available", "✓")
            if said is None and not _NEGATED.search(low[s:m.start()]):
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
        if c.name == "trip_type" and self.kind in ("listing", "review") and has_date(v.content, self.locale):
            # a trip's own page that names no trip type: a return leg makes it a round trip, none a one-way one
            got = "round trip" if _RETURN_LEG.search(v.content_lower) else "one way"
            return got, category(got) == want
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
            role = c.name if c.name in ("min_rating", "star_rating") else "max_price" if kind == "price" else c.name
            vals = v.role_values(role)
            if kind == "price":
                vals = vals + [x for k, x in v.params if _price_key(k) and key_role(k) != role]
            for x in vals:
                nums = [float(n) for n in _NUMBER.findall(x)]
                nums = [n for n in nums if n > 0]  # 0 is 'no bound' in search states
                if nums:
                    out.append(max(nums) if kind == "price" else min(nums))
            return out

        word = _BOUND_WORD["price" if kind == "price" else ("star" if c.name == "star_rating" else "rating")]

        def widgets():
            if not self.searched:
                return []
            sent = None
            if self.url_has_state:
                # with the search in the URL, a typed bound is applied only if the URL holds it too (under
                # whatever key): one typed and never sent is not
                sent = {x for _, x in v.params if x.isdigit() and v.has_value_text(x)}
                if not sent:
                    return []
            got = [n for ln in v.valued_lines if word.search(ln.name) and (sent is None or ln.value in sent)
                   for n in [to_number(ln.value)] if n is not None]
            return got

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


