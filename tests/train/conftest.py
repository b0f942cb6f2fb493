"""Shared fixtures for train tests: one tiny Mistral and small Example runs (Ray: tests/conftest.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from policies.student_prompt import student_target, student_user_text
from rollwright.schema import Example
from rollwright.store import RunStore
from train.tiny_model import default_tiny_model

ACTIONS = ["click [12]", "type [7] [Paris]", "click [31]", "hover [5]", "go_back", "stop [done]"]


def make_examples(n: int, dataset: str = "partial", tree_lines: int = 6, seed: int = 0) -> list[Example]:
    """n distinct, realistic Example rows (prompt via student_user_text, target via student_target)."""
    out = []
    for i in range(n):
        k = (i + seed) % len(ACTIONS)
        tree = "\n".join(f"[{j + i}] [button] [Option {j} of page {i}]" for j in range(tree_lines))
        prompt = student_user_text(f"Find a hotel in Paris for {i % 4 + 1} guests", ACTIONS[:k],
                                   f"http://127.0.0.1:8000/hotels/search?page={i}", tree)
        target = student_target(f"Step {i}: the page shows the form, so I act.", ACTIONS[(k + i) % len(ACTIONS)])
        out.append(Example(example_id=f"ex{seed}-{i}", traj_id=f"tr{i}", task="t", prefix_len=k + 1, t=k,
                           dataset=dataset, prompt=prompt, target=target))
    return out


def write_run(root: Path | str, examples: list[Example]) -> str:
    store = RunStore(str(root))
    store.commit("examples", examples)
    return str(root)


@pytest.fixture(scope="session")
def tiny_model() -> Path:
    return default_tiny_model()


@pytest.fixture(scope="session")
def tokenizer(tiny_model):
    from transformers import AutoTokenizer

    return AutoTokenizer.from_pretrained(str(tiny_model))


