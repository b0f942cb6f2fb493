"""`rollwright train`: the distillation job (`rollwright eval` is the pipeline's: actors/eval_cli.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

DATASETS = ("partial", "success", "all")


def _fail(msg: str) -> None:
    typer.echo(f"rollwright train: {msg}", err=True)
    raise typer.Exit(code=2)


def register(app: typer.Typer) -> None:
    @app.command("train")
    def train(
        run: str = typer.Argument(..., help="run folder holding RUN/examples/ (from `rollwright curate`)"),
        base_model: str = typer.Option(..., "--base-model",
                                       help="local Hugging Face model directory, or a fetched model name (smollm2-135m)"),
        out: Path = typer.Option(..., "--out", help="adapter folder to write"),
        workers: int = typer.Option(1, "--workers", help="Ray Train workers"),
        gpus_per_worker: float = typer.Option(0.0, "--gpus-per-worker", help="0 trains on CPU"),
        cpus_per_worker: int = typer.Option(1, "--cpus-per-worker"),
        dataset: str = typer.Option("partial", "--dataset", help="partial | success | all"),
        full_finetune: bool = typer.Option(False, "--full-finetune", help="train all weights, not LoRA"),
        epochs: int = typer.Option(1, "--epochs"),
        max_steps: Optional[int] = typer.Option(None, "--max-steps", help="stop after this many steps"),
        lr: float = typer.Option(1e-4, "--lr"),
        global_batch: int = typer.Option(16, "--global-batch", help="examples per optimizer step"),
        micro_batch: int = typer.Option(4, "--micro-batch", help="examples per forward pass per worker"),
        max_len: int = typer.Option(4096, "--max-len", help="tokens per sequence"),
        reply_tokens: int = typer.Option(128, "--reply-tokens", help="room for the target; prompts are cut to "
                                         "max-len minus this, as the served student cuts them"),
        lora_r: int = typer.Option(16, "--lora-r"),
        lora_alpha: int = typer.Option(32, "--lora-alpha"),
        lora_dropout: float = typer.Option(0.05, "--lora-dropout"),
        lora_modules: list[str] = typer.Option(["q_proj,v_proj"], "--lora-modules", help="module names, "
                                               "comma-separated or repeated"),
        strategy: str = typer.Option("ddp", "--strategy", help="ddp | fsdp"),
        checkpoint_every: int = typer.Option(50, "--checkpoint-every", help="steps between checkpoints"),
        resume: bool = typer.Option(False, "--resume", help="continue from the last checkpoint of a run to --out"),
        merge: bool = typer.Option(False, "--merge", help="also write OUT/merged (for transformers serve)"),
        seed: int = typer.Option(0, "--seed"),
    ) -> None:
        """Fine-tune a student on a run's curated examples with Ray Train (LoRA on q_proj, v_proj by default).

        Example: rollwright train runs/r1 --base-model models/mistral-small --out runs/r1/adapter --workers 2
        """
        if dataset not in DATASETS:
            _fail(f"--dataset must be one of {', '.join(DATASETS)}, not {dataset!r}")
        if strategy not in ("ddp", "fsdp"):
            _fail(f"--strategy must be ddp or fsdp, not {strategy!r}")
        from pydantic import ValidationError

        from rollwright.cli_lists import split_list
        from train.config import TrainConfig
        from train.errors import TrainError
        from train.job import run_training

        try:
            cfg = TrainConfig(
                run=run, base_model=base_model, out=str(out), workers=workers, gpus_per_worker=gpus_per_worker,
                cpus_per_worker=cpus_per_worker, dataset=dataset, full_finetune=full_finetune, epochs=epochs,
                max_steps=max_steps, lr=lr, global_batch=global_batch, micro_batch=micro_batch, max_len=max_len,
                reply_tokens=reply_tokens,
                lora_r=lora_r, lora_alpha=lora_alpha, lora_dropout=lora_dropout,
                lora_modules=split_list(lora_modules), strategy=strategy,
                checkpoint_every=checkpoint_every, resume=resume, merge=merge, seed=seed,
            )
            if not Path(run).exists() and "://" not in run:
                _fail(f"run folder not found: {run}")
            res = run_training(cfg)
        except ValidationError as e:
            err = e.errors()[0]
            _fail(f"bad option {'.'.join(map(str, err['loc'])) or ''}: {err['msg']}")
        except TrainError as e:
            _fail(str(e))
        first = next((r["loss"] for r in res.metrics if "loss" in r), None)
        typer.echo(f"trained {res.steps} steps on {res.examples} '{dataset}' examples in {res.wall_s:.0f}s"
                   + (f" (dropped {res.dropped_too_long} too long)" if res.dropped_too_long else ""))
        if first is not None and res.final_loss is not None:
            typer.echo(f"loss {first:.4f} -> {res.final_loss:.4f}; {res.tokens_per_s or 0:.0f} tokens/s")
        if res.resumed_from_step:
            typer.echo(f"resumed from step {res.resumed_from_step}")
        typer.echo(f"adapter: {res.adapter_path}" + (f"\nmerged model: {res.merged_path}" if res.merged_path else ""))
