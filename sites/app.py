"""The ASGI apps: one Starlette app per site behind a Host-header router, and the oracle's own app.

Why per-host apps: each site is its own origin (its own cookies and storage
in the browser, as on the web), and its routes follow its own URL style.
The router picks the app by the Host header; unknown hosts get a plain 404.
"""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any
from urllib.parse import unquote

from starlette.applications import Starlette
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import JSONResponse, PlainTextResponse, RedirectResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from sites import pages_flights, pages_ground, pages_stays
from sites.catalog import SITES, SiteSpec, site_by_host
from sites.context import HERE, Faults, Realism, SiteCtx, make_env, page
from sites.inventory import Inventory
from sites.oracle import OracleStore


def _safe_target(out: str) -> str:
    """Only same-site paths: an open redirect would let a page send the agent anywhere."""
    out = unquote(out or "/")
    return out if out.startswith("/") and not out.startswith("//") and "\\" not in out else "/"


@page("botcheck")
async def botcheck(request: Request, ctx: SiteCtx) -> Response:
    return ctx.render(request, "botcheck.html", "botcheck", out=_safe_target(request.query_params.get("out", "/")))


async def verify(request: Request) -> Response:
    r = RedirectResponse(_safe_target(request.query_params.get("out", "/")), status_code=303)
    r.set_cookie("human_ok", "1", max_age=3600, samesite="lax")
    return r


@page("other")
async def payment(request: Request, ctx: SiteCtx) -> Response:
    return ctx.render(request, "payment.html", "other")


async def suggest(request: Request) -> Response:
    ctx: SiteCtx = request.app.state.ctx
    q = request.query_params.get("q", "")
    product = request.query_params.get("product", ctx.spec.product)
    out: list[dict[str, Any]] = []
    if product == "flights":
        for c in ctx.inv.suggest(q, 6, "flights"):
            aps = ctx.inv.airports(c)
            if len(aps) > 1:
                out.append({"label": f"{c.name} ({c.metro}) - all airports", "value": c.metro, "text": f"{c.name} ({c.metro})"})
            out += [{"label": f"{c.name} ({a.code}) - {a.name}", "value": a.code, "text": f"{c.name} ({a.code})"}
                    for a in aps]
    else:
        for c in ctx.inv.suggest(q, 8, "bus" if product == "bus" else "stays"):
            out.append({"label": c.label, "value": str(c.id), "text": c.label})
    return JSONResponse(out[:10])


def site_app(spec: SiteSpec, ctx: SiteCtx) -> Starlette:
    routes: list[Any] = [
        Route("/api/suggest", suggest), Route("/security/check", botcheck), Route("/security/verify", verify),
        Route("/checkout/payment", payment), Mount("/static", StaticFiles(directory=HERE / "static"), name="static"),
    ]
    if spec.product == "stays":
        routes += pages_stays.routes(True, pages_stays.style_of(ctx))
    elif spec.product == "flights":
        routes += pages_flights.routes(pages_flights.style_of(ctx))
        if "stays" in spec.sells:
            routes += pages_stays.routes(False, pages_stays.style_of(ctx))
    elif spec.product == "bus":
        routes += pages_ground.bus_routes(pages_ground.bus_style_of(ctx))
    else:
        routes += pages_ground.route_finder_routes()

    async def not_found(request: Request, exc: Exception) -> Response:
        code = exc.status_code if isinstance(exc, HTTPException) else 500
        if code == 405:
            return PlainTextResponse("Method not allowed", status_code=405)
        return ctx.error(request, 404 if code == 404 else 500,
                         "We could not find that page." if code == 404 else "Our servers had a problem.")

    app = Starlette(routes=routes, exception_handlers={404: not_found, 405: not_found, 500: not_found})
    app.state.ctx = ctx
    return app


class HostRouter:
    """ASGI app dispatching on the Host header to one site's app."""

    def __init__(self, apps: dict[str, Starlette]):
        self.apps = apps

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] == "lifespan":
            msg = await receive()
            while msg["type"] != "lifespan.shutdown":
                await send({"type": msg["type"] + ".complete"})
                msg = await receive()
            await send({"type": "lifespan.shutdown.complete"})
            return
        host = ""
        for k, v in scope.get("headers", []):
            if k == b"host":
                host = v.decode("latin-1")
                break
        spec = site_by_host(host)
        if spec is None or spec.host not in self.apps:
            await PlainTextResponse(f"No offline site at {host or 'this address'}.", status_code=404)(scope, receive, send)
            return
        await self.apps[spec.host](scope, receive, send)


def build_sites_app(inv: Inventory, store: OracleStore, faults: Faults, realism: Realism,
                    specs: list[SiteSpec] | None = None) -> HostRouter:
    """One app per site of `specs` (default: the 20 hand-made sites), routed by Host header."""
    env = make_env()
    apps = {}
    for spec in SITES if specs is None else specs:
        ctx = SiteCtx(spec, inv, env, store, faults, realism, random.Random(f"{realism.seed}:{spec.name}"))
        apps[spec.host] = site_app(spec, ctx)
    return HostRouter(apps)


def build_oracle_app(store: OracleStore, faults: Faults) -> Starlette:
    """State reads and fault injection; served on its own 127.0.0.1 port, never on the sites' port."""

    async def state(request: Request) -> Response:
        st = store.get(request.path_params["sid"])
        if st is None:
            return JSONResponse({"error": "no page served to this session"}, status_code=404)
        return Response(st.model_dump_json(), media_type="application/json")

    async def inject(request: Request) -> Response:
        try:
            body = json.loads(await request.body() or b"{}")
            faults.inject(str(body["site"]), str(body.get("kind", "error")), int(body.get("count", 1)))
        except (ValueError, KeyError, TypeError) as e:
            return JSONResponse({"error": f"bad fault request: {e}"}, status_code=400)
        return JSONResponse({"ok": True})

    async def clear(request: Request) -> Response:
        faults.clear(request.query_params.get("site"))
        return JSONResponse({"ok": True})

    async def health(request: Request) -> Response:
        return JSONResponse({"ok": True, "sessions": len(store)})

    return Starlette(routes=[Route("/state/{sid}", state), Route("/admin/faults", inject, methods=["POST"]),
                             Route("/admin/faults", clear, methods=["DELETE"]), Route("/health", health)])


def static_dir() -> Path:
    return HERE / "static"
