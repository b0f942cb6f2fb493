"""One prompt builder for training and serving: an example curated from a step, encoded for training, is
the very string the served student sends for that step; the cut keeps what the task names."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from judge.curate import build_examples
from policies.budget import fit_tree
from policies.student import StudentPolicy
from policies.student_prompt import PromptFit, render_prompt, student_target
from rollwright.schema import Step, Task, Trajectory
from train.prompt_recall import element_recall
from train.sft import encode_texts

INTENT = "Find a hotel in Lisbon for 2 guests with free cancellation"


def _tree(n: int = 400) -> str:
    lines = ["[1] [textbox] [Destination]", "[2] [button] [Search]"]
    lines += [f"[{i}] [link] [Seaside Villa number {i}] [url: /stay/{i}?s=eyJhIjo0LCJjIjoiQnJ1c3NlbHMiLCJmIjpbXSwi]"
              for i in range(3, n)]
    lines += [f"[{n}] [checkbox] [Free cancellation] [checked: false]", f"[{n + 1}] [StaticText] [Lisbon, Portugal]"]
    return "\n".join(lines)


def _trajectory(tree: str) -> Trajectory:
    task = Task(task_id="t1", site="staylane", start_url="http://127.0.0.1:8000/", intent=INTENT,
                difficulty="easy", constraints=[], source="test")
    steps = [Step(t=0, url="http://127.0.0.1:8000/", axtree="[1] [textbox] [Destination]", action="type [1] [Lisbon]",
                  reasoning="The form is empty, so I type the city."),
             Step(t=1, url="http://127.0.0.1:8000/results?city=Lisbon", axtree=tree, action="click [400]",
                  reasoning="The results need the free-cancellation filter.")]
    return Trajectory(traj_id="tr1", task=task, policy="scripted", seed=0, attempt=0, steps=steps,
                      status="stopped", end_reason="stop")


class _NoServer:
    """Stands in for the LLM server: this test only builds prompts, it never asks one."""

    model = "student"


def test_a_curated_example_trains_on_the_string_the_served_student_sends(tokenizer):
    tree = _tree()
    traj = _trajectory(tree)
    example = build_examples(traj, SimpleNamespace(steps=[0, 1], relabel=None), "partial")[1]
    enc = encode_texts(tokenizer, example.prompt, example.target, max_len=640, reply_tokens=96)
    n_prompt = next(i for i, lab in enumerate(enc.labels) if lab != -100)
    trained = tokenizer.decode(enc.input_ids[:n_prompt])

    policy = StudentPolicy(_NoServer(), tokenizer=tokenizer, prompt_tokens=640 - 96)
    obs = SimpleNamespace(url=traj.steps[1].url, axtree=tree)
    budget, _ = policy.plan(traj.task, obs, traj.steps[:1])[0]
    messages = policy.messages(traj.task, obs, traj.steps[:1], budget)
    served = render_prompt(tokenizer, messages[1]["content"])
    assert enc.refit, "the tree had to be cut for this length: the test is about the cut"
    assert trained == served
    assert len(tokenizer(served, add_special_tokens=False)["input_ids"]) <= 640 - 96
    assert "[400] [checkbox] [Free cancellation]" in served  # the task names it: the cut keeps it


def test_the_target_is_never_cut_and_a_long_one_is_dropped(tokenizer):
    from train.errors import ExampleTooLong

    prompt = build_examples(_trajectory(_tree()), SimpleNamespace(steps=[0, 1], relabel=None), "partial")[1].prompt
    long_target = student_target("word " * 200, "click [400]")
    with pytest.raises(ExampleTooLong, match="reply budget"):
        encode_texts(tokenizer, prompt, long_target, max_len=640, reply_tokens=96)
    enc = encode_texts(tokenizer, prompt, student_target("Filter now.", "click [400]"), max_len=640, reply_tokens=96)
    assert tokenizer.decode([t for t in enc.labels if t != -100]).startswith("Filter now.")


def test_the_task_ranks_the_tree_lines_a_cut_keeps():
    tree = _tree()
    plain = fit_tree(tree, 300)
    ranked = fit_tree(tree, 300, query=INTENT)
    assert "Free cancellation" not in plain  # page order alone spends the budget on the listings first
    assert "Free cancellation" in ranked and "[1] [textbox] [Destination]" in ranked
    assert fit_tree(tree, 10**6, query=INTENT) == tree  # a tree that fits is left alone


def test_element_recall_counts_the_acted_on_element_after_the_cut(tokenizer):
    example = build_examples(_trajectory(_tree()), SimpleNamespace(steps=[0, 1], relabel=None), "partial")[1]
    fit = PromptFit.for_tokenizer(tokenizer, 544)
    assert element_recall([(example.prompt, "click [400]")], fit).rate == 1.0
    assert element_recall([(example.prompt, "click [50]")], fit).rate == 0.0  # a listing the cut dropped
    assert element_recall([(example.prompt, "click [99999]")], fit).steps == 0  # never on the page: not counted
