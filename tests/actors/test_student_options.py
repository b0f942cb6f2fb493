"""eval serves a trained student with the budgets its training used (OUT/rollwright-student.json)."""

from __future__ import annotations

import json

from actors.evaluate import STUDENT_STOP, student_options


def test_a_trained_adapter_brings_its_prompt_budget_reply_cap_and_stop(tmp_path):
    base = tmp_path / "base"
    base.mkdir()
    (base / "config.json").write_text(json.dumps({"max_position_embeddings": 2048}))
    adapter = tmp_path / "adapter"
    adapter.mkdir()
    (adapter / "rollwright-student.json").write_text(json.dumps({"prompt_tokens": 896, "max_new_tokens": 64}))
    opts = student_options(str(base), str(adapter), None)
    assert opts == {"tokenizer": str(base), "context_tokens": 2048, "prompt_tokens": 896, "max_tokens": 64,
                    "stop": STUDENT_STOP}
    assert student_options(str(base), str(adapter), {"max_tokens": 32})["max_tokens"] == 32  # the caller wins
    bare = student_options(str(base), None, None)  # the base zero-shot: its tokenizer and context, nothing else
    assert bare == {"tokenizer": str(base), "context_tokens": 2048}
    assert all(not s.startswith("```" + "c") for s in STUDENT_STOP)  # an opening fence is followed by the action
