"""The training job's settings and result, as pydantic models that cross into Ray workers as dicts.

Defaults follow METHOD.md's distillation figures: LoRA on q_proj and v_proj,
learning rate 1e-4, cosine schedule, global batch 16. The global batch is
reached by gradient accumulation, so it does not change with the worker count:
each optimizer step sees `global_batch` examples however many workers share it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, Field, model_validator

from train.errors import ConfigError


class TrainConfig(BaseModel):
    run: str = Field(description="run folder (local path or pyarrow URI) holding RUN/examples/")
    base_model: str = Field(description="a Hugging Face causal LM directory, or a fetched model's name (no hub downloads)")
    out: str = Field(description="where the adapter (or the full model) is written")
    dataset: Literal["partial", "success", "all"] = Field(
        default="partial", description="train on the rows whose Example `dataset` column equals this")
    workers: int = Field(default=1, ge=1, description="Ray Train workers")
    gpus_per_worker: float = Field(default=0.0, ge=0, description="0 trains on CPU with gloo")
    cpus_per_worker: int = Field(default=1, ge=1, description="CPUs (and torch threads) per worker")
    epochs: int = Field(default=1, ge=1)
    max_steps: int | None = Field(default=None, ge=1, description="stop after this many optimizer steps")
    lr: float = Field(default=1e-4, gt=0, description="peak learning rate")
    warmup_ratio: float = Field(default=0.03, ge=0, le=1, description="share of steps spent warming up")
    weight_decay: float = Field(default=0.0, ge=0)
    max_grad_norm: float | None = Field(default=1.0, description="gradient clipping; None turns it off")
    global_batch: int = Field(default=16, ge=1, description="examples per optimizer step, all workers together")
    micro_batch: int = Field(default=4, ge=1, description="examples per forward pass on one worker")
    max_len: int = Field(default=4096, ge=16, description="tokens per sequence; the tree part is re-fit to fit")
    reply_tokens: int | None = Field(
        default=128, ge=8, description="room kept for the target: prompts are cut to max_len - reply_tokens exactly "
        "as the served student cuts them, and a longer target is dropped, never cut; None: the older fit, which "
        "cuts each prompt just enough for its own target")
    full_finetune: bool = Field(default=False, description="train every weight instead of a LoRA adapter")
    lora_r: int = Field(default=16, ge=1)
    lora_alpha: int = Field(default=32, ge=1)
    lora_dropout: float = Field(default=0.05, ge=0, lt=1)
    lora_modules: list[str] = Field(default_factory=lambda: ["q_proj", "v_proj"])
    strategy: Literal["ddp", "fsdp"] = Field(default="ddp", description="fsdp shards a large base over GPUs")
    bf16: bool | None = Field(default=None, description="None: on when training on GPUs")
    gradient_checkpointing: bool | None = Field(default=None, description="None: on when training on GPUs")
    checkpoint_every: int = Field(default=50, ge=1, description="optimizer steps between Ray Train checkpoints")
    keep_checkpoints: int = Field(default=2, ge=1)
    resume: bool = Field(default=False, description="continue from the latest checkpoint of a previous run to `out`")
    max_failures: int = Field(default=1, ge=0, description="worker-group restarts (from the last checkpoint)")
    merge: bool = Field(default=False, description="also write OUT/merged: base with the adapter folded in")
    seed: int = 0
    shuffle: bool = Field(default=True, description="a new global shuffle of the examples every epoch")
    crash_at_step: int | None = Field(
        default=None, description="fault injection for tests: rank 0 exits after this step on the first attempt")
    crash_marker: str | None = Field(default=None, description="file that records the injected crash happened")

    @model_validator(mode="after")
    def _batches_divide(self) -> TrainConfig:
        from rollwright.models import ModelError, resolve_model

        try:
            self.base_model = resolve_model(self.base_model)  # smollm2-135m -> its cached folder
        except ModelError as e:
            raise ConfigError(str(e)) from None
        if "://" in self.out:  # the run may live on object storage; the adapter and checkpoints are files here
            raise ConfigError(f"--out {self.out}: the adapter is written to a local folder (copy it to object "
                              "storage afterwards); the run folder itself may be s3://")
        if self.reply_tokens is not None and self.reply_tokens >= self.max_len:
            raise ConfigError(f"reply tokens {self.reply_tokens} leave no room for a prompt in max_len {self.max_len}")
        if self.global_batch % self.workers:
            raise ConfigError(f"global batch {self.global_batch} is not divisible by {self.workers} workers")
        per_worker = self.global_batch // self.workers
        self.micro_batch = min(self.micro_batch, per_worker)
        if per_worker % self.micro_batch:
            raise ConfigError(f"per-worker batch {per_worker} is not divisible by micro batch {self.micro_batch}")
        if not self.full_finetune and not self.lora_modules:
            raise ConfigError("LoRA needs at least one target module (--lora-modules)")
        return self

    @property
    def accum_steps(self) -> int:
        """Micro-batches each worker accumulates per optimizer step."""
        return self.global_batch // (self.workers * self.micro_batch)

    @property
    def on_gpu(self) -> bool:
        return self.gpus_per_worker > 0

    @property
    def use_bf16(self) -> bool:
        return self.on_gpu if self.bf16 is None else self.bf16

    @property
    def use_grad_ckpt(self) -> bool:
        return self.on_gpu if self.gradient_checkpointing is None else self.gradient_checkpointing

    @property
    def storage_path(self) -> str:
        """Ray Train storage (checkpoints) beside the output, so `--resume` finds them."""
        return str(Path(self.out).resolve().parent / f".{Path(self.out).name}.ray-train")


class TrainResult(BaseModel):
    adapter_path: str = Field(description="OUT: a PEFT adapter folder, or a full model with --full-finetune")
    merged_path: str | None = Field(default=None, description="OUT/merged when --merge")
    steps: int
    examples: int = Field(description="rows of the chosen data set in the run")
    dropped_too_long: int = 0
    resumed_from_step: int = Field(default=0, description="step of the checkpoint training restarted from")
    final_loss: float | None = None
    tokens_per_s: float | None = Field(default=None, description="mean over steps, all workers together")
    wall_s: float = 0.0
    metrics: list[dict[str, Any]] = Field(default_factory=list, description="one row per optimizer step")
