"""Goals read from the benchmark's constraints, and the seeded error model."""

import datetime as dt

import pytest

from policies.scripted import ErrorModel, ScriptedTeacher, goal_of
from policies.scripted.error_model import Mistakes
from tasks.sets import load_tasks

TODAY = dt.date(2027, 1, 10)


@pytest.fixture(scope="module")
def tasks():
    return load_tasks("bookingarena-local", today=TODAY)


def test_goal_product_matches_the_form_the_site_offers(tasks):
    from sites.catalog import site_by_name

    for t in tasks:
        g = goal_of(t)
        spec = site_by_name(t.site)
        assert g.product in spec.sells, (t.intent, g.product)
        assert g.select == any(c.name == "made_selection" and c.value for c in t.constraints)


def test_guests_become_adults_when_no_children_are_given(tasks):
    t = next(t for t in tasks if {c.name for c in t.constraints} >= {"guests"} and not any(
        c.name in ("adults", "children") for c in t.constraints))
    guests = next(c.value for c in t.constraints if c.name == "guests")
    assert goal_of(t).adults == guests and goal_of(t).children == 0


def test_draw_is_deterministic_per_task_and_seed(tasks):
    em = ErrorModel.profile("default")
    t = tasks[0]
    assert em.draw(t.task_id, 3) == em.draw(t.task_id, 3)
    draws = {tuple(vars(em.draw(t.task_id, s)).values())[:7] for s in range(40)}
    assert len(draws) > 5  # seeds vary the mistakes


def test_off_profile_makes_no_mistakes_and_is_named_plain_scripted(tasks):
    teacher = ScriptedTeacher(errors="off")
    assert teacher.name == "scripted" and ScriptedTeacher().name == "scripted:default"
    for t in tasks[:30]:
        m = teacher.mistakes_for(t, seed=1)
        assert not m.applied and goal_of(t) == m.apply(goal_of(t))


def test_date_off_moves_exactly_one_date_by_one_day(tasks):
    t = next(t for t in tasks if t.site == "staylane")
    base = goal_of(t)
    for salt in range(20):
        g = Mistakes(date_off=True, salt=salt).apply(base)
        moved = [k for k in ("start", "end") if getattr(g, k) != getattr(base, k)]
        assert len(moved) == 1 and abs((getattr(g, moved[0]) - getattr(base, moved[0])).days) == 1
        assert g.end > g.start


def test_skip_filter_and_wrong_count_change_only_their_part(tasks):
    t = next(t for t in tasks if len(goal_of(t).filters) >= 2 and goal_of(t).adults)
    base = goal_of(t)
    g = Mistakes(skip_filter=True, salt=7).apply(base)
    assert len(g.filters) == len(base.filters) - 1 and set(g.filters) < set(base.filters)
    assert (g.start, g.end, g.adults) == (base.start, base.end, base.adults)
    g = Mistakes(wrong_count=True, salt=7).apply(base)
    assert abs(g.adults - base.adults) == 1 and g.filters == base.filters


def test_default_rates_come_out_near_their_probabilities(tasks):
    em = ErrorModel.profile("default")
    draws = [em.draw(t.task_id, s) for t in tasks for s in range(5)]
    rate = sum(d.date_off for d in draws) / len(draws)
    assert abs(rate - em.date_off) < 0.07
    assert abs(sum(d.early_stop for d in draws) / len(draws) - em.early_stop) < 0.06


def test_unknown_profile_is_one_clear_error():
    with pytest.raises(ValueError, match="unknown error profile 'nope'"):
        ScriptedTeacher(errors="nope")
