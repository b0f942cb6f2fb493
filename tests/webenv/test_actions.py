"""The action grammar: parse_action and str() round-trip; errors say what was wrong."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from webenv import (
    ActionParseError,
    Click,
    CloseTab,
    GoBack,
    GoForward,
    Goto,
    Hover,
    NewTab,
    Stop,
    TabFocus,
    Type,
    parse_action,
)

ids = st.from_regex(r"[A-Za-z0-9_.:-]{1,8}", fullmatch=True)
# text on one line (the grammar is line-based); brackets, spaces and flag-like tails included
text = st.text(st.characters(blacklist_categories=("Cs", "Zl", "Zp", "Cc")), max_size=40)
urls = st.from_regex(r"https?://[a-z0-9.-]{1,20}(/[A-Za-z0-9_./?=&%\[\]-]{0,30})?", fullmatch=True)
actions = st.one_of(
    st.builds(Click, ids), st.builds(Hover, ids), st.builds(Type, ids, text, st.booleans()),
    st.builds(Goto, urls), st.builds(Stop, text), st.builds(TabFocus, st.integers(0, 99)),
    st.just(GoBack()), st.just(GoForward()), st.just(NewTab()), st.just(CloseTab()),
)


@settings(max_examples=300, deadline=None)
@given(actions)
def test_str_then_parse_round_trips(action):
    assert parse_action(str(action)) == action


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=30))
def test_parse_either_succeeds_or_raises_a_clear_error(line):
    try:
        action = parse_action(line)
    except ActionParseError as e:
        assert str(e)
    else:
        assert parse_action(str(action)) == action


@pytest.mark.parametrize("line, expected", [
    ("type [5] [New York] [0]", Type("5", "New York", enter=False)),
    ("type [5] [search [draft]]", Type("5", "search [draft]")),
    ("  click [ 12 ]  ", Click("12")),
    ("stop", Stop("")),
    ("stop [Paris, 2 adults]", Stop("Paris, 2 adults")),
    ("tab_focus [2]", TabFocus(2)),
])
def test_examples(line, expected):
    assert parse_action(line) == expected


@pytest.mark.parametrize("line, message", [
    ("", "empty action"),
    ("scroll [down]", "unknown action 'scroll'"),
    ("click 12", "expected one argument in brackets"),
    ("click [a b]", "element id must be like [12]"),
    ("tab_focus [one]", "tab index must be a number"),
    ("goto []", "empty url"),
    ("go_back [1]", "takes no argument"),
    ("type [5] hello", "expected the text in brackets"),
    ("type hello", "expected [id] first"),
    ("42", "no action verb"),
])
def test_errors_name_the_problem(line, message):
    with pytest.raises(ActionParseError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_action(line)
