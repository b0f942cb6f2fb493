"""bookingarena-local: the BookingArena benchmark rebuilt on the offline web.

120 tasks, 6 per site (2 easy, 2 medium, 2 hard), drawn deterministically
from a fixed seed and a "today", so their dates always fall 1-4 months after
today and every task is feasible on the inventory the sites serve for that
day. Constraint counts are allotted per difficulty so the means equal the
paper's (3.95 / 5.45 / 7.30); a site that cannot carry as many (the route
finder, the bus operator) gets fewer and the others make up the difference.
"""

from __future__ import annotations

import datetime as dt
import random
from functools import lru_cache

from rollwright.schema import Task
from sites.catalog import SITES, SiteSpec
from sites.inventory import Inventory, cached_inventory
from tasks.compose import to_task
from tasks.constraints import constraint_key
from tasks.draw import count_range, draw
from tasks.errors import GenerationError

SEED = 20250401
INVENTORY_SEED = 0  # the seed the sites serve by default
PAPER_MEANS = {"easy": 3.95, "medium": 5.45, "hard": 7.30}
PER_SITE = {"easy": 2, "medium": 2, "hard": 2}


def allot(sites: list[SiteSpec], difficulty: str, rng: random.Random) -> list[int]:
    """Constraint counts for each slot (site repeated per task) whose mean is the paper's."""
    slots = [s for s in sites for _ in range(PER_SITE[difficulty])]
    mean = PAPER_MEANS[difficulty]
    target = round(mean * len(slots))
    ranges = [count_range(s) for s in slots]
    counts = [max(lo, min(hi, int(mean))) for lo, hi in ranges]
    order = list(range(len(slots)))
    rng.shuffle(order)
    for spread in (1, 2, 3):
        for i in order * 4:
            diff = target - sum(counts)
            lo, hi = ranges[i]
            if diff > 0 and counts[i] < min(hi, int(mean) + spread):
                counts[i] += 1
            elif diff < 0 and counts[i] > max(lo, int(mean) - spread + 1):
                counts[i] -= 1
        if sum(counts) == target:
            break
    return counts


def build(inv: Inventory, port: int = 8700, seed: int = SEED) -> list[Task]:
    tasks: list[Task] = []
    seen = set()
    for difficulty in ("easy", "medium", "hard"):
        counts = iter(allot(SITES, difficulty, random.Random(f"{seed}:{difficulty}")))
        for site in SITES:
            for n in range(PER_SITE[difficulty]):
                k = next(counts)
                for attempt in range(20):
                    rng = random.Random(f"{seed}:{site.name}:{difficulty}:{n}:{attempt}")
                    d = draw(inv, site, k, rng)
                    if d is None or len(d.values) != k:
                        continue
                    t = to_task(d, f"ba-{site.name}-{difficulty}-{n + 1}", difficulty, "bookingarena-local", port, rng)
                    key = constraint_key(t.constraints)
                    if key not in seen:
                        seen.add(key)
                        tasks.append(t)
                        break
                else:
                    raise GenerationError(f"could not draw a {difficulty} task with {k} constraints on {site.name}")
    order = {s.name: i for i, s in enumerate(SITES)}
    return sorted(tasks, key=lambda t: (order[t.site], t.task_id))


@lru_cache(maxsize=8)
def _cached(today: dt.date, port: int, inventory_seed: int) -> tuple[Task, ...]:
    inv = Inventory(cached_inventory(seed=inventory_seed, today=today))
    return tuple(build(inv, port))


def bookingarena_local(today: dt.date | None = None, port: int = 8700,
                       inventory_seed: int = INVENTORY_SEED) -> list[Task]:
    """The 120 benchmark tasks for `today` (default: the real today) with start URLs on `port`.

    `today` and `inventory_seed` must be those the sites are served with (`rollwright sites serve
    --today ... --seed ...`; both default alike), since feasibility holds on that inventory.
    """
    return [t.model_copy(deep=True) for t in _cached(today or dt.date.today(), port, inventory_seed)]
