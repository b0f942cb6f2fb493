"""Reading the tree and planning form fields on tree text shaped like the offline sites' pages."""

import datetime as dt

from policies.scripted.fields import count_move, date_move, place_move, shown_date, summary_counts
from policies.scripted.goals import Goal
from policies.scripted.moves import Memory
from policies.scripted.search_form import form_move, submit_move
from policies.scripted.tree import Tree

HOME = """[10] [RootWebArea] [Some site]
[2] [search] [Search stays]
[479] [StaticText] [Destination]
[3] [combobox] [Destination] [expanded: false]
[36] [button] [Check-in: Add date]
[40] [button] [Check-out: Add date]
[44] [button] [2 adults · 0 children · 1 rooms] [expanded: false]
[453] [button] [Search stays]
[454] [region] [Popular destinations]"""


def test_tree_parses_roles_names_and_props():
    t = Tree("[4] [combobox] [Destination] [value: Par, expanded: true, focused: true]\nnot a line\n"
             "[5] [link] [Next page] [url: /r?x=1&y=2]")
    assert [(n.id, n.role, n.name) for n in t] == [("4", "combobox", "Destination"), ("5", "link", "Next page")]
    assert t.nodes[0].value == "Par" and t.nodes[0].expanded and t.nodes[1].url == "/r?x=1&y=2"


def test_section_stops_at_the_next_landmark():
    t = Tree(HOME)
    body = t.section(t.find("search"))
    assert body[0].name == "Destination" and body[-1].name == "Search stays"


def test_form_fills_place_first_then_picks_the_suggestion():
    goal = Goal(product="stays", location="Paris", start=dt.date(2027, 2, 8), end=dt.date(2027, 2, 11), adults=2)
    mem = Memory()
    mv = form_move(Tree(HOME), goal, mem)
    assert mv.action == "type [3] [Paris] [0]" and mv.why == "type_place"
    typed = HOME.replace("[3] [combobox] [Destination] [expanded: false]",
                         "[3] [combobox] [Destination] [value: Paris, expanded: true]\n"
                         "[33] [listbox] [Destination suggestions]\n[748] [option] [Park City, Utah, United States]\n"
                         "[749] [option] [Paris, Ile-de-France, France]")
    mv = form_move(Tree(typed), goal, mem)
    assert mv.action == "click [749]"  # the exact city, not the first prefix match
    picked = HOME.replace("[expanded: false]\n[36]", "[value: Paris, Ile-de-France, France, expanded: false]\n[36]")
    assert form_move(Tree(picked), goal, mem).action == "click [36]"  # on to the calendar


def test_calendar_moves_forward_to_the_month_then_picks_the_day():
    goal_day = dt.date(2027, 3, 2)
    tree = Tree("""[36] [button] [Check-in: Add date]
[915] [dialog] [Choose check-in date]
[754] [button] [Previous month] [disabled: true]
[755] [button] [Next month]
[757] [heading] [January 2027]
[771] [button] [Friday, January 1, 2027] [disabled: true]""")
    mv = date_move(tree, "start", goal_day, Memory())
    assert mv.action == "click [755]" and mv.why == "month_nav"
    tree = Tree("""[36] [button] [Check-in: Add date]
[915] [dialog] [Choose check-in date]
[757] [heading] [March 2027]
[801] [button] [Tuesday, March 2, 2027]""")
    assert date_move(tree, "start", goal_day, Memory()).action == "click [801]"
    assert date_move(Tree("[36] [button] [Check-in: Tue, Mar 2]"), "start", goal_day, Memory()) is None


def test_typed_dates_follow_the_label_format_and_selects_take_month_then_day():
    d = dt.date(2027, 2, 17)
    eu = Tree("[6] [textbox] [Depart (DD/MM/YYYY)]")
    assert date_move(eu, "depart", d, Memory()).action == "type [6] [17/02/2027] [0]"
    us = Tree("[6] [textbox] [Check-in (MM/DD/YYYY)] [value: 02/17/2027]")
    assert date_move(us, "start", d, Memory()) is None
    sel = Tree("[5] [combobox] [Check-in month] [value: Month, expanded: false]\n"
               "[6] [combobox] [Check-in day] [value: Day, expanded: false]")
    assert date_move(sel, "start", d, Memory()).action == "type [5] [February 2027]"
    sel2 = Tree("[5] [combobox] [Check-in month] [value: February 2027]\n[6] [combobox] [Check-in day] [value: Day]")
    assert date_move(sel2, "start", d, Memory()).action == "type [6] [17]"


def test_stepper_reads_the_count_and_never_repeats_one_click_three_times():
    tree = Tree("""[40] [button] [Decrease passengers]
[88] [StaticText] [−]
[89] [StaticText] [1]
[42] [button] [Increase passengers]
[90] [StaticText] [+]""")
    mem = Memory()
    first = count_move(tree, "passengers", 4, mem)
    assert first.action == "click [42]"
    mem.last_action = first.action
    assert count_move(tree, "passengers", 4, mem).action == "click [90]"  # the + inside the same button
    assert count_move(tree, "passengers", 1, Memory()) is None


def test_summary_counts_and_submit():
    assert summary_counts("2 adults · 1 children · 3 rooms") == {"adults": 2, "children": 1, "rooms": 3}
    assert summary_counts("1 passengers") == {"passengers": 1}
    assert submit_move(Tree(HOME), Goal(product="stays"), Memory()).action == "click [453]"


def test_shown_date_reads_the_formats_sites_print():
    assert shown_date("Mon, Feb 8") == (2, 8)
    assert shown_date("2027-03-02") == (3, 2)
    assert shown_date("Add date") is None


def test_place_move_gives_up_after_three_tries_without_suggestions():
    tree = Tree("[3] [combobox] [From] [value: Oslo, expanded: false]")
    mem = Memory()
    moves = [place_move(tree, "origin", "Oslo", mem) for _ in range(4)]
    assert [m is None for m in moves] == [False, False, False, True]
