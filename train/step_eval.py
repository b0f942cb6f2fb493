"""Offline step accuracy on held-out teacher steps, Mind2Web-style: element, operation, step SR.

Why offline as well as episodes: an episode's SR moves by whole tasks and
hides where a student goes wrong; scoring the student's next action on the
teacher's own states says whether it picks the right element (grounding) and
the right operation (the action and its value), one step at a time, from the
same prompt the served student builds (PromptFit, policies.student_prompt).

    steps = held_out_steps(["runs/exp/runs/teacher-held-out"], limit=24)
    scores = score_steps(model, tokenizer, steps, prompt_tokens=896, max_new_tokens=72)

The model is a transformers causal LM (a PeftModel for a student); greedy
decoding, as the served student's first try.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from policies.errors import ParseError
from policies.parsing import parse_reply
from policies.student_prompt import TREE_HEADER, PromptFit, render_prompt, student_user_text
from train.prompt_recall import acted_id, shows
from webenv.actions import ActionParseError, parse_action


@dataclass(frozen=True)
class HeldOutStep:
    traj_id: str
    t: int
    prompt: str  # the student's user text before the fit, as the curator writes it
    action: str  # the teacher's action
    tree: str = ""  # the page's whole tree, before any cut


def held_out_steps(runs: Iterable[str], limit: int | None = None) -> list[HeldOutStep]:
    """Every acting step of the runs' trajectories (stop included), in run and step order, up to `limit`
    taken evenly across trajectories (first steps of every episode before the later ones)."""
    from rollwright.store import RunStore

    per_traj: list[list[HeldOutStep]] = []
    for run in runs:
        for traj in RunStore(run).iter_records("trajectories"):
            done: list[str] = []
            mine = []
            for s in traj.steps:
                if not s.action:
                    continue
                mine.append(HeldOutStep(traj.traj_id, s.t, student_user_text(traj.task.intent, done, s.url, s.axtree),
                                        s.action, s.axtree))
                done.append(s.action)
            per_traj.append(mine)
    out: list[HeldOutStep] = []
    depth = 0
    while any(len(m) > depth for m in per_traj) and (limit is None or len(out) < limit):
        out += [m[depth] for m in per_traj if len(m) > depth]
        depth += 1
    return out[:limit] if limit else out


def operation(action: str) -> tuple[str, str]:
    """(verb, value) of an action, the value folded: what Mind2Web's operation match compares."""
    try:
        a = parse_action(action)
    except ActionParseError:
        return ("", "")
    text = str(a)
    verb = text.split(" ", 1)[0].split("[", 1)[0]
    value = ""
    if verb == "type":
        parts = text.split("] [")
        value = parts[1].rstrip("]") if len(parts) > 1 else ""
    elif verb in ("goto", "stop", "tab_focus"):
        value = text[len(verb):].strip().strip("[]")
    return verb, " ".join(value.lower().split())


@dataclass
class StepScores:
    n: int = 0
    parsed: int = 0
    element: int = 0
    op: int = 0
    step_sr: int = 0
    element_steps: int = 0  # steps whose teacher action names an element of the page
    element_shown: int = 0  # of those, the ones whose element survived the prompt's cut (the ceiling)

    def figures(self) -> dict[str, Any]:
        def rate(k: int) -> float | None:
            return round(k / self.n, 4) if self.n else None

        return {"n": self.n, "parsed": rate(self.parsed), "element": rate(self.element), "op": rate(self.op),
                "step_sr": rate(self.step_sr),
                "element_recall": round(self.element_shown / self.element_steps, 4) if self.element_steps else None}


def judge_step(gold: str, reply: str) -> tuple[bool, bool, bool]:
    """(parsed, element right, operation right) of one reply against the teacher's action."""
    try:
        pred = parse_reply(reply).action_text
    except ParseError:
        return False, False, False
    return True, acted_id(pred) == acted_id(gold), operation(pred) == operation(gold)


def score_steps(model: Any, tokenizer: Any, steps: list[HeldOutStep], *, prompt_tokens: int,
                max_new_tokens: int) -> StepScores:
    import torch

    fit = PromptFit.for_tokenizer(tokenizer, prompt_tokens)
    scores = StepScores()
    model.eval()
    for st in steps:
        prompt = fit.fit(st.prompt)
        ids = tokenizer(render_prompt(tokenizer, prompt), add_special_tokens=False, return_tensors="pt")["input_ids"]
        with torch.no_grad():
            out = model.generate(input_ids=ids, attention_mask=torch.ones_like(ids), max_new_tokens=max_new_tokens,
                                 do_sample=False, pad_token_id=tokenizer.pad_token_id or tokenizer.eos_token_id)
        reply = tokenizer.decode(out[0, ids.shape[1]:], skip_special_tokens=True)
        parsed, element, op = judge_step(st.action, reply)
        el = acted_id(st.action)
        scores.n += 1
        scores.parsed += parsed
        scores.element += element
        scores.op += op
        scores.step_sr += element and op
        if el is not None and shows(TREE_HEADER + st.tree, el):
            scores.element_steps += 1
            scores.element_shown += shows(prompt, el)
    return scores


def load_for_scoring(base: str, adapter: str | None = None, state: str | None = None, train_cfg: Any = None) -> Any:
    """The base, the base with an adapter folder, or the base with a checkpoint's LoRA state (a curve point)."""
    if adapter:
        from train.adapters import load_student

        return load_student(base, adapter)
    if state:
        import torch

        from train.model import build_model, load_trainable_state

        model = build_model(train_cfg)
        load_trainable_state(model, torch.load(state, map_location="cpu", weights_only=False)["model"])
        return model.eval()
    from train.model import load_base

    return load_base(base).eval()
