"""Rule-judge throughput (step-verdicts per second on one core) and its agreement with the oracle, on the 20
hand-made sites and on generated sites it was never tuned on.

Measured side by side in one run: the rule judge on synthetic worst-case results pages (distinct pages,
no cache help; the target, >= 5,000 step-verdicts/s, is set there), the same through `VerdictCache` with
pages repeating as agents repeat them, the oracle judge (a floor: dictionary lookups only), and the rule
judge on the real steps of collected runs, with its accuracy against the oracle per constraint kind:
(a) on the 20 sites, (b) on site variants (`sites.variants`) of a seed drawn when the benchmark starts, so
never one the judge was developed on (`DEV_SEEDS` are refused).

    .venv/bin/python -m bench.judge [--per-site 1] [--variants 20] [--full] [--no-write]
    .venv/bin/python -m bench.judge --variant-seed S      # rerun on a given seed (reported as given, not drawn)
    .venv/bin/python -m bench.judge RUN [RUN...]          # (a) from these runs' real steps

With no RUN it runs `rollwright collect` itself, in a temp dir, with the scripted teacher (errors off) on
a fixed task set: --per-site bookingarena-local tasks of each of the 20 sites, of mixed difficulty (quick: 1
per site, 20 tasks; `--full`: 3 per site, 60 tasks). For (b) the same teacher runs in this process (one
SitesServer serving the variants, one Chromium, `bench.teacher.run_tasks`) on generated tasks, one per
variant (quick: 20 variants; `--full`: 60). Writes the `## judge` section of bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import asyncio
import datetime as dt
import pathlib
import random
import secrets
import subprocess
import sys
import tempfile
import time

from bench._entry import bench_main
from bench._machine import target
from judge.oracle import OracleJudge
from judge.rule import RuleJudge
from judge.scoring import VerdictCache
from rollwright.schema import Constraint, PageState, Step, Task

TARGET = 5000
TODAY = "2027-01-10"
DEV_SEEDS = frozenset({0, 1, 5, 7, 11, 123})  # variant seeds the rule judge and the teacher were developed on
CONS = [Constraint(name="location", value="New Orleans", kind="location"),
        Constraint(name="start_date", value="2027-02-08", kind="date"),
        Constraint(name="end_date", value="2027-02-11", kind="date"),
        Constraint(name="guests", value=3, kind="count"),
        Constraint(name="pet_friendly", value=True, kind="amenity"),
        Constraint(name="max_price", value=250, kind="price"),
        Constraint(name="made_selection", value=True, kind="selection")]
TASK = Task(task_id="b", site="staylane", start_url="http://staylane.test/", intent="bench", constraints=CONS)


def results_page(i: int, rng: random.Random) -> Step:
    """A results page where amenity and price bounds are absent from the URL, so the judge reads every tier."""
    lines = ["[1] [banner] [StayLane]", "[2] [link] [StayLane home]", "[3] [combobox] [Where to?] [value: New Orleans]",
             f"[4] [textbox] [Check-in] [value: Feb {8 + i % 3}, 2027]", "[5] [textbox] [Check-out] [value: Feb 11, 2027]",
             "[6] [button] [3 guests · 1 room] [expanded: false]", "[7] [button] [Search stays]",
             f"[8] [heading] [New Orleans: {120 + i} stays found]", "[9] [combobox] [Sort by] [value: Our top picks]"]
    for k, name in enumerate(["Free cancellation", "Breakfast included", "Pool", "Free Wi-Fi", "Parking",
                              "Pet friendly"]):
        lines.append(f"[{20 + k}] [checkbox] [{name}] [checked: {'true' if rng.random() < 0.3 else 'false'}]")
    for k in range(25):  # result cards
        b = 100 + 6 * k
        lines += [f"[{b}] [link] [Harbor Inn {k} French Quarter]", f"[{b + 1}] [StaticText] [{rng.randint(1, 9)}.{k % 10} "
                  f"Very good · {rng.randint(40, 900)} reviews]", f"[{b + 2}] [StaticText] [${rng.randint(90, 400)} per night]",
                  f"[{b + 3}] [StaticText] [${rng.randint(300, 1500)} total · 3 nights]",
                  f"[{b + 4}] [button] [See availability]", f"[{b + 5}] [StaticText] [{k % 4 + 1} km from centre]"]
    lines += ["[900] [button] [Next page]", "[901] [contentinfo] [© StayLane]"]
    url = (f"http://staylane.test/searchresults.html?ss=New+Orleans&checkin=2027-02-0{8 + i % 2}&checkout=2027-02-11"
           f"&group_adults=3&no_rooms=1&group_children=0&page={i}")
    return Step(t=i, url=url, axtree="\n".join(lines), oracle=PageState(site="staylane", kind="results", facts={
        "location": "New Orleans", "start_date": "2027-02-08", "guests": 3, "made_selection": False}))


def _rate(fn, steps, repeat: int = 5) -> float:
    """Verdicts per CPU-second of this process, best of `repeat` passes (as timeit does): the machine is shared,
    and the best pass is the least disturbed."""
    return _rates(fn, steps, repeat)[0]


def _rates(fn, steps, repeat: int = 5) -> tuple[float, float]:
    """(per CPU-second of this process, per wall-clock second), each the best of `repeat` passes, taken side by
    side on the same passes: on a loaded machine the wall figure also counts the time other jobs held the core."""
    best_cpu = best_wall = float("inf")
    for _ in range(repeat):
        t0, w0 = time.process_time(), time.perf_counter()
        for s in steps:
            fn(s)
        best_cpu, best_wall = min(best_cpu, time.process_time() - t0), min(best_wall, time.perf_counter() - w0)
    return len(steps) / best_cpu, len(steps) / best_wall


def synthetic() -> dict:
    rng = random.Random(0)
    steps = [results_page(i, rng) for i in range(2000)]
    rule, oracle, cache = RuleJudge(), OracleJudge(), VerdictCache()
    loop = asyncio.new_event_loop()
    rule_rate, rule_wall = _rates(lambda s: rule.judge_sync(TASK, s), steps[:500])
    oracle_rate = _rate(lambda s: loop.run_until_complete(oracle.judge(TASK, s, [])), steps[:500])
    repeated = [steps[i % 400] for i in range(2000)]  # each page seen 5 times
    cached_rate = _rate(lambda s: loop.run_until_complete(cache.get_or_judge(rule, TASK, s, [])), repeated, 1)
    loop.close()
    return {"kb": sum(len(s.axtree) for s in steps) / len(steps) / 1000, "rule": rule_rate, "rule_wall": rule_wall,
            "cached": cached_rate, "oracle": oracle_rate}


def fixed_tasks(per_site: int) -> list[Task]:
    from bench._tasksets import per_site as pick
    from tasks.sets import load_tasks

    return pick(load_tasks("bookingarena-local", today=dt.date.fromisoformat(TODAY)), per_site)


def collect_run(work: pathlib.Path, per_site: int) -> tuple[str, str, float]:
    """`rollwright collect` with the scripted teacher on the fixed tasks; (run folder, command, wall seconds)."""
    from tasks.files import write_task_file

    n = write_task_file(work / "tasks.jsonl", fixed_tasks(per_site))
    run = work / "run"
    args = ["collect", "--tasks", str(work / "tasks.jsonl"), "--policy", "scripted", "--today", TODAY,
            "--out", str(run), "--progress", "off"]
    t0 = time.monotonic()
    res = subprocess.run([sys.executable, "-c", "from rollwright.cli import main; main()", *args],
                         capture_output=True, text=True, timeout=1800)
    if res.returncode != 0:
        raise SystemExit(f"rollwright collect failed (exit {res.returncode}):\n{(res.stdout + res.stderr)[-3000:]}")
    shown = f"rollwright collect --tasks <{n} bookingarena-local tasks, {per_site} per site> " \
            f"--policy scripted --today {TODAY} --out <temp dir>"
    return str(run), shown, time.monotonic() - t0


def real_runs(runs: list[str]) -> dict:
    """Rule-judge speed on the real steps of collected runs, and its agreement with the oracle there."""
    from rollwright.store import RunStore

    return judged([tr for run in runs for tr in RunStore(run).iter_records("trajectories")])


def draw_seed() -> int:
    """A variant seed no one developed on: drawn now, from the OS's randomness."""
    while True:
        seed = secrets.randbelow(10**6)
        if seed not in DEV_SEEDS:
            return seed


