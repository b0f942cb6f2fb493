"""fit_tree: fits the budget, keeps what the agent needs first, marks cuts, re-cuts consistently."""

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from policies.budget import CLIP_MARK, TRUNCATION_MARKER, char_counter, fit_tree, line_tier
from policies.teacher_prompt import teacher_messages

MARK = re.compile(r"^\[\.\.\. (\d+) lines cut")


def page(n_text: int = 300) -> str:
    lines = ["[1] [banner] [StayLane]", "[2] [dialog] [We use cookies]", "[3] [button] [Accept all]"]
    for i in range(n_text):
        lines.append(f"[{10 + 2 * i}] [StaticText] [Lovely room number {i} with a view of the old harbour]")
        lines.append(f"[{11 + 2 * i}] [link] [Room {i}]")
    lines.append("[9999] [combobox] [Where to?] [value: Par, expanded: true]")
    return "\n".join(lines)


def dropped(text: str) -> int:
    return sum(int(m.group(1)) for ln in text.splitlines() if (m := MARK.match(ln)))


def test_a_tree_that_fits_is_unchanged():
    tree = page(5)
    assert fit_tree(tree, 10_000) == tree


def test_cut_fits_keeps_urgent_and_actionable_lines_and_counts_what_went():
    tree, count = page(), char_counter()
    out = fit_tree(tree, 800, count)
    assert count(out) <= 800
    assert "[2] [dialog] [We use cookies]" in out  # what is in front of the agent survives
    assert "[9999] [combobox] [Where to?]" in out  # an open autocomplete at the end of the page too
    kept = [ln for ln in out.splitlines() if not MARK.match(ln)]
    assert all(ln in tree.splitlines() for ln in kept)  # whole lines, nothing invented
    assert len(kept) + dropped(out) == len(tree.splitlines())  # markers count exactly the cut lines
    assert sum("[link]" in ln for ln in kept) > sum("[StaticText]" in ln for ln in kept)
    order = [tree.splitlines().index(ln) for ln in kept]
    assert order == sorted(order)  # page order


def test_recutting_a_cut_tree_merges_markers():
    tree, count = page(), char_counter()
    once = fit_tree(tree, 1500, count)
    twice = fit_tree(once, 600, count)
    assert count(twice) <= 600
    kept = [ln for ln in twice.splitlines() if not MARK.match(ln)]
    assert len(kept) + dropped(twice) == len(tree.splitlines())
    assert not any(MARK.match(a) and MARK.match(b) for a, b in zip(twice.splitlines(), twice.splitlines()[1:]))


def test_a_huge_text_line_is_clipped_not_lost():
    tree = "[1] [heading] [Hotel Lumiere]\n[2] [StaticText] [" + "very long description " * 2000 + "]\n[3] [button] [Reserve]"
    out = fit_tree(tree, 400)
    assert "[3] [button] [Reserve]" in out and CLIP_MARK in out
    assert out.splitlines()[1].startswith("[2] [StaticText] [very long description")


def test_tiers():
    assert line_tier("[4] [alertdialog] [Session expired]") == 0
    assert line_tier("[4] [textbox] [Check-in] [focused: true]") == 0
    assert line_tier("[4] [button] [Search]") == 1
    assert line_tier("[4] [StaticText] [$120 a night]") == 2
    assert line_tier("[4] [button] [Menu] [expanded: false]") == 1


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["button", "StaticText", "link", "dialog", "generic"]),
                          st.text(min_size=0, max_size=120)), min_size=1, max_size=80),
       st.integers(min_value=20, max_value=600))
def test_any_tree_fits_any_budget(nodes, budget):
    tree = "\n".join(f"[{i}] [{role}] [{' '.join(text.split())}]" for i, (role, text) in enumerate(nodes))
    count = char_counter()
    assert count(fit_tree(tree, budget, count)) <= max(budget, count(TRUNCATION_MARKER.format(n=len(nodes))))


def test_teacher_prompt_cuts_the_tree_and_shows_the_marker():
    msgs = teacher_messages("find a room", "http://staylane.test/", ["StayLane (active)"], page(),
                            [], [], tree_budget_tokens=500)
    assert "lines cut ..." in msgs[1]["content"]
    assert char_counter()(msgs[1]["content"].split("ACCESSIBILITY TREE:\n", 1)[1]) <= 500
