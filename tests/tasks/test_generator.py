import datetime
import random
from collections import Counter

import pytest

from tasks.constraints import constraint_key
from tasks.dedup import normalise
from tasks.errors import GenerationError
from tasks.feasibility import matches
from tasks.generator import difficulty_of, generate


def _key(t):
    return {c.name: c.value for c in t.constraints}


def test_same_seed_same_tasks_other_seed_other_tasks(generated, inventory, today):
    again = generate(800, seed=7, today=today, inventory=inventory)
    assert [t.model_dump() for t in again] == [t.model_dump() for t in generated]
    other = generate(200, seed=8, today=today, inventory=inventory)
    assert len({t.intent for t in other} & {t.intent for t in generated}) < 5


def test_ids_do_not_depend_on_the_port_the_web_listens_on(inventory, today):
    """A collect starts the offline web on a free port: a resumed run must find its episodes under the same ids."""
    a = generate(30, seed=7, today=today, inventory=inventory, port=8700)
    b = generate(30, seed=7, today=today, inventory=inventory, port=41234)
    assert [t.task_id for t in a] == [t.task_id for t in b]
    assert {t.start_url.split("/")[2].split(":")[1] for t in b} == {"41234"}
    other_day = generate(30, seed=7, today=today + datetime.timedelta(days=1), port=8700)
    assert len({t.task_id for t in a} & {t.task_id for t in other_day}) < 3


def test_deduplicated_text_and_constraint_sets(generated):
    assert len({normalise(t.intent) for t in generated}) == len(generated)
    assert len({constraint_key(t.constraints) for t in generated}) == len(generated)
    assert len({t.task_id for t in generated}) == len(generated)


def test_disjoint_from_the_benchmark(generated, bench):
    assert not {normalise(t.intent) for t in generated} & {normalise(t.intent) for t in bench}
    assert not {constraint_key(t.constraints) for t in generated} & {constraint_key(t.constraints) for t in bench}


def test_mix_of_difficulties_and_sites(generated):
    diffs = Counter(t.difficulty for t in generated)
    assert all(diffs[d] > 0.2 * len(generated) for d in ("easy", "medium", "hard"))
    assert all(t.difficulty == difficulty_of(len(t.constraints)) for t in generated)
    assert len({t.site for t in generated}) == 20
    from sites.catalog import site_by_name

    assert all(c.name in site_by_name(t.site).constraints for t in generated for c in t.constraints)
    openers = Counter(t.intent.split()[0] for t in generated)
    assert len(openers) >= 8  # varied wording, not one template


def test_a_few_percent_infeasible_and_flagged_truthfully(generated, inventory):
    bad = [t for t in generated if not t.feasible]
    assert 0.005 * len(generated) <= len(bad) <= 0.08 * len(generated)
    for t in bad:
        assert not matches(inventory, t.site, _key(t)), t.task_id
    for t in random.Random(0).sample([t for t in generated if t.feasible], 150):
        assert matches(inventory, t.site, _key(t)), t.task_id


def test_site_selection_and_errors(inventory, today):
    few = generate(30, seed=1, today=today, sites="nestaway,coachrider", inventory=inventory)
    assert {t.site for t in few} <= {"nestaway", "coachrider"} and len(few) == 30
    with pytest.raises(GenerationError, match="no site named 'nowhere'"):
        generate(5, today=today, sites="nowhere", inventory=inventory)
    assert generate(0, today=today, inventory=inventory) == []
