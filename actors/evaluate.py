"""`rollwright eval`: the benchmark with the student served by an LLMServer actor.

Why through collect: evaluation is the same pipeline (browser pools, judges,
sink) with another policy, so it inherits resume, deadlines and fault
handling. On CPU the adapter is merged into the base and served with
`transformers serve`; on GPUs vLLM serves the base with `--enable-lora`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rollwright.config import CollectConfig


def _has_gpu() -> bool:
    import ray

    return ray.cluster_resources().get("GPU", 0) > 0


def serve_spec(base_model: str, adapter: str | None, out: str, gpu: bool) -> str:
    """The teacher spec that serves the student: vllm with the LoRA, or hf on a merged copy."""
    if gpu:
        return f"vllm:{base_model}" + (f";lora=student={adapter}" if adapter else "")
    if not adapter:
        return f"hf:{base_model}"
    merged = Path(out) / "merged-model"
    if not (merged / "config.json").exists():
        from transformers.utils import logging as hf_logging

        from train.adapters import merge_adapter

        hf_logging.disable_progress_bar()
        merge_adapter(base_model, adapter, str(merged))
    return f"hf:{merged}"


def run_eval(*, tasks: str, base_model: str, adapter: str | None, out: str, judges: list[str],
             limit: int | None = None, concurrency: int = 4, max_steps: int = 30, address: str | None = None,
             resume: bool = False, progress: str = "auto", today: str | None = None,
             policy_options: dict[str, Any] | None = None) -> dict[str, Any]:
    from actors.pipeline import collect
    from actors.report import run_stats
    from actors.runtime import init_ray

    init_ray(address)
    spec = serve_spec(base_model, adapter, out, _has_gpu())
    cfg = CollectConfig(tasks=tasks, policy="student", teacher=spec, student_base=base_model, student_adapter=adapter,
                        judges=judges, limit=limit, concurrency=concurrency, per_pool=concurrency,
                        max_steps=max_steps, out=out, resume=resume, progress=progress, today=today,
                        policy_options=policy_options or {})
    summary = collect(cfg)
    stats = run_stats(out)
    return {"collect": summary, "stats": stats, "served": spec}
