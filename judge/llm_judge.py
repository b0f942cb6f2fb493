"""The LLM and VLM judges: one prompt, its parser, and bounded retries.

The prompt (our own words) gives the task, its constraints as name: value
pairs, and what `inputs` allows: the URL, the accessibility tree, the
screenshot (as an image content part), the previous actions. The model
reasons first and then writes one JSON object keyed by constraint name with
`ground_truth`, `agent_state` and `matching`. `judge.answer` reads it
leniently. An unreadable answer is asked again (bounded); a judge that still
fails, or whose server fails, gives an `unjudged` verdict.

The user message ends with the answer's shape (the constraint names, a JSON
skeleton), after the page: a small model continues whatever it read last,
and SmolLM2-135M, given the page last, copied the tree instead of judging it
(bench/RESULTS.md, issue 22 item 5). The re-ask repeats the question with the
note instead of replaying the bad answer, which such a model only continues.
"""

from __future__ import annotations

import json
from typing import Any

from judge.answer import read_answer
from judge.base import SCREENSHOT_URL, TREE_URL, Judge, JudgeInputs, unjudged, verdict
from judge.errors import AnswerUnparseable
from policies.budget import fit_tree
from rollwright.schema import Step, Task, Verdict

JUDGE_SYSTEM = (
    "You check a web agent's progress on a booking task. You get the task, the list of constraints it "
    "implies (name: required value), and what the agent is looking at now. For every constraint decide "
    "whether the current page state satisfies it.\n"
    "Rules:\n"
    "- A value is satisfied only when it is visibly set on the page (a filled field, a selected date, a "
    "checked filter, a listing's own details) or written in the URL. If the page does not show it, look in "
    "the URL. Do not assume that something typed earlier took effect.\n"
    "- Compare meaning, not spelling: 'Feb 8, 2027' equals 2027-02-08, 'NYC' equals New York, 'three' equals 3. "
    "A price bound is met by a price at or below it, a rating bound by a rating at or above it.\n"
    "- made_selection is true only when the page is dedicated to one single listing (its details, rooms or "
    "booking page), never on a list of search results.\n"
    "First think it through step by step in a few sentences. Then write one JSON object, with one entry per "
    "constraint name: {\"<name>\": {\"ground_truth\": <required value>, \"agent_state\": <value you see, "
    "or null>, \"matching\": true or false}, ...}"
)
RETRY_NOTE = ("I could not read a JSON verdict in your answer. Reply again with only the JSON object, one entry "
              "per constraint: {\"<name>\": {\"ground_truth\": ..., \"agent_state\": ..., \"matching\": true|false}}")


def judge_messages(task: Task, step: Step, history: list[Step], inputs: JudgeInputs,
                   tree_budget_tokens: int = 6000) -> list[dict[str, Any]]:
    cons = "\n".join(f"- {c.name}: {json.dumps(c.value)}" for c in task.constraints)
    parts = [f"TASK: {task.intent}", f"CONSTRAINTS:\n{cons}"]
    if inputs.history:
        acts = "\n".join(f"{i + 1}. {s.action}" for i, s in enumerate(history) if s.action) or "None"
        parts.append(f"PREVIOUS ACTIONS:\n{acts}")
    if inputs.url:
        parts.append(f"CURRENT URL: {step.url}")
    if inputs.tree:
        parts.append(f"ACCESSIBILITY TREE OF THE CURRENT PAGE:\n{fit_tree(step.axtree, tree_budget_tokens)}")
    if inputs.screenshot:
        parts.append("A screenshot of the current page is attached.")
    parts.append(answer_shape(task))
    return [{"role": "system", "content": JUDGE_SYSTEM}, {"role": "user", "content": "\n\n".join(parts)}]


def answer_shape(task: Task) -> str:
    skeleton = ", ".join(f"{json.dumps(c.name)}: {{\"ground_truth\": {json.dumps(c.value)}, \"agent_state\": ..., "
                         f"\"matching\": true or false}}" for c in task.constraints)
    names = ", ".join(c.name for c in task.constraints)
    return (f"YOUR ANSWER: judge each constraint ({names}) against the page above. Reason in a few sentences, "
            f"then write the JSON object:\n{{{skeleton}}}")


def retry_messages(messages: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The first question again with RETRY_NOTE appended to its last user message."""
    *head, last = messages
    return [*head, {**last, "content": f"{last['content']}\n\n{RETRY_NOTE}"}]


class LLMJudge(Judge):
    """`llm` (tree + URL by default) and `vlm` (screenshot + URL by default) over one ChatClient."""

    def __init__(self, client: Any, inputs: JudgeInputs = TREE_URL, kind: str = "llm", retries: int = 2,
                 max_tokens: int = 1024, temperature: float = 0.0, name: str | None = None):
        self.client, self.inputs, self.kind = client, inputs, kind
        self.retries, self.max_tokens, self.temperature = retries, max_tokens, temperature
        default = TREE_URL if kind == "llm" else SCREENSHOT_URL
        self.name = name or (kind if inputs == default else f"{kind}@{inputs.spec()}")

    async def judge(self, task: Task, step: Step, history: list[Step]) -> Verdict:
        from policies.errors import PolicyError

        if self.inputs.screenshot and not step.screenshot:
            return unjudged(self.name, step, "the step has no screenshot", task.constraints)
        first = judge_messages(task, step, history, self.inputs)
        messages = first
        images = [step.screenshot] if self.inputs.screenshot and step.screenshot else None
        last_error = ""
        for _ in range(self.retries + 1):
            try:
                res = await self.client.chat(messages, temperature=self.temperature, max_tokens=self.max_tokens,
                                             images=images)
            except PolicyError as e:
                return unjudged(self.name, step, f"judge LLM failed: {e}", task.constraints)
            try:
                return verdict(self.name, step, read_answer(res.text, task.constraints))
            except AnswerUnparseable as e:
                last_error = str(e)
                messages = retry_messages(first)
        return unjudged(self.name, step, f"unreadable judge answer after {self.retries + 1} tries: {last_error}",
                        task.constraints)
