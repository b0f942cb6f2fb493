"""Benchmark of the browser environment on the peer's fixed pages (form.html ~40 elements, results.html ~2,000).

    .venv/bin/python -m bench.env [--n 8] [--full] [--peer DIR] [--bg PYTHON | --no-bg] [--json out.json] [--no-write]

Measured side by side in one run, one browser, each pair interleaved call by call so that machine
noise hits both alike: a full observe against Playwright's in-page `aria_snapshot(mode="ai")`
(target <= 1.5x), an observe of an unchanged page against a full one (target <= 0.1x on results),
`step(click)` against a raw `page.click()` plus that snapshot (target <= 1.3x), with the settle time
after the click on its own; the raw CDP `Accessibility.getFullAXTree` the observation was built on
before; type, screenshot, new session; steps/s with 1, 4 and 16 (--full: 32) concurrent sessions;
Chromium PSS (smaps_rollup over the browser's process tree) at each level (target: 16 sessions
<= 1.5 GiB). Then BrowserGym's observation extraction on the same pages, in its own venv
(`.bench-venvs/browsergym`, built with pip on first use; see bench/_browsergym.py); target: ours
>= 10x faster on results.

The pages and BrowserGym's patch are the project's own, in bench/peer/ (--peer to change).
Quick size (`make bench`): medians of 8, fewer steps per throughput level; `--full`: medians of 20
and 20 / 8 / 4 / 2 steps per session at 1 / 4 / 16 / 32 sessions.
Writes the `## env` section of bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import statistics
import sys
import threading
import time
from functools import partial
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from bench import _browsergym
from bench._machine import Run, target
from bench._results import command, write_section

ROOT = Path(__file__).resolve().parent.parent
PEER = ROOT / "bench" / "peer"
PSS_TARGET_MIB = 1536


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, *a) -> None:
        pass


def serve(directory: Path) -> tuple[ThreadingHTTPServer, int]:
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), partial(_Quiet, directory=str(directory)))
    httpd.daemon_threads = True
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd, httpd.server_address[1]


def ms(xs: list[float]) -> float:
    return round(statistics.median(xs) * 1000, 1)


async def timed(fn, n: int, warm: int = 2) -> list[float]:
    for _ in range(warm):
        await fn()
    out = []
    for _ in range(n):
        t = time.perf_counter()
        await fn()
        out.append(time.perf_counter() - t)
    return out


def pss_mib(root: int | None) -> float | None:
    """PSS of `root` and all its descendants, MiB (smaps_rollup)."""
    if root is None:
        return None
    kids: dict[int, list[int]] = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                st = open(f"/proc/{d}/stat").read()
                kids.setdefault(int(st[st.rindex(")") + 2:].split()[1]), []).append(int(d))
            except (OSError, ValueError):
                pass
    total, todo = 0, [root]
    while todo:
        p = todo.pop()
        todo.extend(kids.get(p, []))
        try:
            for line in open(f"/proc/{p}/smaps_rollup"):
                if line.startswith("Pss:"):
                    total += int(line.split()[1])
                    break
        except OSError:
            pass
    return round(total / 1024, 1)


def find_id(tree: str, role: str, name: str) -> str:
    for line in tree.splitlines():
        if f"] [{role}] [{name}]" in line:
            return line[1:line.index("]")]
    raise LookupError(f"no {role} {name!r}")


_SELECTOR_JS = """(label) => {
  const l = Array.from(document.querySelectorAll('label')).find(x => x.textContent.trim().startsWith(label));
  const el = l && (l.control || l.querySelector('input'));
  if (!el) return null;
  if (!el.id) el.id = 'bench-' + Math.random().toString(36).slice(2);
  return '#' + el.id;
}"""


async def per_page(browser, url: str, n: int, click: tuple[str, str], type_into: tuple[str, str] | None) -> dict:
    """One page's figures. The targets compare our calls with Playwright's own, interleaved call by call
    on the same page so that machine noise hits both alike: observe against `aria_snapshot(mode="ai")`
    (the in-page snapshot Playwright builds from the same accessibility data), step against a raw click
    plus that snapshot."""
    from webenv import UrlPolicy, parse_action
    from webenv.cdp import RawCDP

    s = await browser.new_session(url, policy=UrlPolicy(allow_private=True))
    page = s.active
    raw_cdp = RawCDP(await s.context.new_cdp_session(page))
    reader = s._reader[page]
    full_t, aria_t, cdp_t, same_t, rtt_t = [], [], [], [], []
    for i in range(n + 2):
        # a change that shows nowhere in the text still makes the next observe a full read
        await page.evaluate("(i) => document.body.setAttribute('data-bench', i)", i)
        t0 = time.perf_counter()
        obs = await s.observe()
        t1 = time.perf_counter()
        await s.observe()  # nothing changed since the last: answered from the page's stamp
        t2 = time.perf_counter()
        await page.aria_snapshot(mode="ai")
        t3 = time.perf_counter()
        ax = await raw_cdp.send("Accessibility.getFullAXTree")
        t4 = time.perf_counter()
        await raw_cdp.send("Runtime.evaluate", {"expression": "1", "returnByValue": True})
        t5 = time.perf_counter()
        if i >= 2:
            rtt_t.append(t5 - t4)
            full_t.append(t1 - t0)
            same_t.append(t2 - t1)
            aria_t.append(t3 - t2)
            cdp_t.append(t4 - t3)
    med = statistics.median
    r = {"observe_ms": ms(full_t), "unchanged_observe_ms": ms(same_t), "aria_snapshot_ai_ms": ms(aria_t),
         "raw_cdp_getFullAXTree_ms": ms(cdp_t), "round_trip_ms": ms(rtt_t),
         "observe_over_aria": round(med(full_t) / med(aria_t), 2),
         "unchanged_over_full": round(med(same_t) / med(full_t), 3),
         "ax_nodes": len(ax["nodes"]), "ax_json_bytes": len(json.dumps(ax)),
         "tree_lines": obs.axtree.count("\n") + 1, "tree_chars": len(obs.axtree),
         "aria_snapshot_chars": len(await page.aria_snapshot(mode="ai")), "reused_reads": reader.reused,
         "dom_elements": await page.evaluate("document.getElementsByTagName('*').length")}
    cid = find_id(obs.axtree, *click)
    selector = await page.evaluate(_SELECTOR_JS, click[1])
    step_t, raw_t, settle_t = [], [], []
    for i in range(n + 2):
        t0 = time.perf_counter()
        await s.step(parse_action(f"click [{cid}]"))
        t1 = time.perf_counter()
        await page.click(selector)
        await page.aria_snapshot(mode="ai")
        t2 = time.perf_counter()
        if i >= 2:
            step_t.append(t1 - t0)
            raw_t.append(t2 - t1)
            settle_t.append(s.last_settle_s)
    r.update({"step_click_ms": ms(step_t), "raw_click_plus_aria_ms": ms(raw_t), "settle_ms": ms(settle_t),
              "step_over_raw": round(med(step_t) / med(raw_t), 2)})
    r["click_only_ms"] = ms(await timed(lambda: _act_only(s, parse_action(f"click [{cid}]")), n))
    if type_into:
        tid = find_id(obs.axtree, *type_into)
        r["step_type_ms"] = ms(await timed(lambda: s.step(parse_action(f"type [{tid}] [Lisbon] [0]")), n))
        r["type_only_ms"] = ms(await timed(lambda: _act_only(s, parse_action(f"type [{tid}] [Lisbon] [0]")), n))
    r["observe_png_ms"] = ms(await timed(lambda: s.observe(screenshot="png"), n))
    r["observe_jpeg80_ms"] = ms(await timed(lambda: s.observe(screenshot="jpeg", quality=80), n))
    r["screenshot_png_only_ms"] = ms(await timed(lambda: page.screenshot(type="png"), n))
    await raw_cdp.detach()
    await s.close()
    return r


async def observe_only(browser, url: str, n: int) -> float:
    from webenv import UrlPolicy

    s = await browser.new_session(url, policy=UrlPolicy(allow_private=True))
    times = []
    try:
        for i in range(n + 2):  # full reads, as BrowserGym's are: a change off the clock before each
            await s.active.evaluate("(i) => document.body.setAttribute('data-bench', i)", i)
            t = time.perf_counter()
            await s.observe()
            if i >= 2:
                times.append(time.perf_counter() - t)
        return ms(times)
    finally:
        await s.close()


async def _act_only(s, action) -> None:
    await s.act(action)


async def throughput(browser, url: str, k: int, steps_each: int) -> dict:
    from webenv import Timeouts, UrlPolicy, parse_action

    # generous deadlines: this measures throughput on a shared 2-core machine, not timeouts
    sessions = await asyncio.gather(*(browser.new_session(url, policy=UrlPolicy(allow_private=True),
                                                          timeouts=Timeouts(observe_s=120, step_s=120))
                                      for _ in range(k)))
    async def run(s) -> None:
        cid = find_id((await s.observe()).axtree, "checkbox", "Breakfast included")  # ids differ per session
        for _ in range(steps_each):
            obs = await s.step(parse_action(f"click [{cid}]"))
            assert obs.action_error is None, obs.action_error

    t = time.perf_counter()
    await asyncio.gather(*(run(s) for s in sessions))
    wall = time.perf_counter() - t  # includes one observe per session before its steps
    pss = pss_mib(browser.pid)
    await asyncio.gather(*(s.close() for s in sessions))
    return {"sessions": k, "steps": k * steps_each, "steps_per_s": round(k * steps_each / wall, 2),
            "chromium_pss_MiB": pss}


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=None, help="repetitions per median (8; --full: 20)")
    ap.add_argument("--full", action="store_true", help="medians of 20, the peer's own size")
    ap.add_argument("--peer", type=Path, default=PEER, help="the peer's folder (pages/, bg_patch.py)")
    ap.add_argument("--bg", default=None, help="python of a BrowserGym venv (default: build .bench-venvs/browsergym)")
    ap.add_argument("--no-bg", action="store_true", help="skip the BrowserGym comparison")
    ap.add_argument("--json", default=None, help="also write the results here")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    a.n = a.n or (20 if a.full else 8)
    return a


async def measure(a: argparse.Namespace) -> dict:
    from webenv import Browser, UrlPolicy

    pages = a.peer / "pages"
    if not (pages / "results.html").is_file():
        raise SystemExit(f"no peer pages in {pages}: pass --peer DIR (the folder with pages/ and bg_patch.py)")
    httpd, port = serve(pages)
    base = f"http://127.0.0.1:{port}/"
    per_level = ((1, 20), (4, 8), (16, 4), (32, 2)) if a.full else ((1, 8), (4, 2), (16, 1))
    out: dict = {"n": a.n}
    try:
        async with Browser.launch(headless=True) as browser:
            out["browser_only_pss_MiB"] = pss_mib(browser.pid)
            out["form"] = await per_page(browser, base + "form.html", a.n, ("checkbox", "Breakfast"),
                                         ("textbox", "Destination"))
            out["results"] = await per_page(browser, base + "results.html", a.n,
                                            ("checkbox", "Breakfast included"), None)

            async def new_close():
                s = await browser.new_session(base + "form.html", policy=UrlPolicy(allow_private=True))
                await s.close()
            out["new_session_and_close_ms"] = ms(await timed(new_close, a.n))
            out["throughput_results_page"] = [await throughput(browser, base + "results.html", k, steps)
                                              for k, steps in per_level]
        if not a.no_bg:
            if a.bg:
                venv = _browsergym.Venv(Path(a.bg), f"{a.bg}, given")
            else:
                venv = _browsergym.ensure()
            out["browsergym_venv"] = venv.note
            if venv.python is not None:
                out["browsergym_obs_ms_same_run"] = _browsergym.observe_ms(venv.python, a.peer, base, a.n,
                                                                           ["form.html", "results.html"])
                # ours again right after, so the comparison brackets BrowserGym's run in time
                async with Browser.launch(headless=True) as browser:
                    out["observe_ms_after_bg"] = {p: await observe_only(browser, base + p, a.n)
                                                  for p in ("form.html", "results.html")}
    finally:
        httpd.shutdown()
    return out


def _fmt(x) -> str:
    return "-" if x is None else (f"{x:,.0f}" if isinstance(x, (int, float)) and x >= 100 else f"{x:g}")


def report(r: dict) -> str:
    """RESULTS.md's env section from one run's figures."""
    f, b = r["form"], r["results"]
    row = lambda label, key: f"| {label} | {_fmt(f.get(key))} | {_fmt(b.get(key))} |"  # noqa: E731
    ok_obs = max(f["observe_over_aria"], b["observe_over_aria"]) <= 1.5
    ok_step = max(f["step_over_raw"], b["step_over_raw"]) <= 1.3
    ok_same = b["unchanged_over_full"] <= 0.1
    lines = [
        f"Pages: bench/peer's form.html ({f['dom_elements']:,} elements) and results.html ({b['dom_elements']:,} "
        f"elements), served on 127.0.0.1; one browser. Each ratio compares calls interleaved one by one on the "
        f"same page, so it holds on a busy machine; absolute times do not.",
        "",
        f"| medians, ms (n={r['n']}) | form | results |",
        "|---|---|---|",
        row("`observe()`, a full read (tree text of every frame, tabs, title)", "observe_ms"),
        row("Playwright `aria_snapshot(mode=\"ai\")`, same page, interleaved", "aria_snapshot_ai_ms"),
        f"| **observe / aria_snapshot** (target <= 1.5: {target(ok_obs)}) | **{f['observe_over_aria']:.2f}** | "
        f"**{b['observe_over_aria']:.2f}** |",
        row("`observe()` again, nothing changed", "unchanged_observe_ms"),
        f"| **unchanged / full observe** (target <= 0.1 on results: {target(ok_same)}) | "
        f"{f['unchanged_over_full']:.3f} | **{b['unchanged_over_full']:.3f}** |",
        row("one bare CDP round trip (`Runtime.evaluate(\"1\")`), the floor of any call into the page",
            "round_trip_ms"),
        row("raw CDP `Accessibility.getFullAXTree` (what observe was built on before)", "raw_cdp_getFullAXTree_ms"),
        row("`step(click)` (click + settle + next observe)", "step_click_ms"),
        row("raw `page.click()` + raw `aria_snapshot(mode=\"ai\")`, interleaved", "raw_click_plus_aria_ms"),
        f"| **step / (raw click + snapshot)** (target <= 1.3: {target(ok_step)}) | **{f['step_over_raw']:.2f}** | "
        f"**{b['step_over_raw']:.2f}** |",
        row("of the step: settling after the click (the page's own work, event-driven)", "settle_ms"),
        row("click alone (resolve id, actionability, settle)", "click_only_ms"),
        f"| `step(type [id] [Lisbon] [0])` / type alone | {_fmt(f.get('step_type_ms'))} / "
        f"{_fmt(f.get('type_only_ms'))} | - |",
        "| observe + PNG / observe + JPEG q80 / PNG alone | " + " | ".join(
            f"{_fmt(p['observe_png_ms'])} / {_fmt(p['observe_jpeg80_ms'])} / {_fmt(p['screenshot_png_only_ms'])}"
            for p in (f, b)) + " |",
        "| tree text: lines (chars); aria_snapshot chars; CDP AX JSON | " + " | ".join(
            f"{p['tree_lines']:,} ({p['tree_chars']:,}); {p['aria_snapshot_chars']:,}; {p['ax_nodes']:,} nodes, "
            f"{p['ax_json_bytes'] / 1e6:.2f} MB" for p in (f, b)) + " |",
        "",
        f"- new session (fresh context, page loaded) + close: {_fmt(r['new_session_and_close_ms'])} ms",
        "- steps/s on results.html (click + observe, every session in one browser): " + ", ".join(
            f"{t['sessions']} session{'s' if t['sessions'] > 1 else ''} {t['steps_per_s']}"
            for t in r["throughput_results_page"]),
    ]
    pss = {t["sessions"]: t["chromium_pss_MiB"] for t in r["throughput_results_page"]}
    top = max(pss)
    if pss.get(top) is not None and pss.get(1) is not None:
        lines.append(f"- Chromium PSS (smaps_rollup over the browser's process tree): browser alone "
                     f"{r['browser_only_pss_MiB']:,.0f} MiB; " + ", ".join(
                         f"{k} session{'s' if k > 1 else ''} {v:,.0f} MiB" for k, v in pss.items())
                     + (f" (16 sessions: target <= 1.5 GiB: {target(pss[16] <= PSS_TARGET_MIB)})" if 16 in pss else "")
                     + f", ~{(pss[top] - pss[1]) / (top - 1):.0f} MiB per extra session (1 to {top})")
    lines.append(browsergym_line(r))
    return "\n".join(lines)


def browsergym_line(r: dict) -> str:
    if "browsergym_venv" not in r:
        return "- BrowserGym: not measured in this run (--no-bg)."
    bg = r.get("browsergym_obs_ms_same_run")
    if bg is None:
        return f"- BrowserGym: not measured: {r['browsergym_venv']}."
    if "error" in bg:
        return f"- BrowserGym: its venv ({r['browsergym_venv']}) did not run: {bg['error']}."
    before = {p: r[p.split(".")[0]]["observe_ms"] for p in ("form.html", "results.html")}
    after = r.get("observe_ms_after_bg") or before
    ours = {p: (before[p] + after[p]) / 2 for p in before}
    return (f"- BrowserGym (browsergym-core {bg.get('version')}, playwright {bg.get('playwright')}, venv "
            f"{r['browsergym_venv']}), observation extraction + flatten without screenshot, same pages, same run: "
            f"form {_fmt(bg['form.html'])} ms, results {_fmt(bg['results.html'])} ms; our observe before and right "
            f"after it: form {_fmt(before['form.html'])} / {_fmt(after['form.html'])} ms, results "
            f"{_fmt(before['results.html'])} / {_fmt(after['results.html'])} ms -> ours "
            f"{bg['form.html'] / ours['form.html']:.1f}x and **{bg['results.html'] / ours['results.html']:.1f}x** faster "
            f"(against the mean of the two; target >= 10x on results: "
            f"{target(bg['results.html'] / ours['results.html'] >= 10)}).")


def main(argv: list[str]) -> int:
    a = parse(argv)
    clock = Run()
    res = asyncio.run(measure(a))
    print(json.dumps(res))
    body = report(res)
    print(body)
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    if not a.no_write:
        write_section("env", body, command("bench.env", argv), clock)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
