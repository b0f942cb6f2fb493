import datetime as dt
from collections import Counter

from rollwright.schema import CONSTRAINT_KINDS
from sites.catalog import SITES, site_by_name
from tasks.bookingarena import PAPER_MEANS, bookingarena_local
from tasks.dates import window, words
from tasks.feasibility import matches


def test_shape_six_per_site_two_per_difficulty(bench):
    assert len(bench) == 120
    per_site = Counter((t.site, t.difficulty) for t in bench)
    assert per_site == {(s.name, d): 2 for s in SITES for d in ("easy", "medium", "hard")}
    assert len({t.task_id for t in bench}) == 120
    assert len({t.intent for t in bench}) == 120


def test_constraint_means_match_the_paper(bench):
    for d, mean in PAPER_MEANS.items():
        xs = [len(t.constraints) for t in bench if t.difficulty == d]
        assert abs(sum(xs) / len(xs) - mean) < 0.05, (d, sum(xs) / len(xs))
    easy = max(len(t.constraints) for t in bench if t.difficulty == "easy")
    hard = min(len(t.constraints) for t in bench if t.difficulty == "hard" and t.site != "wayfarely")
    assert hard > easy


def test_every_task_is_feasible_through_the_database(bench, inventory):
    for t in bench:
        found = matches(inventory, t.site, {c.name: c.value for c in t.constraints})
        assert found, f"{t.task_id} has no listing meeting {[(c.name, c.value) for c in t.constraints]}"


def test_constraints_are_normalised_and_expressible_on_their_site(bench, today):
    lo, hi = window(today)
    for t in bench:
        spec = site_by_name(t.site)
        for c in t.constraints:
            assert c.name in spec.constraints, (t.task_id, c.name)
            assert c.kind == CONSTRAINT_KINDS[c.name]
            if c.kind == "date":
                assert lo <= dt.date.fromisoformat(c.value) <= hi
            elif c.kind == "count":
                assert isinstance(c.value, int) and not isinstance(c.value, bool) and c.value > 0
            elif c.kind in ("amenity", "selection"):
                assert c.value is True
            elif c.kind == "category":
                assert c.value == c.value.lower()
            elif c.kind in ("price", "rating"):
                assert isinstance(c.value, int | float) and c.value > 0


def test_places_are_canonical_and_text_says_every_date(bench, inventory):
    for t in bench:
        for c in t.constraints:
            if c.kind in ("location", "origin", "destination"):
                city = inventory.city(c.value)
                assert city is not None and city.name == c.value
            if c.kind == "date":
                assert words(dt.date.fromisoformat(c.value)) in t.intent, (t.task_id, c.value)


def test_selection_tasks_never_say_search(bench):
    for t in bench:
        selects = any(c.name == "made_selection" for c in t.constraints)
        if selects:
            assert "search" not in t.intent.lower(), t.intent
    assert 20 < sum(any(c.name == "made_selection" for c in t.constraints) for t in bench) < 120


def test_deterministic_and_port_only_changes_urls(bench, today):
    again = bookingarena_local(today=today, port=8700)
    assert [t.model_dump() for t in again] == [t.model_dump() for t in bench]
    other = bookingarena_local(today=today, port=9123)
    assert all(t.start_url == f"http://{site_by_name(t.site).host}:9123/" for t in other)
    assert [t.intent for t in other] == [t.intent for t in bench]


def test_a_later_today_moves_the_dates(bench, today):
    later = bookingarena_local(today=today + dt.timedelta(days=200))
    lo, _ = window(today + dt.timedelta(days=200))
    dates = [dt.date.fromisoformat(c.value) for t in later for c in t.constraints if c.kind == "date"]
    assert min(dates) >= lo


def _agrees(kind: str, name: str, want, got) -> bool:
    if kind == "price":
        return got <= want
    if kind == "rating":
        return got >= want
    if kind == "category":
        return str(got).lower() == want
    return got == want


def test_a_matching_item_reports_every_value_in_the_sites_own_facts(bench, inventory):
    """The offline sites' oracle speaks through each item's facts(); a matching item must agree with the task."""
    checked = 0
    for t in bench:
        found = matches(inventory, t.site, {c.name: c.value for c in t.constraints})
        ok = []
        for item in found:
            facts = item.facts()
            if all(_agrees(c.kind, c.name, c.value, facts[c.name]) for c in t.constraints if c.name in facts):
                ok.append(item)
        assert ok, t.task_id
        checked += sum(c.name in found[0].facts() for c in t.constraints)
    assert checked > 300


def test_children_ages_are_given_where_the_site_asks_for_them(bench, generated):
    import re

    asked = [t for t in bench + generated if any(c.name == "children" for c in t.constraints)]
    assert asked
    for t in asked:
        if site_by_name(t.site).children_ages:
            n = next(c.value for c in t.constraints if c.name == "children")
            m = re.search(r"\(aged ([\d, and]+)\)", t.intent)
            assert m and len(re.findall(r"\d+", m.group(1))) == n, t.intent