async def _variant_episodes(seed: int, n: int, concurrency: int) -> list:
    from bench.teacher import for_port, run_tasks
    from policies.scripted import ScriptedTeacher
    from sites.server import SitesServer
    from tasks.generator import generate
    from webenv import Browser, Timeouts

    today = dt.date.fromisoformat(TODAY)
    with SitesServer(port=0, oracle_port=0, today=today, seed=0, variants=n, variant_seed=seed) as srv:
        tasks = []
        for i, spec in enumerate(srv.sites[20:]):  # one task per variant, of mixed difficulty
            drawn = generate(3, seed=i, today=today, sites=spec.name, infeasible_rate=0)
            tasks.append(drawn[i % len(drawn)])
        slow = Timeouts(action_s=10.0, settle_s=10.0, observe_s=20.0, step_s=40.0)
        async with Browser.launch(host_map=srv.host_map(), timeouts=slow) as browser:
            outs = await run_tasks(srv, browser, for_port(tasks, srv.port), ScriptedTeacher(errors="off"),
                                   concurrency=concurrency)
    return [o.traj for o in outs]


def variant_runs(seed: int, n: int, concurrency: int = 3) -> tuple[dict, float]:
    """The rule judge against the oracle on scripted-teacher trajectories on `n` variants of `seed`."""
    t0 = time.monotonic()
    trajs = asyncio.run(_variant_episodes(seed, n, concurrency))
    return judged(trajs), time.monotonic() - t0


