"""Benchmark the offline web: server-side page render time per page kind (target: median <= 10 ms),
cold vs cached searches, HTTP round trips through uvicorn, and the inventory build.

    .venv/bin/python -m bench.sites [--rounds 3]

Render time is measured in-process through the ASGI app (httpx.ASGITransport, so no sockets), and the
same pages are then fetched from a real uvicorn server on 127.0.0.1 for the round-trip figure.
"""

from __future__ import annotations

import argparse
import asyncio
import re
import statistics
import tempfile
import time
from datetime import date
from html import unescape
from pathlib import Path

import httpx

from sites.catalog import SITES
from sites.inventory_build import build_inventory

TODAY = date(2027, 1, 10)


def _q(xs: list[float], p: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p * len(xs)))]


def flow_urls(srv) -> list[tuple[str, str, str]]:
    """(host, kind, path) for home, results, listing and review of every site, found by walking the pages."""
    from tests.sites.flows import bus_url, flight_url, stay_plan

    out = []
    c = httpx.Client(timeout=10)
    for s in SITES:
        def get(path: str) -> httpx.Response:
            return c.get(f"http://127.0.0.1:{srv.port}{path}", headers={"Host": s.host}, follow_redirects=True)

        out.append((s.host, "home", "/"))
        if s.product == "stays":
            first = stay_plan(s, srv.inventory)["url"]
        elif s.product == "flights":
            first = flight_url(s)
        elif s.product == "bus":
            first = bus_url(s, srv.inventory)
        else:
            first = "/map/Paris/London"
        r = get(first)
        res = r.url.raw_path.decode()
        out.append((s.host, "results", res))
        pat = {"stays": r'<h3 id="t-\d+"><a href="([^"]+)"', "routes": r'<h2 id="m-\d+"><a href="([^"]+)"'}.get(
            s.product, r'class="btn" href="([^"]+)">Select')
        m = re.search(pat, r.text)
        if not m:
            continue
        listing = unescape(m.group(1))
        out.append((s.host, "listing", listing))
        r2 = get(listing)
        m2 = re.search(r'class="btn primary" href="([^"]+)"', r2.text)
        if m2:
            out.append((s.host, "review", unescape(m2.group(1))))
    c.close()
    return out


async def render_times(app, urls, rounds: int) -> dict[str, list[float]]:
    t: dict[str, list[float]] = {}
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://x") as c:
        for _ in range(rounds):
            for host, kind, path in urls:
                t0 = time.perf_counter()
                r = await c.get(path, headers={"Host": host, "X-Rollwright-Session": "bench"})
                t.setdefault(kind, []).append((time.perf_counter() - t0) * 1000)
                assert r.status_code == 200, (host, path, r.status_code)
    return t


def nodelay_vs_nagle(urls, rounds: int) -> tuple[float, float]:
    """Median keep-alive round trip to the same app on a socket bound as SitesServer does, and on a plain one."""
    import socket
    import threading

    import uvicorn

    from sites.app import build_sites_app
    from sites.context import Faults, Realism
    from sites.inventory import Inventory, cached_inventory
    from sites.oracle import OracleStore
    from sites.server import _bind

    app = build_sites_app(Inventory(cached_inventory(0, TODAY)), OracleStore(), Faults(), Realism())
    plain = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    plain.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    plain.bind(("127.0.0.1", 0))
    plain.listen(64)
    plain.setblocking(False)
    out = []
    for sock in (_bind("127.0.0.1", 0), plain):
        srv = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="off"))
        srv.install_signal_handlers = lambda: None  # type: ignore[method-assign]
        th = threading.Thread(target=lambda: asyncio.run(srv.serve(sockets=[sock])), daemon=True)
        th.start()
        while not srv.started:
            time.sleep(0.01)
        port = sock.getsockname()[1]
        ts = []
        with httpx.Client(timeout=10) as c:
            for host, _, path in urls[:40] * rounds:
                t0 = time.perf_counter()
                c.get(f"http://127.0.0.1:{port}{path}", headers={"Host": host})
                ts.append((time.perf_counter() - t0) * 1000)
        srv.should_exit = True
        th.join(5)
        out.append(statistics.median(ts))
    return out[0], out[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    from sites.app import build_sites_app
    from sites.server import SitesServer

    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        build_inventory(Path(d) / "inv.sqlite", seed=0, today=TODAY)
        build_s = time.perf_counter() - t0

    with SitesServer(today=TODAY) as srv:
        urls = flow_urls(srv)
        app = build_sites_app(srv.inventory, srv.oracle, srv.faults, srv.realism)
        inv = srv.inventory
        inv._stays_cache.cache_clear()
        inv._flights_cache.cache_clear()
        cold = asyncio.run(render_times(app, urls, 1))
        warm = asyncio.run(render_times(app, urls, args.rounds))
        c = httpx.Client(timeout=10)
        http: list[float] = []
        for host, kind, path in urls * args.rounds:
            t1 = time.perf_counter()
            c.get(f"http://127.0.0.1:{srv.port}{path}", headers={"Host": host})
            http.append((time.perf_counter() - t1) * 1000)
        c.close()

    print(f"pages measured: {len(urls)} (home/results/listing/review of 20 sites), rounds: {args.rounds}")
    print(f"{'page kind':<10} {'n':>4} {'cold median ms':>15} {'warm median ms':>15} {'warm p95 ms':>12} {'cold/warm':>10}")
    allw = []
    for kind in ("home", "results", "listing", "review"):
        w, cl = warm.get(kind, []), cold.get(kind, [])
        allw += w
        if w:
            print(f"{kind:<10} {len(w):>4} {statistics.median(cl):>15.2f} {statistics.median(w):>15.2f} "
                  f"{_q(w, .95):>12.2f} {statistics.median(cl) / statistics.median(w):>10.2f}")
    med = statistics.median(allw)
    print(f"all pages: warm median {med:.2f} ms (target <= 10 ms: {'met' if med <= 10 else 'NOT met'}), "
          f"p95 {_q(allw, .95):.2f} ms")
    hm = statistics.median(http)
    print(f"HTTP round trip via uvicorn: median {hm:.2f} ms, p95 {_q(http, .95):.2f} ms "
          f"(round trip / in-process render = {hm / med:.2f})")
    nd, nagle = nodelay_vs_nagle(urls, args.rounds)
    print(f"keep-alive round trip, same app: TCP_NODELAY socket {nd:.2f} ms vs plain socket {nagle:.2f} ms "
          f"(plain / nodelay = {nagle / nd:.1f}x; SitesServer binds the former)")
    print(f"inventory build (seed 0): {build_s:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
