"""Benchmark the offline web: server-side page render time per page kind (target: median <= 10 ms),
cold vs cached searches, HTTP round trips through uvicorn, and the inventory build; then site variants:
their pages' render time against the hand-made sites' (target: within 1.5x) and the memory 100 variants
add to the sites process (target: <= 200 MiB).

    .venv/bin/python -m bench.sites [--rounds 3] [--variants 20] [--full] [--no-write]

Render time is measured in-process through the ASGI app (httpx.ASGITransport, so no sockets), and the
same pages are then fetched from a real uvicorn server on 127.0.0.1 for the round-trip figure.
Quick size (`make bench`): 3 rounds over every page; `--full`: 10. Memory is the resident set of two fresh
processes that serve the same pages, one with the 20 sites and one with 100 variants beside them. Writes
the `## sites` section of bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import asyncio
import re
import statistics
import sys
import tempfile
import time
from datetime import date
from html import unescape
from pathlib import Path

import httpx

from bench._entry import bench_main
from bench._machine import target
from sites.catalog import SITES
from sites.inventory_build import build_inventory

TODAY = date(2027, 1, 10)


def _q(xs: list[float], p: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p * len(xs)))]


def flow_urls(srv, specs=None) -> list[tuple[str, str, str]]:
    """(host, kind, path) for home, results, listing and review of every site of `specs` (default: the 20), found
    by walking the pages."""
    from tests.sites.flows import bus_url, flight_url, stay_plan

    out = []
    c = httpx.Client(timeout=10)
    for s in SITES if specs is None else specs:
        def get(path: str, host: str = s.host) -> httpx.Response:  # this site's host, bound now
            return c.get(f"http://127.0.0.1:{srv.port}{path}", headers={"Host": host}, follow_redirects=True)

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
            s.product, r'class="btn" href="([^"]+)">')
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
        th = threading.Thread(target=lambda srv=srv, sock=sock: asyncio.run(srv.serve(sockets=[sock])), daemon=True)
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


_RSS = """
import asyncio, gc, sys, httpx
from datetime import date
from bench.sites import flow_urls
from sites.server import SitesServer
n = int(sys.argv[1])
with SitesServer(today=date(2027, 1, 10), variants=n, variant_seed=int(sys.argv[2])) as srv:
    urls = flow_urls(srv, srv.sites)  # every site's pages once: templates, URL styles and caches warm
    gc.collect()
    rss = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmRSS:"))
    print(rss / 1024, len(urls))
