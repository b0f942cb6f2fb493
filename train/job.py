"""The distillation job on Ray Train: `run_training(TrainConfig) -> TrainResult`.

The driver checks its inputs (base model, examples), plans the step count,
builds the streaming dataset (train.data), starts a `TorchTrainer` (Ray Train
V2; gloo on CPU, NCCL on GPU) running `train.loop.train_loop` on each worker,
and when it finishes copies the final checkpoint's adapter to OUT with
OUT/metrics.jsonl (one row per step: loss, lr, tokens/s...) and writes the
figures to RUN/summary.json under "train".

Checkpoints live beside OUT in `.OUT.ray-train/` (the Ray Train storage path).
A fresh run clears it; `resume=True` keeps it, and Ray Train V2 restarts from
the latest checkpoint it finds there. Within one run, a dead worker costs a
restart of the group from the latest checkpoint (`max_failures` times).
"""

from __future__ import annotations

import json
import math
import shutil
import time
from pathlib import Path
from typing import Any

from rollwright.store import RunStore
from train.adapters import SERVING
from train.config import TrainConfig, TrainResult
from train.data import build_dataset, count_examples, target_tokens
from train.errors import ConfigError, NoExamples, TrainError
from train.model import check_base_model

RUN_NAME = "train"


def plan_steps(cfg: TrainConfig, examples: int) -> int:
    """Optimizer steps the run will take (for the cosine schedule): equal split, last group partial."""
    per_worker = examples // cfg.workers
    micro = math.ceil(per_worker / cfg.micro_batch)
    steps = math.ceil(micro / cfg.accum_steps) * cfg.epochs
    return max(1, min(steps, cfg.max_steps or steps))


def _ensure_ray() -> None:
    import ray

    if not ray.is_initialized():  # a Ray of its own spills where $ROLLWRIGHT_RAY_SPILL says (rollwright.spill)
        from rollwright.config import settings
        from rollwright.ray_env import one_machine_env
        from rollwright.spill import spill_kwargs

        one_machine_env()
        ray.init(include_dashboard=False, log_to_driver=False, **spill_kwargs(settings()["ray_spill"]))


def _trainer(cfg: TrainConfig, total_steps: int, dataset: Any) -> Any:
    from ray.train import CheckpointConfig, FailureConfig, RunConfig, ScalingConfig
    from ray.train.torch import TorchTrainer

    from train.loop import train_loop

    resources = {"CPU": cfg.cpus_per_worker}
    if cfg.on_gpu:
        resources["GPU"] = cfg.gpus_per_worker
    return TorchTrainer(
        train_loop,
        train_loop_config={"cfg": cfg.model_dump(), "total_steps": total_steps},
        scaling_config=ScalingConfig(num_workers=cfg.workers, use_gpu=cfg.on_gpu, resources_per_worker=resources),
        run_config=RunConfig(
            name=RUN_NAME, storage_path=cfg.storage_path,
            failure_config=FailureConfig(max_failures=cfg.max_failures),
            checkpoint_config=CheckpointConfig(num_to_keep=cfg.keep_checkpoints),
        ),
        datasets={"train": dataset},
    )


