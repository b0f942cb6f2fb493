"""What every page handler shares: the site's spec, the inventory, templates, realism settings and the oracle.

Why one object: a handler renders a template, records the page's true state
for the oracle, and passes through the realism layer (faults on demand, slow
responses, bot checks) in one place, so no page family can forget one.
"""

from __future__ import annotations

import asyncio
import hashlib
import random
import threading
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from datetime import date
from pathlib import Path
from typing import Any
from urllib.parse import quote

from jinja2 import Environment, FileSystemLoader, pass_context, select_autoescape
from starlette.requests import Request
from starlette.responses import HTMLResponse, RedirectResponse, Response

from rollwright.schema import PageState
from sites.catalog import SiteSpec
from sites.inventory import Inventory
from sites.locales import locale_of
from sites.models import AMENITY_LABELS, fmt_duration, fmt_minutes
from sites.oracle import SESSION_HEADER, OracleStore
from sites.urlstate import BadState

HERE = Path(__file__).parent


@dataclass
class Realism:
    """Rates of the things real sites do to visitors (all zero in tests unless a test asks)."""

    bot_rate: float = 0.0  # chance a results page first sends the visitor to a bot check (x site.bot_weight)
    slow_rate: float = 0.0  # chance a page is delayed by slow_s
    slow_s: float = 2.0
    hang_s: float = 600.0  # how long a "hang" fault holds a request
    cookie_banner: bool = True
    nags: bool = True  # sign-in modals on sites that have them
    seed: int = 0


BENCHMARK_REALISM = {"bot_rate": 0.02, "slow_rate": 0.05, "slow_s": 1.5}
"""Small real-life rates for benchmark runs: `SitesServer(**BENCHMARK_REALISM)` (tests keep zeros)."""


class Faults:
    """Faults on demand: the next `count` page requests of a site fail ("error": HTTP 500) or hang ("hang")."""

    def __init__(self) -> None:
        self._pending: dict[str, list[list[Any]]] = {}
        self._lock = threading.Lock()

    def inject(self, site: str, kind: str = "error", count: int = 1) -> None:
        if kind not in ("error", "hang"):
            raise ValueError(f"fault kind must be 'error' or 'hang', not {kind!r}")
        with self._lock:
            self._pending.setdefault(site, []).append([kind, int(count)])

    def clear(self, site: str | None = None) -> None:
        with self._lock:
            if site is None:
                self._pending.clear()
            else:
                self._pending.pop(site, None)

    def take(self, site: str) -> str | None:
        with self._lock:
            q = self._pending.get(site)
            if not q:
                return None
            kind = q[0][0]
            q[0][1] -= 1
            if q[0][1] <= 0:
                q.pop(0)
            return kind


def make_env() -> Environment:
    env = Environment(loader=FileSystemLoader(HERE / "templates"), autoescape=select_autoescape(["html", "j2"]),
                      auto_reload=False, cache_size=400, trim_blocks=True, lstrip_blocks=True)
    from markupsafe import Markup

    ages = '<option value="">Age</option>' + "".join(f'<option value="{a}">{a}</option>' for a in range(18))
    env.globals.update(amenity_label=AMENITY_LABELS, hm=fmt_minutes, dur=fmt_duration, age_options=Markup(ages))
    # money and dates as the page's site writes them (`loc`, a sites.locales.SiteLocale; en-US when absent)
    env.filters["money"] = pass_context(lambda c, v: c.get("loc", _US).money(v))
    env.filters["longdate"] = pass_context(lambda c, d: c.get("loc", _US).longdate(d))
    env.filters["shortdate"] = pass_context(lambda c, d: c.get("loc", _US).shortdate(d))
    env.filters["dec"] = pass_context(lambda c, v: c.get("loc", _US).decimal_text(v))
    return env


_US = locale_of("en-US")


def _chance(rate: float, *key: str) -> bool:
    """A visitor's lot for something shown at `rate`, the same on every page of their visit."""
    if rate >= 1:
        return True
    if rate <= 0:
        return False
    h = int.from_bytes(hashlib.blake2b(":".join(key).encode(), digest_size=4).digest(), "big")
    return h / 2**32 < rate


