"""The checks of one page for the rule judge: page facts computed once, dispatch by constraint kind."""

from __future__ import annotations

from judge.dates import Locale, LocaleArg, has_date, whole_iso
from judge.locale_guess import guess_locale
from judge.page import PageView, cached_property
from judge.rule_filters import FilterChecks
from judge.rule_search import SearchChecks
from judge.rule_text import Check, page_kind
from judge.values import kind_of, matches
from rollwright.schema import Constraint, Task

_METHODS: dict[str, str] = {}  # constraint kind -> the name of its check (`_text` for kinds without one)


class Ctx(SearchChecks, FilterChecks):
    """The checks for one page; page facts computed once, on first use."""

    def __init__(self, view: PageView, locale: Locale | None, task: Task):
        self.v, self._locale, self.task = view, locale, task
        self._kind: str | None = None

    @property
    def locale(self) -> LocaleArg:
        """The order of this page's numeric dates: as given, or (asked only when a numeric date is read) as the
        page itself shows it."""
        return self._locale if self._locale is not None else self._guess

    def _guess(self) -> Locale:
        if self._locale is None:
            self._locale = guess_locale(self.v.url, self.v.tree)
        return self._locale

    @property
    def kind(self) -> str:
        if self._kind is None:
            self._kind = page_kind(self.v)
        return self._kind

    @property
    def searched(self) -> bool:
        return self.kind not in ("home", "botcheck", "error")

    def check(self, c: Constraint) -> Check:
        kind = c.kind if c.kind != "text" else kind_of(c.name)
        if not self.searched and kind not in ("selection", "text"):
            # a home or bot-check page reflects no search: its form and its URL set nothing
            off = kind == "amenity"
            return (False if off else None), matches(kind, c.value, False) if off else False
        method = _METHODS.get(kind)
        if method is None:
            method = _METHODS[kind] = f"_{kind}" if hasattr(Ctx, f"_{kind}") else "_text"
        return getattr(self, method)(c)

    @cached_property
    def url_has_state(self) -> bool:
        """The URL spells the search (a date or a place in it): then a filter absent from it is not applied."""
        v = self.v
        if any(whole_iso(x) for _, x in v.params):
            return True  # a value that is one ISO date is found as it is in the joined text, which has_date reads first
        return has_date(v.path + " " + " ".join(x for _, x in v.params), self.locale)

    def _selection(self, c: Constraint) -> Check:
        sel = self.kind in ("listing", "review")
        return sel, matches("selection", c.value, sel)