def _export(checkpoint: Any, out: Path) -> list[dict[str, Any]]:
    """Copy the final checkpoint's adapter (or full model) to OUT; return its metrics rows."""
    with checkpoint.as_directory() as d:
        src = Path(d) / "adapter"
        if not src.is_dir():
            raise TrainError("the final checkpoint holds no adapter; training did not finish")
        tmp = out.with_name(out.name + ".tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        shutil.copytree(src, tmp)
        shutil.copy(Path(d) / "metrics.jsonl", tmp / "metrics.jsonl")
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
    return [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines() if line.strip()]


def write_serving(out: Path, cfg: TrainConfig) -> dict[str, Any]:
    """OUT/rollwright-student.json: how to serve what was trained, so eval builds the prompts training saw.

    prompt_tokens is the cut every training prompt got; max_new_tokens comes from the longest target the
    job kept (targets are ~50 tokens, so a reply needs no 512), plus a little slack."""
    lengths = sorted(target_tokens(cfg.run, cfg.dataset, cfg.base_model))
    kept = [n for n in lengths if cfg.reply_tokens is None or n <= cfg.reply_tokens] or [cfg.reply_tokens or 128]
    info = {"base_model": cfg.base_model, "max_len": cfg.max_len, "reply_tokens": cfg.reply_tokens,
            "prompt_tokens": cfg.max_len - cfg.reply_tokens if cfg.reply_tokens is not None else None,
            "max_new_tokens": max(kept) + 8, "target_tokens_median": kept[len(kept) // 2],
            "target_tokens_max": max(kept), "dataset": cfg.dataset}
    (out / SERVING).write_text(json.dumps(info, indent=2))
    return info


def _last_line(err: BaseException) -> str:
    lines = [ln.strip() for ln in str(err).splitlines() if ln.strip()]
    return lines[-1] if lines else type(err).__name__


def _fit(trainer: Any) -> Any:
    """trainer.fit(), with Ray Train's failure (after its retries) as one TrainError line: the root cause."""
    from ray.train import TrainingFailedError

    try:
        result = trainer.fit()
    except TrainingFailedError as e:
        raise TrainError(f"training failed: {_last_line(e)}") from e
    if result.error is not None:
        raise TrainError(f"training failed: {_last_line(result.error)}")
    return result


def run_training(cfg: TrainConfig) -> TrainResult:
    """Train on RUN/examples and write the adapter to cfg.out; see the module docstring."""
    started = time.perf_counter()
    check_base_model(cfg.base_model)
    examples = count_examples(cfg.run, cfg.dataset)
    if examples == 0:
        raise NoExamples(f"no '{cfg.dataset}' examples in {cfg.run} (choose --dataset, or run `rollwright curate`)")
    if examples < cfg.workers:
        raise ConfigError(f"{examples} examples cannot feed {cfg.workers} workers")
    if cfg.strategy == "fsdp" and not cfg.on_gpu:
        raise ConfigError("--strategy fsdp needs GPUs (--gpus-per-worker > 0); use ddp on CPU")
    storage = Path(cfg.storage_path)
    if cfg.resume and not (storage / RUN_NAME).exists():
        raise ConfigError(f"nothing to resume: no checkpoints at {storage}")
    if not cfg.resume:
        shutil.rmtree(storage, ignore_errors=True)
    total = plan_steps(cfg, examples)
    _ensure_ray()
    dataset = build_dataset(cfg.run, cfg.base_model, cfg.dataset, cfg.max_len, cfg.seed, cfg.shuffle,
                            cfg.reply_tokens)
    result = _fit(_trainer(cfg, total, dataset))
    out = Path(cfg.out).resolve()
    rows = _export(result.checkpoint, out)
    write_serving(out, cfg)
    merged = None
    if cfg.merge and not cfg.full_finetune:
        from train.adapters import merge_adapter

        merged = str(merge_adapter(cfg.base_model, str(out), str(out / "merged")))
    steps = [r for r in rows if "loss" in r]
    starts = [r for r in rows if r.get("event") == "start"]
    rates = [r["tokens_per_s"] for r in steps[1:]] or [r["tokens_per_s"] for r in steps]
    res = TrainResult(
        adapter_path=str(out), merged_path=merged, steps=steps[-1]["step"] if steps else 0, examples=examples,
        dropped_too_long=sum(r["dropped"] for r in steps if r["epoch"] == 0),
        resumed_from_step=starts[-1]["step"] if starts else 0,
        final_loss=steps[-1]["loss"] if steps else None,
        tokens_per_s=sum(rates) / len(rates) if rates else None,
        wall_s=time.perf_counter() - started, metrics=rows,
    )
    RunStore(cfg.run).update_summary("train", {
        **res.model_dump(exclude={"metrics"}), "dataset": cfg.dataset, "base_model": cfg.base_model,
        "workers": cfg.workers, "full_finetune": cfg.full_finetune, "lora_r": cfg.lora_r,
        "lora_modules": cfg.lora_modules, "epochs": cfg.epochs, "global_batch": cfg.global_batch, "lr": cfg.lr,
        "first_loss": steps[0]["loss"] if steps else None,
    })
    return res
