"""The teacher's prompt under a context budget: demonstrations and reasonings give way before the tree does."""

from policies.budget import char_counter
from policies.chat_policy import MIN_TREE_TOKENS
from policies.client import ChatClient
from policies.demos import DEMOS
from policies.student_prompt import ACTION_PHRASE
from policies.teacher import LLMTeacher
from policies.teacher_prompt import SYSTEM, system_prompt
from rollwright.schema import Step, Task
from tests.policies.memory_site import Obs
from tests.support.scripted_llm import ScriptedLLM

TASK = Task(task_id="t", site="staylane", start_url="http://staylane.test/", intent="Find a hotel in Paris.")
TREE = "\n".join(f"[{i}] [link] [Hotel number {i} near the old harbour]" for i in range(400))
OBS = Obs(url="http://staylane.test/search?q=Paris", title="Hotels", axtree=TREE)
HISTORY = [Step(t=i, url="http://staylane.test/", reasoning=f"reason {i} " * 30, action=f"click [{i}]")
           for i in range(6)]
count = char_counter()


def prompt_tokens(messages) -> int:
    return sum(count(m["content"]) + 8 for m in messages)


def test_system_prompt_carries_rules_actions_and_three_demos():
    assert SYSTEM == system_prompt(3) and len(DEMOS) == 3
    for d in DEMOS:
        assert d.task in SYSTEM and f"```{d.action}```" in SYSTEM
    for verb in ("click [id]", "type [id] [text] [0]", "hover [id]", "goto [url]", "go_back", "go_forward",
                 "new_tab", "tab_focus [index]", "close_tab", "stop [answer]"):
        assert verb in SYSTEM
    assert ACTION_PHRASE in SYSTEM


def test_a_roomy_context_keeps_everything_and_a_tight_one_drops_demos_first():
    client = ChatClient("http://127.0.0.1:9", "m")
    roomy = LLMTeacher(client, context_tokens=32768, max_tokens=256)
    budget, variant = roomy.plan(TASK, OBS, HISTORY)[0]
    assert variant == {"n_demos": 3, "max_reasonings": 3} and budget > count(TREE)  # the whole tree fits
    msgs = roomy.messages(TASK, OBS, HISTORY, budget, **variant)
    assert TREE in msgs[-1]["content"] and "reasoning: reason 5" in msgs[-1]["content"]
    assert "reasoning: reason 2" not in msgs[-1]["content"]  # only the last 3 reasonings; every action listed
    assert "1. click [0]" in msgs[-1]["content"]

    tight = LLMTeacher(client, context_tokens=2600, max_tokens=256)
    budget, variant = tight.plan(TASK, OBS, HISTORY)[0]
    assert variant["n_demos"] < 3 and budget >= MIN_TREE_TOKENS
    msgs = tight.messages(TASK, OBS, HISTORY, budget, **variant)
    assert prompt_tokens(msgs) + 256 <= 2600  # the whole request fits the context
    assert "lines cut ..." in msgs[-1]["content"]


async def test_context_exceeded_from_the_server_is_retried_once_with_less():
    seen = []

    def answer(body):
        seen.append(body["messages"])
        if len(seen) == 1:
            return 400, {"object": "error", "message": "This model's maximum context length is 4096 tokens."}
        return f"Pick the first.\n{ACTION_PHRASE}:\n```click [0]```"

    with ScriptedLLM(answer) as llm:
        async with ChatClient(llm.url, "m") as client:
            decision = await LLMTeacher(client, context_tokens=8192).act(TASK, OBS, HISTORY)
    assert decision.action == "click [0]" and len(seen) == 2
    assert prompt_tokens(seen[1]) < prompt_tokens(seen[0])
