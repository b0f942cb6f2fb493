"""Training tasks for the offline web, drawn programmatically with ground-truth constraints.

Why programmatic (beside LLM generation for the real web): on the offline web
the inventory is known, so every task can come with its true constraints and
a proof that it is feasible, at thousands of tasks a second. The set is
deterministic for (seed, today, sites), mixes difficulties, is deduplicated
(normalised text and constraint set), shares no text and no constraint set
with bookingarena-local, and a few percent of it is made infeasible on
purpose (a price limit below anything on offer), flagged `feasible=False`,
since tasks on the real web sometimes cannot be done either.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import math
import random
from collections.abc import Callable
from urllib.parse import urlsplit

from rollwright.schema import Task
from sites.catalog import SITES, SiteSpec, site_by_name
from sites.inventory import Inventory, cached_inventory
from tasks.bookingarena import INVENTORY_SEED, bookingarena_local
from tasks.compose import to_task
from tasks.constraints import constraint_key
from tasks.dedup import normalise
from tasks.draw import Draft, draw
from tasks.errors import GenerationError
from tasks.feasibility import matches

MIX = {"easy": 0.35, "medium": 0.35, "hard": 0.30}
COUNTS = {"easy": ([3, 4], [1, 3]), "medium": ([5, 6], [1, 1]), "hard": ([7, 8, 9], [3, 2, 1])}
INFEASIBLE_RATE = 0.03


def difficulty_of(n_constraints: int) -> str:
    return "easy" if n_constraints <= 4 else ("medium" if n_constraints <= 6 else "hard")


def resolve_sites(spec: str | list[str]) -> list[SiteSpec]:
    """ "all" (the 20 hand-made sites), site names, and `variants:SEED:N` (N generated sites), separated by
    commas; GenerationError names an unknown one."""
    from sites.variants import parse_sites_spec, variants

    names = spec if isinstance(spec, list) else [s.strip() for s in spec.split(",") if s.strip()]
    if names in (["all"], []):
        return list(SITES)
    out: list[SiteSpec] = []
    for n in names:
        generated = parse_sites_spec(n)
        if n == "all":
            out += SITES
        elif generated is not None:
            out += variants(*generated)
        else:
            try:
                out.append(site_by_name(n))
            except KeyError as e:
                raise GenerationError(str(e.args[0])) from None
    return list({s.name: s for s in out}.values())


def _price(item) -> float:
    for attr in ("nightly_price", "price", "price_low"):
        v = getattr(item, attr, None)
        if v is not None:
            return float(v)
    return 0.0


def make_infeasible(inv: Inventory, d: Draft) -> Draft | None:
    """The draft with a price limit below every item meeting its other constraints, or None."""
    others = {k: v for k, v in d.values.items() if k != "max_price"}
    found = matches(inv, d.site.name, others)
    if not found:
        return None
    cheapest = min(_price(x) for x in found)
    limit = max(1, int(math.floor(cheapest * 0.6 / 5) * 5))
    if limit >= cheapest:
        return None
    values = {**d.values, "max_price": limit}
    if matches(inv, d.site.name, values):
        return None
    return Draft(d.site, d.product, values, d.places, d.hotel, d.child_ages)


def _digest(task: Task) -> str:
    """Six hex digits of the task as drawn, its start URL without the port: the offline web listens on a free
    port each run, and an id that changed with it would make a resumed collect redo every episode (and give the
    scripted teacher, whose mistakes are drawn per task id, other mistakes on every run)."""
    u = urlsplit(task.start_url)
    neutral = task.model_copy(update={"start_url": u._replace(netloc=u.hostname or "").geturl()})
    return hashlib.sha256(neutral.model_dump_json().encode()).hexdigest()[:6]


def generate(n: int, seed: int = 0, today: dt.date | None = None, sites: str | list[str] = "all",
             port: int = 8700, infeasible_rate: float = INFEASIBLE_RATE, inventory: Inventory | None = None,
             progress: Callable[[int], None] | None = None, variants: int = 0, variant_seed: int = 0) -> list[Task]:
    """`n` tasks (deterministic for the arguments), disjoint from bookingarena-local for the same day.

    `variants=N` adds N generated sites of `variant_seed` (`sites.variants`) to the sites drawn from; each site is
    drawn as often as any other, so the constraint mix per site is the 20 sites' own."""
    if n < 0:
        raise GenerationError("the number of tasks must be 0 or more")
    if variants < 0 or variant_seed < 0:
        raise GenerationError("--variants and --variant-seed must be 0 or more")
    today = today or dt.date.today()
    inv = inventory or Inventory(cached_inventory(seed=INVENTORY_SEED, today=today))
    chosen = resolve_sites(sites)
    if variants:
        from sites.variants import variants as make_variants

        chosen = list({s.name: s for s in [*chosen, *make_variants(variant_seed, variants)]}.values())
    bench = bookingarena_local(today, port)
    texts = {normalise(t.intent) for t in bench}
    keys = {constraint_key(t.constraints) for t in bench}
    master = random.Random(f"generate:{seed}")
    diffs, weights = list(MIX), list(MIX.values())
    out: list[Task] = []
    attempts = 0
    while len(out) < n:
        attempts += 1
        if attempts > 20 * n + 100:
            raise GenerationError(f"only {len(out)} distinct tasks could be drawn of {n} asked")
        rng = random.Random(master.getrandbits(64))
        site = chosen[rng.randrange(len(chosen))]
        values, w = COUNTS[rng.choices(diffs, weights)[0]]
        d = draw(inv, site, rng.choices(values, w)[0], rng)
        if d is None:
            continue
        feasible = True
        if rng.random() < infeasible_rate:
            bad = make_infeasible(inv, d)
            if bad is not None:
                d, feasible = bad, False
        t = to_task(d, "", difficulty_of(len(d.values)), "generated", port, rng, feasible)
        text, key = normalise(t.intent), constraint_key(t.constraints)
        if text in texts or key in keys:
            continue
        texts.add(text)
        keys.add(key)
        # the index keeps ids readable; the hash keeps sets drawn for another day from reusing an id
        digest = _digest(t)
        out.append(t.model_copy(update={"task_id": f"gen-{seed}-{len(out):06d}-{digest}"}))
        if progress:
            progress(1)
    return out