@dataclass
class SiteCtx:
    spec: SiteSpec
    inv: Inventory
    env: Environment
    store: OracleStore
    faults: Faults
    realism: Realism
    rng: random.Random = field(default_factory=random.Random)

    def __post_init__(self) -> None:
        self.loc = locale_of(self.spec.locale)

    @property
    def today(self) -> date:
        return self.inv.today

    def render(self, request: Request, template: str, kind: str, facts: dict[str, Any] | None = None,
               listing: dict[str, Any] | None = None, status: int = 200, **ctx: Any) -> HTMLResponse:
        facts = dict(facts or {})
        facts.setdefault("made_selection", kind in ("listing", "review"))
        sid = request.headers.get(SESSION_HEADER)
        if sid:
            path = request.url.path + (f"?{request.url.query}" if request.url.query else "")
            self.store.put(sid, PageState(site=self.spec.name, kind=kind, url_path=path, facts=facts, listing=listing))
        visitor = sid or (request.client.host if request.client else "")
        show_nag = (self.realism.nags and self.spec.signin_nag and kind == "results"
                    and "nag_seen" not in request.cookies and _chance(self.spec.nag_rate, "nag", self.spec.name, visitor))
        show_cookies = (self.realism.cookie_banner and "consent" not in request.cookies
                        and _chance(self.spec.cookie_rate, "cookies", self.spec.name, visitor))
        html = self.env.get_template(template).render(
            site=self.spec, theme=self.spec.theme, today=self.today, kind=kind, request_path=request.url.path,
            show_cookies=show_cookies, show_nag=show_nag, loc=self.loc, **ctx)
        # no-store: a Back navigation must ask the server again (no bfcache), so the oracle stays true
        return HTMLResponse(html, status_code=status, headers={"Cache-Control": "no-store"})

    def error(self, request: Request, status: int, message: str = "") -> HTMLResponse:
        title = {404: "Page not found", 500: "Something went wrong"}.get(status, "Error")
        return self.render(request, "error.html", "error", status=status, title=title, status_code=status,
                           message=message)


Handler = Callable[[Request, SiteCtx], Awaitable[Response]]


def page(kind: str) -> Callable[[Handler], Callable[[Request], Awaitable[Response]]]:
    """Wrap a page handler with the realism layer: faults, slow responses, and bot checks on results pages."""

    def deco(fn: Handler) -> Callable[[Request], Awaitable[Response]]:
        async def endpoint(request: Request) -> Response:
            ctx: SiteCtx = request.app.state.ctx
            fault = ctx.faults.take(ctx.spec.name)
            if fault == "error":
                return ctx.error(request, 500, "Our servers had a problem. Please try again.")
            if fault == "hang":
                await asyncio.sleep(ctx.realism.hang_s)
            r = ctx.realism
            if r.slow_rate and ctx.rng.random() < r.slow_rate:
                await asyncio.sleep(r.slow_s)
            if (kind == "results" and r.bot_rate and "human_ok" not in request.cookies
                    and ctx.rng.random() < r.bot_rate * ctx.spec.bot_weight):
                target = request.url.path + (f"?{request.url.query}" if request.url.query else "")
                return RedirectResponse(f"/security/check?out={quote(target, safe='')}", status_code=302)
            try:
                return await fn(request, ctx)
            except BadState as e:  # a URL naming nothing the site has: its own "not found" page
                return ctx.error(request, 404, str(e))

        endpoint.__name__ = fn.__name__
        return endpoint

    return deco


FormCtx = Callable[[SiteCtx, Any, str], dict[str, Any]]


def search_pages(template: str, form: FormCtx, read: Callable[[Any, SiteCtx], str]) -> tuple[Any, Any]:
    """A product's home page and its form reader (`/go/<product>`): the reader answers with a 303 to the results
    URL that `read` builds from the query, or the form again with the reason when `read` raises BadState."""

    @page("home")
    async def home(request: Request, ctx: SiteCtx) -> Response:
        return ctx.render(request, template, "home", **form(ctx, {}, ""))

    @page("home")
    async def go(request: Request, ctx: SiteCtx) -> Response:
        q = request.query_params
        try:
            target = read(q, ctx)
        except BadState as e:
            return ctx.render(request, template, "home", **form(ctx, q, str(e)))
        return RedirectResponse(target, status_code=303)

    return home, go