"""


def rss_mib(variants: int, seed: int) -> tuple[float, int]:
    """Resident MiB of a fresh sites process with `variants` variants, after one walk through every site."""
    import subprocess

    out = subprocess.run([sys.executable, "-c", _RSS, str(variants), str(seed)], capture_output=True, text=True,
                         check=True, cwd=str(Path(__file__).resolve().parents[1])).stdout.split()
    return float(out[0]), int(out[1])


def variant_lines(srv_today: date, n: int, seed: int, rounds: int, hand: dict[str, list[float]]) -> list[str]:
    """Variant pages' warm render time against the hand-made sites' (`hand`, same rounds), and their memory."""
    from sites.app import build_sites_app
    from sites.server import SitesServer

    with SitesServer(today=srv_today, variants=n, variant_seed=seed) as srv:
        urls = flow_urls(srv, srv.sites[20:])
        app = build_sites_app(srv.inventory, srv.oracle, srv.faults, srv.realism, srv.sites)
        asyncio.run(render_times(app, urls, 1))  # search caches warm, as the hand-made pages' were
        warm = asyncio.run(render_times(app, urls, rounds))
    lines = [f"- site variants: {n} of seed {seed} ({len(urls)} pages, home/results/listing/review of each), "
             f"warm render against the hand-made sites' in the same process, ms:", "",
             "| page kind | variants median | hand-made median | ratio |", "|---|---|---|---|"]
    allv, allh = [], []
    for kind in ("home", "results", "listing", "review"):
        v, h = warm.get(kind, []), hand.get(kind, [])
        allv += v
        allh += h
        if v and h:
            lines.append(f"| {kind} | {statistics.median(v):.2f} | {statistics.median(h):.2f} | "
                         f"{statistics.median(v) / statistics.median(h):.2f}x |")
    ratio = statistics.median(allv) / statistics.median(allh)
    base, n0 = rss_mib(0, seed)
    big, n1 = rss_mib(100, seed)
    lines += ["", f"- all pages: variants {statistics.median(allv):.2f} ms vs hand-made {statistics.median(allh):.2f} ms "
              f"median = **{ratio:.2f}x** (target <= 1.5x: {target(ratio <= 1.5)})",
              f"- memory of a fresh sites process after one walk through every site's pages: 20 sites {base:.0f} MiB "
              f"({n0} pages), with 100 variants {big:.0f} MiB ({n1} pages): **+{big - base:.0f} MiB** "
              f"(target <= 200 MiB: {target(big - base <= 200)})"]
    return lines


def inventory_counts(path: Path) -> str:
    """Rows per table of a built inventory, so the build time reads against what was built."""
    import sqlite3

    with sqlite3.connect(path) as db:
        tables = [t for (t,) in db.execute("select name from sqlite_master where type='table'") if t != "meta"]
        return ", ".join(f"{db.execute(f'select count(*) from {t}').fetchone()[0]:,} {t}" for t in tables)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--rounds", type=int, default=None, help="warm rounds over every page (3; --full: 10)")
    ap.add_argument("--variants", type=int, default=None, help="variants whose pages are timed (20; --full: 50)")
    ap.add_argument("--variant-seed", type=int, default=None, help="their seed (default: drawn now)")


def _measure(args: argparse.Namespace) -> str:
    rounds = args.rounds or (10 if args.full else 3)
    from sites.app import build_sites_app
    from sites.server import SitesServer

    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        build_inventory(Path(d) / "inv.sqlite", seed=0, today=TODAY)
        build_s = time.perf_counter() - t0
        built = inventory_counts(Path(d) / "inv.sqlite")

    with SitesServer(today=TODAY) as srv:
        urls = flow_urls(srv)
        app = build_sites_app(srv.inventory, srv.oracle, srv.faults, srv.realism)
        inv = srv.inventory
        inv._stays_cache.cache_clear()
        inv._flights_cache.cache_clear()
        cold = asyncio.run(render_times(app, urls, 1))
        warm = asyncio.run(render_times(app, urls, rounds))
        c = httpx.Client(timeout=10)
        http: list[float] = []
        for host, _kind, path in urls * rounds:
            t1 = time.perf_counter()
            c.get(f"http://127.0.0.1:{srv.port}{path}", headers={"Host": host})
            http.append((time.perf_counter() - t1) * 1000)
        c.close()

    lines = [f"- {len(urls)} pages: home, results, listing and review of all 20 sites, found by walking each "
             f"site's main flow; {rounds} warm round{'s' if rounds > 1 else ''}, one cold (search and URL caches cleared first).",
             "- server-side render, in-process through the ASGI app (no sockets), ms:", "",
             "| page kind | n | cold median | warm median | warm p95 | cold / warm |", "|---|---|---|---|---|---|"]
    allw = []
    for kind in ("home", "results", "listing", "review"):
        w, cl = warm.get(kind, []), cold.get(kind, [])
        allw += w
        if w:
            lines.append(f"| {kind} | {len(w)} | {statistics.median(cl):.2f} | {statistics.median(w):.2f} | "
                         f"{_q(w, .95):.2f} | {statistics.median(cl) / statistics.median(w):.1f}x |")
    med = statistics.median(allw)
    hm = statistics.median(http)
    nd, nagle = nodelay_vs_nagle(urls, rounds)
    lines += ["", f"- all pages, warm: **{med:.2f} ms median** (target <= 10 ms: {target(med <= 10)}), "
              f"p95 {_q(allw, .95):.2f} ms; the p95s move most with the machine's load",
              f"- HTTP round trip through uvicorn on 127.0.0.1 (keep-alive client): median {hm:.2f} ms, "
              f"p95 {_q(http, .95):.2f} ms ({hm / med:.1f}x the in-process render)",
              f"- keep-alive round trip to the same app: socket bound as SitesServer binds it (IPPROTO_TCP, "
              f"TCP_NODELAY) {nd:.2f} ms vs a plain `socket.socket()` {nagle:.2f} ms = {nagle / nd:.1f}x. asyncio "
              "turns on TCP_NODELAY for accepted sockets only when their proto is TCP, so with a plain pre-bound "
              "socket every keep-alive response waits on Nagle + delayed ACK (~40 ms).",
              f"- inventory build (seed 0: {built}): {build_s:.2f} s"]
    n_var = args.variants if args.variants is not None else (50 if args.full else 20)
    if n_var:
        import secrets

        seed = args.variant_seed if args.variant_seed is not None else secrets.randbelow(10**6)
        lines += variant_lines(TODAY, n_var, seed, rounds, warm)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    return bench_main("sites", __doc__, argv, _options, _measure)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