def judged(trajs: list) -> dict:
    """Speed and accuracy of the rule judge on every step of `trajs`, the oracle's verdicts as the truth."""
    from judge.metrics import judge_accuracy

    pairs = [(tr, i) for tr in trajs for i in range(len(tr.steps))]
    rule, oracle = RuleJudge(), OracleJudge()
    loop = asyncio.new_event_loop()
    rate, wall = _rates(lambda p: rule.judge_sync(p[0].task, p[0].steps[p[1]], p[0].steps[:p[1]]), pairs, 3)
    mine = [rule.judge_sync(tr.task, tr.steps[i], tr.steps[:i]).model_copy(update={"traj_id": tr.traj_id})
            for tr, i in pairs]
    truth = [loop.run_until_complete(oracle.judge(tr.task, tr.steps[i], [])).model_copy(update={"traj_id": tr.traj_id})
             for tr, i in pairs]
    loop.close()
    acc = judge_accuracy(mine, truth)
    return {"steps": len(pairs), "trajectories": len({tr.traj_id for tr, _ in pairs}),
            "sites": len({tr.task.site for tr, _ in pairs}), "rate": rate, "wall": wall,
            "accuracy": {k: v for k, v in acc.items() if k != "mistakes"}, "mistakes": acc.get("mistakes", [])}


def side_by_side(real: dict, var: dict, seed: int, drawn: bool) -> list[str]:
    a, b = real["accuracy"], var["accuracy"]
    kinds = sorted((set(a) | set(b)) - {"all"}) + ["all"]

    def cell(acc: dict, k: str) -> str:
        return f"{100 * acc[k]['accuracy']:.1f}% (n={acc[k]['n']:,})" if k in acc else "-"

    worst = min((b[k]["accuracy"] for k in b if k != "all"), default=float("nan"))
    how = "drawn at run time" if drawn else "given with --variant-seed"
    lines = [f"- rule judge against the oracle per constraint kind, (a) the 20 hand-made sites and (b) {var['sites']} "
             f"variants of seed {seed} ({how}; never one the judge was developed on), {var['trajectories']} "
             f"scripted-teacher trajectories, {var['steps']:,} steps, {var['rate']:,.0f} step-verdicts per CPU-second "
             f"({var['wall']:,.0f} per wall-clock second):", "",
             "| constraint kind | (a) 20 sites | (b) unseen variants |", "|---|---|---|"]
    lines += [f"| {k} | {cell(a, k)} | {cell(b, k)} |" for k in kinds]
    lines += ["", f"- (b) target >= 95% per kind: {target(worst >= 0.95)}"]
    if var["mistakes"]:
        shown = "; ".join(f"{m['name']}: rule read {m['judge']!r}, oracle {m['oracle']!r}" for m in var["mistakes"][:5])
        lines.append(f"- (b) first disagreements: {shown}")
    return lines


