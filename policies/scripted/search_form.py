"""The plan for a page with a search form: which field to fill next, then submit.

Order mirrors how people fill these forms: trip type first (it shows or hides
the return date), places, dates, travellers, cabin, pets, then the search
button. Each field is checked against what the tree shows before it is
touched, so a field already right (a default of 2 adults, a date the site
kept) costs no step.
"""

from __future__ import annotations

import re

from policies.scripted.fields import counts_move, date_move, place_move
from policies.scripted.goals import Goal
from policies.scripted.moves import Memory, Move
from policies.scripted.tree import Node, Tree, clean

_SUBMIT = re.compile(r"^(search|find|compare|check availability|show|look up|go$|get )", re.I)
_PLACE_KEYS = {"stays": ("location",), "flights": ("origin", "destination"), "bus": ("origin", "destination"),
               "routes": ("origin", "destination")}


def search_form(tree: Tree) -> Node | None:
    return tree.find("search")


def form_move(tree: Tree, goal: Goal, mem: Memory) -> Move | None:
    """The next step on a page whose search form is showing; None when nothing is left but to search."""
    form = search_form(tree)
    if form is None:
        return None
    if goal.product == "stays" and not tree.find(("combobox", "textbox"), r"^(destination|where|location|city)"):
        link = tree.find("link", r"^(stays|hotels|homes)$")
        if link is not None and mem.attempt("switch:stays", 2):
            return Move(f"click [{link.id}]", "switch_product", {"tab": link.name})
    if goal.trip_type:
        want = "one way" if "one" in clean(goal.trip_type) else "round trip"
        radio = tree.find("radio", "^" + want + "$")
        if radio is not None and not radio.checked and mem.attempt(f"trip:{radio.id}"):
            return Move(f"click [{radio.id}]", "trip_type", {"value": radio.name})
    for key in _PLACE_KEYS[goal.product]:
        value = getattr(goal, key)
        if value:
            mv = place_move(tree, key, value, mem)
            if mv is not None:
                return mv
    dates = (("start", goal.start), ("end", goal.end)) if goal.product == "stays" else (
        ("depart", goal.depart), ("ret", goal.ret))
    for key, value in dates:
        if value is not None:
            mv = date_move(tree, key, value, mem)
            if mv is not None:
                return mv
    mv = counts_move(tree, goal, mem)
    if mv is not None:
        return mv
    if goal.cabin:
        cabin = tree.find("combobox", r"^cabin")
        if cabin is not None and clean(cabin.value) != clean(goal.cabin) and mem.attempt(f"cabin:{cabin.id}"):
            return Move(f"type [{cabin.id}] [{goal.cabin}]", "cabin", {"value": goal.cabin})
    if goal.filters.get("pet_friendly"):
        pets = tree.find("checkbox", r"pets")
        if pets is not None and not pets.checked and mem.attempt(f"pets:{pets.id}"):
            return Move(f"click [{pets.id}]", "pets", {"label": pets.name})
    return None


def submit_move(tree: Tree, goal: Goal, mem: Memory) -> Move | None:
    form = search_form(tree)
    if form is None:
        return None
    buttons = [b for b in tree.find_all("button") if b.index > form.index and _SUBMIT.search(b.name)]
    if not buttons or not mem.attempt(f"submit:{buttons[0].id}", 2) or not mem.attempt("submit", 4):
        return None
    b = buttons[0]
    return Move(f"click [{b.id}]", "submit", {"label": b.name, "form": form.name, "filled": describe(goal)})


def describe(goal: Goal) -> str:
    """The search in a few words ("Paris, February 8 - 11, 2 adults"), for the reasoning."""
    parts = []
    if goal.location:
        parts.append(goal.location)
    if goal.origin and goal.destination:
        parts.append(f"{goal.origin} to {goal.destination}")
    first, last = (goal.start, goal.end) if goal.product == "stays" else (goal.depart, goal.ret)
    if first and last:
        parts.append(f"{first:%B} {first.day} to {last:%B} {last.day}")
    elif first:
        parts.append(f"{first:%B} {first.day}")
    if goal.product == "stays" and goal.adults:
        parts.append(f"{goal.adults} adult{'s' if goal.adults != 1 else ''}"
                     + (f" and {goal.children} child{'ren' if goal.children != 1 else ''}" if goal.children else ""))
    elif goal.product != "stays" and goal.passengers:
        parts.append(f"{goal.passengers} passenger{'s' if goal.passengers != 1 else ''}")
    return ", ".join(parts) or "the search the task describes"
