"""Rule-judge throughput: step-verdicts per second on one core, on results and listing pages of realistic size.

Measured side by side in one run: the rule judge on distinct pages (no cache
help), the same through `VerdictCache` with pages repeating as agents repeat
them, and the oracle judge (a floor: dictionary lookups only). The target is
>= 5,000 step-verdicts/s for the rule judge on distinct pages.

    .venv/bin/python -m bench.judge               # synthetic pages
    .venv/bin/python -m bench.judge RUN [RUN...]  # also real steps of collected runs (offline web): speed and
                                                  # agreement with the oracle per constraint kind
"""

from __future__ import annotations

import asyncio
import os
import random
import sys
import time

from judge.oracle import OracleJudge
from judge.rule import RuleJudge
from judge.scoring import VerdictCache
from rollwright.schema import Constraint, PageState, Step, Task

CONS = [Constraint(name="location", value="New Orleans", kind="location"),
        Constraint(name="start_date", value="2027-02-08", kind="date"),
        Constraint(name="end_date", value="2027-02-11", kind="date"),
        Constraint(name="guests", value=3, kind="count"),
        Constraint(name="pet_friendly", value=True, kind="amenity"),
        Constraint(name="max_price", value=250, kind="price"),
        Constraint(name="made_selection", value=True, kind="selection")]
TASK = Task(task_id="b", site="staylane", start_url="http://staylane.test/", intent="bench", constraints=CONS)


def results_page(i: int, rng: random.Random) -> Step:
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
    """Best of `repeat` passes (as timeit does): the machine is shared, and the best pass is the least disturbed."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        for s in steps:
            fn(s)
        best = min(best, time.process_time() - t0)
    return len(steps) / best


def main() -> None:
    rng = random.Random(0)
    steps = [results_page(i, rng) for i in range(2000)]
    size = sum(len(s.axtree) for s in steps) / len(steps)
    rule = RuleJudge()
    rule_rate = _rate(lambda s: rule.judge_sync(TASK, s), steps[:500])
    oracle = OracleJudge()
    loop = asyncio.new_event_loop()
    oracle_rate = _rate(lambda s: loop.run_until_complete(oracle.judge(TASK, s, [])), steps[:500])
    cache = VerdictCache()
    repeated = [steps[i % 400] for i in range(2000)]  # each page seen 5 times
    cached_rate = _rate(lambda s: loop.run_until_complete(cache.get_or_judge(rule, TASK, s, [])), repeated, 1)
    load = os.getloadavg()[0]
    print(f"pages: {len(steps)} results pages, {size / 1000:.1f} kB of tree each, {len(CONS)} constraints per task; "
          f"CPU time, best of 5; load average {load:.1f} on {os.cpu_count()} cores")
    print(f"rule judge, distinct pages     : {rule_rate:8.0f} step-verdicts/s (target >= 5000)")
    print(f"rule judge via cache, 5x repeat: {cached_rate:8.0f} step-verdicts/s ({cached_rate / rule_rate:.2f}x)")
    print(f"oracle judge (floor)           : {oracle_rate:8.0f} step-verdicts/s ({oracle_rate / rule_rate:.2f}x)")


def real_runs(runs: list[str]) -> None:
    """Rule-judge speed on the real steps of collected runs, and its agreement with the oracle there."""
    from judge.metrics import judge_accuracy
    from rollwright.store import RunStore

    pairs = [(tr, i) for run in runs for tr in RunStore(run).iter_records("trajectories") for i in range(len(tr.steps))]
    rule, oracle = RuleJudge(), OracleJudge()
    loop = asyncio.new_event_loop()
    rate = _rate(lambda p: rule.judge_sync(p[0].task, p[0].steps[p[1]], p[0].steps[:p[1]]), pairs, 3)
    mine = [rule.judge_sync(tr.task, tr.steps[i], tr.steps[:i]).model_copy(update={"traj_id": tr.traj_id}) for tr, i in pairs]
    truth = [loop.run_until_complete(oracle.judge(tr.task, tr.steps[i], [])).model_copy(update={"traj_id": tr.traj_id})
             for tr, i in pairs]
    acc = judge_accuracy(mine, truth)
    ntraj = len({tr.traj_id for tr, _ in pairs})
    print(f"real steps: {len(pairs)} from {ntraj} trajectories; rule judge {rate:8.0f} step-verdicts/s")
    for kind, r in acc.items():
        if kind != "mistakes":
            print(f"  {kind:12s} n={r['n']:5d} accuracy vs oracle {100 * r['accuracy']:.1f}%")


if __name__ == "__main__":
    main()
    if sys.argv[1:]:
        real_runs(sys.argv[1:])
