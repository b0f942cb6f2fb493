"""The teacher's prompt layout against what SmolLM2-135M actually wrote (issue 22 item 5).

The reply texts are copied from runs against the real model served by `transformers serve`;
no model runs here (the scripted server answers with those texts)."""

from policies.client import ChatClient
from policies.demos import DEMOS
from policies.parsing import parse_reply
from policies.student_prompt import ACTION_PHRASE
from policies.teacher import LLMTeacher
from rollwright.schema import Task
from tests.policies.memory_site import Obs
from tests.support.scripted_llm import ScriptedLLM

TASK = Task(task_id="kyoto", site="staylane", start_url="http://staylane.test/",
            intent="On StayLane, show me hotels in Kyoto for 2 adults for 3 nights, March 8, 2027 to March 11, 2027.")
OBS = Obs(url="http://staylane.test/", title="StayLane",
          axtree="[1] [RootWebArea] [StayLane]\n[10] [combobox] [Where are you going?]\n[34] [button] [Accept cookies]")

# With the demonstrations inside the system message, every reply continued the prompt's layout.
ECHO_WITH_DEMOS_IN_SYSTEM = (
    "TASK: On StayLane, show me hotels in Kyoto for 2 adults for 3 nights, March 8, 2027 to March 11, 2027.\n\n"
    "PREVIOUS ACTIONS:\n1. click [34]\n2. type [10] [Kyoto] [0]\n3. click [37]\n4. click [12]\n5. click [13]\n"
    "6. click [14]\n7. click [15]\n8. click [16]\n9. click")
# The same step with the demonstration as a chat turn: reasoning (borrowed from the demo) and an action.
REPLY_WITH_DEMO_TURNS = (
    "I typed 'Lisb' and the box now offers suggestions. The city itself is option [34]; [35] is a cookie, so I "
    "decide to use [34]. Dates and guests come next; the guest button already shows 2 adults.\n"
    "In summary, the next action I will perform is:\n```click [34]```")


def test_demonstrations_are_chat_turns_before_the_step():
    teacher = LLMTeacher(ChatClient("http://127.0.0.1:9", "m"), context_tokens=32768, max_tokens=128)
    budget, variant = teacher.plan(TASK, OBS, [])[0]
    msgs = teacher.messages(TASK, OBS, [], budget, **variant)
    assert [m["role"] for m in msgs] == ["system"] + ["user", "assistant"] * len(DEMOS) + ["user"]
    assert "EXAMPLE" not in msgs[0]["content"] and DEMOS[0].task not in msgs[0]["content"]
    assert msgs[-1]["content"].startswith(f"TASK: {TASK.intent}") and "[34] [button]" in msgs[-1]["content"]
    for demo, answer in zip(DEMOS, msgs[2:-1:2]):
        assert parse_reply(answer["content"]).action_text == demo.action  # each demo reply is in the format


def test_a_tight_context_drops_demo_turns_in_pairs():
    teacher = LLMTeacher(ChatClient("http://127.0.0.1:9", "m"), context_tokens=2048, max_tokens=128)
    budget, variant = teacher.plan(TASK, OBS, [])[0]
    msgs = teacher.messages(TASK, OBS, [], budget, **variant)
    assert variant["n_demos"] < len(DEMOS)
    assert [m["role"] for m in msgs] == ["system"] + ["user", "assistant"] * variant["n_demos"] + ["user"]


async def test_real_replies_become_data_or_an_action():
    with ScriptedLLM([ECHO_WITH_DEMOS_IN_SYSTEM, REPLY_WITH_DEMO_TURNS]) as llm:
        async with ChatClient(llm.url, "m", max_retries=0) as client:
            teacher = LLMTeacher(client, context_tokens=8192, max_tokens=128)
            echo = await teacher.act(TASK, OBS, [])
            good = await teacher.act(TASK, OBS, [])
    assert echo.action is None and "no action found" in echo.parse_error  # numbered history lines are no action
    assert good.action == "click [34]" and good.parse_error is None and ACTION_PHRASE not in good.reasoning
    assert llm.requests[0]["messages"][-1]["role"] == "user"


def test_request_timeout_option_reaches_every_client_of_the_pool():
    from policies.pool import ServerPool

    pool = ServerPool([ChatClient("http://127.0.0.1:9", "m"), ChatClient("http://127.0.0.1:10", "m")])
    LLMTeacher(pool, request_timeout_s=300)  # what policy_options: {request_timeout_s: 300} builds
    assert [c.timeout_s for c in pool.clients] == [300.0, 300.0]


# From the collect run with demonstrations as turns: the action carries the tree line's role and name,
# and the same reply came back at the next two steps (temperature 0, the page unchanged).
ACTION_WITH_TREE_TEXT = (
    "The results page has the right destination, but the search box is unchecked. I will check the destination "
    "box and check the check-out date.\nIn summary, the next action I will perform is:\n"
    "```click [32] [search] [Reject non-essential]\n```")
# the same reply with the action's verb lost as well: still no action (the copied tree line alone parses now,
# policies.parsing takes `click [32] [search] [...]` as `click [32]`)
UNUSABLE = ACTION_WITH_TREE_TEXT.replace("```click [32]", "```press [32]")


def test_after_an_unusable_reply_the_next_prompt_says_why():
    from policies.errors import ParseError
    from rollwright.schema import Step

    try:
        parse_reply(UNUSABLE)
        raise AssertionError("the reply was expected not to parse")
    except ParseError as e:
        error = f"not an action: {e}"
    assert parse_reply(ACTION_WITH_TREE_TEXT).action_text == "click [32]"
    failed = Step(t=0, url=OBS.url, reasoning=UNUSABLE, parse_error=error)
    teacher = LLMTeacher(ChatClient("http://127.0.0.1:9", "m"), context_tokens=8192, max_tokens=128)
    budget, variant = teacher.plan(TASK, OBS, [failed])[0]
    step_text = teacher.messages(TASK, OBS, [failed], budget, **variant)[-1]["content"]
    assert step_text.rstrip().endswith(f"\"{ACTION_PHRASE}:\" and one action such as ```click [12]```.")
    assert "YOUR LAST REPLY COULD NOT BE USED" in step_text and "unknown action 'press'" in step_text
    assert "PREVIOUS ACTIONS:\nNone yet" in step_text  # an unparsed reply is no action taken
    fine = Step(t=0, url=OBS.url, reasoning="ok", action="click [34]")
    budget, variant = teacher.plan(TASK, OBS, [failed, fine])[0]
    assert "COULD NOT BE USED" not in teacher.messages(TASK, OBS, [failed, fine], budget, **variant)[-1]["content"]


def test_the_rules_say_an_action_names_the_id_alone():
    teacher = LLMTeacher(ChatClient("http://127.0.0.1:9", "m"), context_tokens=8192, max_tokens=128)
    system = teacher.messages(TASK, OBS, [], 4000, n_demos=0)[0]["content"]
    assert "by the id alone" in system and "never with the role or name from the tree" in system
