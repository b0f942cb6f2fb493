"""SFT encoding: served text equals trained text, loss only on the target, trees re-fit, targets never cut."""

from __future__ import annotations

import pytest

from policies.budget import TRUNCATION_MARKER
from policies.student_prompt import STUDENT_SYSTEM, student_messages, student_target, student_user_text
from tests.train.conftest import make_examples
from train.errors import ExampleTooLong
from train.sft import IGNORE, encode_example, encode_texts, pad_batch, render_prompt


def test_prompt_matches_what_the_student_policy_serves(tokenizer):
    tree = "[1] [button] [Search]\n[2] [textbox] [Where to?]"
    user = student_user_text("Find a hotel in Paris", ["click [3]"], "http://127.0.0.1:8000/", tree)
    served = tokenizer.apply_chat_template(student_messages("Find a hotel in Paris", ["click [3]"],
                                                            "http://127.0.0.1:8000/", tree),
                                           tokenize=False, add_generation_prompt=True)
    assert render_prompt(tokenizer, user) == served
    assert STUDENT_SYSTEM in served


def test_labels_mask_everything_but_the_target(tokenizer):
    ex = make_examples(1)[0]
    enc = encode_example(tokenizer, ex, max_len=4096)
    assert len(enc.input_ids) == len(enc.labels)
    n_prompt = len(tokenizer(render_prompt(tokenizer, ex.prompt), add_special_tokens=False)["input_ids"])
    assert enc.labels[:n_prompt] == [IGNORE] * n_prompt
    learned = enc.labels[n_prompt:]
    assert IGNORE not in learned and learned == enc.input_ids[n_prompt:]
    text = tokenizer.decode(learned)
    assert text.startswith(ex.target) and text.rstrip().endswith(tokenizer.eos_token)
    assert tokenizer.decode(enc.input_ids[:n_prompt]) == render_prompt(tokenizer, ex.prompt)


def test_long_tree_is_refit_and_target_kept_whole(tokenizer):
    tree = "\n".join(f"[{i}] [{'link' if i % 3 else 'StaticText'}] [Seaside Villa number {i}]" for i in range(300))
    prompt = student_user_text("Book a villa", [], "http://127.0.0.1:8000/v", tree, tree_budget_tokens=100_000)
    target = student_target("The villa list is long; I pick the first one.", "click [1]")
    full = encode_texts(tokenizer, prompt, target, max_len=100_000)
    assert not full.refit
    enc = encode_texts(tokenizer, prompt, target, max_len=600)
    assert enc.refit and len(enc.input_ids) <= 600
    assert len(enc.input_ids) > 400  # the tree was cut to fit, not emptied
    text = tokenizer.decode(enc.input_ids)
    assert TRUNCATION_MARKER.split("{n}")[0] in text
    assert tokenizer.decode([t for t in enc.labels if t != IGNORE]).startswith(target)
    assert "[1] [link] [Seaside Villa number 1]" in text  # interactive lines survive first


def test_target_too_long_raises(tokenizer):
    ex = make_examples(1)[0]
    with pytest.raises(ExampleTooLong):
        encode_texts(tokenizer, ex.prompt, "word " * 400, max_len=256)


def test_plain_layout_without_chat_template(tiny_model):
    from transformers import AutoTokenizer

    tok = AutoTokenizer.from_pretrained(str(tiny_model))
    tok.chat_template = None
    ex = make_examples(1)[0]
    enc = encode_example(tok, ex, 4096)
    text = tok.decode(enc.input_ids)
    assert text.startswith(tok.bos_token + STUDENT_SYSTEM + "\n\n" + ex.prompt)
    assert tok.decode([t for t in enc.labels if t != IGNORE]) == ex.target + tok.eos_token


def test_pad_batch_right_pads_with_ignored_labels():
    b = pad_batch([[5, 6, 7], [8]], [[IGNORE, 6, 7], [8]], pad_id=0)
    assert b["input_ids"].tolist() == [[5, 6, 7], [8, 0, 0]]
    assert b["attention_mask"].tolist() == [[1, 1, 1], [1, 0, 0]]
    assert b["labels"].tolist() == [[IGNORE, 6, 7], [8, IGNORE, IGNORE]]
