"""What the job writes, and how to load, merge and serve it.

An adapter folder (OUT) holds adapter_config.json and adapter_model.safetensors
(PEFT's own format), which both `PeftModel.from_pretrained` and vLLM read:

    vllm serve BASE --enable-lora --lora-modules student=OUT --max-lora-rank R
    # then request model="student"; policies.specs.lora_serve_args builds these arguments
    # (eval serves `vllm:BASE;lora=student=OUT` through it)

`transformers serve` serves whole models only, so for it merge first:
`merge_adapter(BASE, OUT, OUT/merged)` (or `rollwright train ... --merge`)
writes a plain model directory (weights with the adapter folded in, config,
tokenizer, generation config) with no LoRA modules left.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from train.errors import AdapterError

ADAPTER_FILES = ("adapter_config.json", "adapter_model.safetensors")
SERVING = "rollwright-student.json"  # how to serve it: prompt_tokens, max_new_tokens (train.job.write_serving)


def read_serving(adapter: str | Path) -> dict[str, Any] | None:
    """The serving settings the job wrote beside an adapter; None for an adapter trained before they existed."""
    import json

    try:
        return json.loads((Path(adapter) / SERVING).read_text())
    except (OSError, ValueError):
        return None


def is_adapter(path: str | Path) -> bool:
    return all((Path(path) / f).exists() for f in ADAPTER_FILES)


def load_student(base: str, adapter: str, dtype: Any = None) -> Any:
    """Base + adapter as a PeftModel (eval mode), for in-process use and tests."""
    from peft import PeftModel

    from train.model import load_base

    if not is_adapter(adapter):
        raise AdapterError(f"{adapter} has no {' / '.join(ADAPTER_FILES)}: not a PEFT adapter folder")
    model = PeftModel.from_pretrained(load_base(base, dtype), adapter)
    return model.eval()


def merge_adapter(base: str, adapter: str, out: str) -> Path:
    """Fold the adapter into the base weights and save a plain model directory at `out`."""
    from transformers import AutoTokenizer

    model = load_student(base, adapter).merge_and_unload()
    out_p = Path(out)
    tmp = out_p.with_name(out_p.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    model.save_pretrained(tmp)
    AutoTokenizer.from_pretrained(base).save_pretrained(tmp)
    shutil.rmtree(out_p, ignore_errors=True)
    tmp.rename(out_p)
    return out_p
