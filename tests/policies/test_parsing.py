"""Reply parsing: the expected format, the variants real models write, and garbage that must not parse."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from policies.errors import ParseError
from policies.parsing import parse_reply
from policies.student_prompt import ACTION_PHRASE, student_target
from policies.teacher_prompt import reply_text
from webenv.actions import parse_action

P = ACTION_PHRASE

VALID = [
    # (reply, reasoning, action)
    (f"The form is empty.\n{P}:\n```type [14] [Lisbon] [0]```", "The form is empty.", "type [14] [Lisbon] [0]"),
    (f"Open the listing.\n{P}: ```click [33]```", "Open the listing.", "click [33]"),
    (f"Done here.\n{P}:\n```stop [The cheapest is $148]```", "Done here.", "stop [The cheapest is $148]"),
    (f"Back.\n{P}:\n```\ngo_back\n```", "Back.", "go_back"),
    (f"All set.\n{P}:\n```stop []```", "All set.", "stop []"),
]

VARIANTS = [
    # single quotes as fences
    (f"Pick the city.\n{P}:\n'''click [13]'''", "Pick the city.", "click [13]"),
    # a language tag after the opening fence
    (f"Search.\n{P}:\n```text\nclick [20]\n```", "Search.", "click [20]"),
    # the closing fence cut off (max_tokens or a stop string)
    (f"Search.\n{P}:\n```click [20]", "Search.", "click [20]"),
    # single backticks, and a bare action after the phrase, with a full stop
    (f"Search.\n{P} `click [20]`.", "Search.", "click [20]"),
    (f"Search.\n{P}:\nclick [20].", "Search.", "click [20]"),
    # the phrase in markdown bold, the colon inside or outside
    (f"Pick it.\n**{P}:**\n```click [13]```", "Pick it.", "click [13]"),
    (f"Pick it.\n**{P}**: ```click [13]```", "Pick it.", "click [13]"),
    # extra text after the action
    (f"Tick pets.\n{P}:\n```click [24]```\nAfter this I will pick the type of place.", "Tick pets.", "click [24]"),
    # no phrase: one fenced block
    ("The pets filter is off, so I tick it.\n```click [24]```", "The pets filter is off, so I tick it.", "click [24]"),
    # no phrase: one action line by itself
    ("The pets filter is off, so I tick it.\nclick [24]", "The pets filter is off, so I tick it.", "click [24]"),
    # the phrase in other case and spacing; spaces inside the action normalised
    ("Go.\nin summary,  the next action I will perform is\n```click  [5]```", "Go.", "click [5]"),
    # the same action twice without the phrase is still one action
    ("I will click [5].\n```click [5]```\nso: ```click [5]```", "I will click [5].", "click [5]"),
]

GARBAGE = [
    "",
    "   \n ",
    " Tgridcell� Jan�Parewsuests� Marchuests� Marchuests�",
    "I think I should click the search button.",  # prose, no action
    f"Let me see.\n{P}:\n```press [12]```",  # not a verb of the grammar
    f"Let me see.\n{P}:\n```click the search button```",  # no id
    f"Let me see.\n{P}:\n```click [12]\ntype [3] [Paris]```",  # two actions in one block
    "First ```click [12]``` then ```type [3] [Paris]```",  # two different actions, no phrase
    "click [12]\ntype [3] [Paris]",  # two bare action lines, no phrase
    f"Let me see.\n{P}:",  # phrase with nothing after it
    f"Let me see.\n{P}:\n``````",  # empty block
    "I'll click [12] to open the calendar",  # an action inside prose is not an action line
]


@pytest.mark.parametrize("reply,reasoning,action", VALID + VARIANTS)
def test_parses_valid_replies_and_variants(reply, reasoning, action):
    parsed = parse_reply(reply)
    assert parsed.action_text == action
    assert parsed.reasoning == reasoning


@pytest.mark.parametrize("reply", GARBAGE)
def test_rejects_garbage_with_a_message(reply):
    with pytest.raises(ParseError) as e:
        parse_reply(reply)
    assert str(e.value)


def test_grammar_error_names_the_problem():
    with pytest.raises(ParseError, match="unknown action 'press'"):
        parse_reply(f"x\n{P}:\n```press [12]```")


@pytest.mark.parametrize("action", ["click [7]", "type [3] [New York] [0]", "stop [done]", "tab_focus [1]",
                                    "goto [http://staylane.test/search?q=a]"])
def test_both_prompt_targets_round_trip(action):
    # what the student is trained on and what the teacher's demos show must parse back exactly
    for text in (student_target("Some reasoning.", action), reply_text("Some reasoning.", action)):
        parsed = parse_reply(text)
        assert (parsed.reasoning, parsed.action_text) == ("Some reasoning.", action)


def test_last_phrase_wins_when_the_model_restates_it():
    reply = f"I said {P} ```click [1]``` before, but the page changed.\n{P}:\n```click [2]```"
    assert parse_reply(reply).action_text == "click [2]"


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.characters(codec="utf-8"), max_size=300)
       | st.lists(st.sampled_from(["```", "'''", "`", P, ":", "click", "[", "]", "12", "\n", " ", "stop", "type",
                                   "go_back", "**"]), max_size=30).map("".join))
def test_any_text_parses_or_raises_parse_error_only(text):
    try:
        parsed = parse_reply(text)
    except ParseError:
        return
    assert parse_action(parsed.action_text) == parsed.action  # what comes back is always in the grammar


def test_a_click_with_its_tree_line_copied_in_is_the_click():
    """What SmolLM2-135M wrote as the LLM teacher (bench/RESULTS.md, real-model LLM paths)."""
    reply = "The banner is in the way.\nIn summary, the next action I will perform is:\n" \
            "```click [32] [button] [Reject non-essential]```"
    assert parse_reply(reply).action_text == "click [32]"
    assert parse_reply("```hover [7] [link] [Deals]```").action_text == "hover [7]"
    with pytest.raises(ParseError):  # no id in brackets: still not an action
        parse_reply("In summary, the next action I will perform is:\n```click the search button [now]```")