def report(syn: dict, real: dict, source: str) -> str:
    acc = real["accuracy"]
    kinds = [k for k in acc if k != "all"]
    worst = min((acc[k]["accuracy"] for k in kinds), default=float("nan"))
    total = acc.get("all", {}).get("n", 0)
    lines = [
        "Rates are step-verdicts per CPU-second of the benchmark's own process (one core), best of 5 passes (3 on "
        "real steps); the wall-clock rate of the same passes is given beside the rule judge's, and counts the time "
        "other jobs on the machine held the core.",
        "",
        f"- rule judge on synthetic worst-case results pages ({syn['kb']:.1f} kB trees, {len(CONS)} constraints, "
        f"amenity and price bounds absent from the URL so every tier is read): **{syn['rule']:,.0f} "
        f"step-verdicts per CPU-second** ({syn['rule_wall']:,.0f} per wall-clock second; target >= {TARGET:,} per "
        f"CPU-second: {target(syn['rule'] >= TARGET)})",
        f"- the same through `VerdictCache` with pages seen 5 times: {syn['cached']:,.0f}/s "
        f"({syn['cached'] / syn['rule']:.1f}x); the oracle judge, dictionary lookups only: {syn['oracle']:,.0f}/s "
        f"({syn['oracle'] / syn['rule']:.1f}x the rule judge)",
        f"- rule judge on real steps ({source}): {real['steps']:,} steps from {real['trajectories']} trajectories on "
        f"{real['sites']} sites, **{real['rate']:,.0f} step-verdicts per CPU-second** ({real['wall']:,.0f} per "
        f"wall-clock second; target >= {TARGET:,}: "
        f"{target(real['rate'] >= TARGET)})",
        f"- rule judge against the oracle on those steps ({total:,} step-constraint pairs): "
        + ", ".join(f"{k} {100 * acc[k]['accuracy']:.1f}% (n={acc[k]['n']:,})" for k in kinds)
        + f"; all {100 * acc['all']['accuracy']:.1f}% (target >= 95% per kind, as tests/judge/test_sites_pages.py "
        f"asks: {target(worst >= 0.95)})" if "all" in acc else "- no judged step-constraint pairs",
    ]
    return "\n".join(lines)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("runs", nargs="*", help="run folders to read real steps from (default: collect one)")
    ap.add_argument("--per-site", type=int, default=None, help="tasks per site in the collected run (1)")
    ap.add_argument("--variants", type=int, default=None, help="variants (one task each) for (b) (20; --full: 60)")
    ap.add_argument("--variant-seed", type=int, default=None, help="seed of the variants (default: drawn now)")


def _measure(a: argparse.Namespace) -> str:
    per_site = a.per_site or (3 if a.full else 1)
    n_var = a.variants if a.variants is not None else (60 if a.full else 20)
    seed, drawn = (a.variant_seed, False) if a.variant_seed is not None else (draw_seed(), True)
    with tempfile.TemporaryDirectory(prefix="rw-bench-judge-") as tmp:
        runs, source = a.runs, "run folders " + ", ".join(a.runs)
        if not runs:
            run, shown, wall = collect_run(pathlib.Path(tmp), per_site)
            runs, source = [run], f"collected by `{shown}`, {wall:.0f} s"
        print(f"real steps from {source}", flush=True)
        syn = synthetic()
        real = real_runs(runs)
    body = report(syn, real, source)
    if n_var:
        print(f"variants: {n_var} of seed {seed} ({'drawn' if drawn else 'given'})", flush=True)
        var, wall = variant_runs(seed, n_var)
        body += "\n" + "\n".join(side_by_side(real, var, seed, drawn)) + \
            f"\n- (b) collected in this process in {wall:.0f} s (teacher errors off, one task per variant)"
    return body


def main(argv: list[str] | None = None) -> int:
    return bench_main("judge", __doc__, argv, _options, _measure, full="3 tasks per site (60 tasks), 60 variants")


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
