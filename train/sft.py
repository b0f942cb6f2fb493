"""Example rows to token sequences: the exact text the student is served, loss on the target only.

How an Example maps to chat messages (the student policy must build the same):

    system    = policies.student_prompt.STUDENT_SYSTEM
    user      = example.prompt      (student_user_text(task, previous_actions, url, tree, budget))
    assistant = example.target      (student_target(reasoning, action))

i.e. `student_messages(...)` at inference gives the same first two messages the
Example was trained with, and the server's chat template renders them with the
generation prompt, which is `render_prompt` here. Bases with no chat template
get a plain layout (`PLAIN_LAYOUT`): the system text, a blank line, the user
text, a blank line, then the target and the EOS token; serve those with the
completions API and `render_prompt`'s text.

Labels are -100 on the prompt and padding, the target tokens (and the EOS the
template puts after them) elsewhere. Prompt and completion are tokenized
separately, as a server tokenizes the rendered prompt and then generates, so
training and serving see the same token boundary.

Too long: the Example's prompt already holds a tree cut by `fit_tree` with the
policy's budget. If prompt + target still exceed `max_len`, the tree part is
re-fit with `fit_tree` (the same cut: interactive lines kept first, a marker
where lines went); the target is never cut. If even an empty tree cannot make
room, `ExampleTooLong` is raised and the pipeline drops and counts the row.
To make serving see exactly the trained text, give the policy a tree budget
that leaves room for `max_len` (then no re-fit happens).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from policies.budget import fit_tree, tokenizer_counter
from policies.student_prompt import PLAIN_LAYOUT, STUDENT_SYSTEM, TREE_HEADER, PromptFit, chat_messages, render_prompt
from policies.student_prompt import apply_template as _apply
from train.errors import ExampleTooLong

IGNORE = -100
__all__ = ["IGNORE", "PLAIN_LAYOUT", "STUDENT_SYSTEM", "TREE_HEADER", "Encoded", "chat_messages", "encode_example",
           "encode_texts", "pad_batch", "render_prompt"]


@dataclass(frozen=True)
class Encoded:
    input_ids: list[int]
    labels: list[int]
    refit: bool = False  # the tree part was cut again to fit max_len


def _completion(tokenizer: Any, prompt: str, target: str, prompt_text: str) -> str:
    eos = tokenizer.eos_token or ""
    if getattr(tokenizer, "chat_template", None):
        full = _apply(tokenizer, chat_messages(prompt, target), gen=False)
        if full.startswith(prompt_text):
            done = full[len(prompt_text):]
            return done if eos in done else done + eos
    return target + eos


def _ids(tokenizer: Any, text: str) -> list[int]:
    return list(tokenizer(text, add_special_tokens=False)["input_ids"])


def encode_texts(tokenizer: Any, prompt: str, target: str, max_len: int, reply_tokens: int | None = None) -> Encoded:
    """Encode one (prompt, target) pair; see the module docstring for the rules.

    With `reply_tokens` the prompt is fit to `max_len - reply_tokens` by `PromptFit`, exactly as the served
    student fits it, and a target longer than `reply_tokens` is dropped (ExampleTooLong), never cut."""
    if reply_tokens is not None:
        return _encode_fitted(tokenizer, prompt, target, max_len, reply_tokens)
    prompt_text = render_prompt(tokenizer, prompt)
    target_ids = _ids(tokenizer, _completion(tokenizer, prompt, target, prompt_text))
    prompt_ids = _ids(tokenizer, prompt_text)
    refit = False
    cut = prompt.find(TREE_HEADER)
    for _ in range(6):
        over = len(prompt_ids) + len(target_ids) - max_len
        if over <= 0:
            return Encoded(prompt_ids + target_ids, [IGNORE] * len(prompt_ids) + target_ids, refit)
        if cut < 0:
            break
        head, tree = prompt[: cut + len(TREE_HEADER)], prompt[cut + len(TREE_HEADER):]
        count = tokenizer_counter(tokenizer)
        budget = count(tree) - over - 8 * (2 ** _)  # a little slack: line joins tokenize differently
        if budget <= 0:
            if not tree:
                break
            tree = ""
        else:
            tree = fit_tree(tree, budget, count)
        prompt = head + tree
        prompt_text = render_prompt(tokenizer, prompt)
        prompt_ids = _ids(tokenizer, prompt_text)
        refit = True
    raise ExampleTooLong(f"prompt {len(prompt_ids)} + target {len(target_ids)} tokens exceed max_len {max_len}")


def _encode_fitted(tokenizer: Any, prompt: str, target: str, max_len: int, reply_tokens: int) -> Encoded:
    fitted = PromptFit.for_tokenizer(tokenizer, max_len - reply_tokens).fit(prompt)
    prompt_text = render_prompt(tokenizer, fitted)
    target_ids = _ids(tokenizer, _completion(tokenizer, fitted, target, prompt_text))
    prompt_ids = _ids(tokenizer, prompt_text)
    if len(target_ids) > reply_tokens:
        raise ExampleTooLong(f"target {len(target_ids)} tokens exceed the reply budget of {reply_tokens}")
    if len(prompt_ids) > max_len - reply_tokens:
        raise ExampleTooLong(f"prompt {len(prompt_ids)} tokens exceed {max_len - reply_tokens} even with no tree")
    return Encoded(prompt_ids + target_ids, [IGNORE] * len(prompt_ids) + target_ids, fitted != prompt)


def encode_example(tokenizer: Any, example: Any, max_len: int) -> Encoded:
    """Encode a rollwright.schema.Example (or any object / dict with `prompt` and `target`)."""
    get = example.get if isinstance(example, dict) else lambda k: getattr(example, k)
    return encode_texts(tokenizer, get("prompt"), get("target"), max_len)


def pad_batch(rows_ids: list[list[int]], rows_labels: list[list[int]], pad_id: int) -> dict[str, Any]:
    """Right-pad a micro-batch to its longest row: input_ids, attention_mask, labels as torch tensors."""
    import torch

    n = max(len(r) for r in rows_ids)
    ids = torch.full((len(rows_ids), n), pad_id, dtype=torch.long)
    labels = torch.full((len(rows_ids), n), IGNORE, dtype=torch.long)
    mask = torch.zeros((len(rows_ids), n), dtype=torch.long)
    for i, (r, lab) in enumerate(zip(rows_ids, rows_labels)):
        ids[i, : len(r)] = torch.as_tensor(r, dtype=torch.long)
        labels[i, : len(lab)] = torch.as_tensor(lab, dtype=torch.long)
        mask[i, : len(r)] = 1
    return {"input_ids": ids, "attention_mask": mask, "labels": labels}
