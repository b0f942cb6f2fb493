"""The per-worker training function Ray Train runs: accumulate, step, report, checkpoint, resume.

One optimizer step = `accum_steps` micro-batches on each of the workers =
`global_batch` examples. The loss is the mean over every target token of the
global batch: workers all-reduce their target-token count before the backward
passes, each scales its summed loss by world / global_tokens (DDP averages
gradients over workers), so 1 and N workers take the same step on the same
examples.

A checkpoint (rank 0 writes it; every rank calls `ray.train.report`) holds the
trainable weights, optimizer, scheduler, the position (epoch, steps done in
it) and the metrics so far. After a worker dies, Ray Train restarts the group
and `ray.train.get_checkpoint()` gives the latest one: training continues from
its step, skipping the micro-batches that epoch had already used. The last
checkpoint also holds `adapter/` (save_pretrained), which the driver copies
out. Each attempt appends a {"event": "start", "step": s} row to the metrics.

A step's `step_s` runs from the end of the previous step to the end of this
one (`ended_at`, wall-clock seconds): the wait for data, the micro-batches,
the optimizer step, and the previous step's `ray.train.report` and checkpoint.
That is what a user waits for between two steps, so the tokens/s a run
reports are the job's, not only the model's.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

STATE = "state.pt"


def _unwrap(model: Any) -> Any:
    return model.module if hasattr(model, "module") else model


def _full_params(model: Any, strategy: str) -> Any:
    """FSDP keeps shards: gather whole weights (a collective, so every rank enters) before saving."""
    if strategy != "fsdp":
        return contextlib.nullcontext()
    from torch.distributed.fsdp import FullyShardedDataParallel as FSDP

    return FSDP.summon_full_params(model, writeback=False)


def _load_checkpoint(model: Any) -> dict[str, Any] | None:
    import ray.train
    import torch

    from train.model import load_trainable_state

    ckpt = ray.train.get_checkpoint()
    if ckpt is None:
        return None
    with ckpt.as_directory() as d:
        state = torch.load(Path(d) / STATE, map_location="cpu", weights_only=False)
    load_trainable_state(model, state["model"])
    return state


def _save(model: Any, tok: Any, opt: Any, sched: Any, pos: dict[str, int], history: list[dict], cfg: Any,
          final: bool) -> str:
    import torch

    from train.model import trainable_state

    d = tempfile.mkdtemp(prefix="rollwright-ckpt-")
    inner = _unwrap(model)
    torch.save({"model": trainable_state(inner), "opt": opt.state_dict(), "sched": sched.state_dict(),
                "history": history, **pos}, Path(d) / STATE)
    with open(Path(d) / "metrics.jsonl", "w", encoding="utf-8") as f:
        f.writelines(json.dumps(h) + "\n" for h in history)
    if final:
        inner.save_pretrained(Path(d) / "adapter")
        if cfg.full_finetune:
            tok.save_pretrained(Path(d) / "adapter")
    return d


def _report(metrics: dict[str, Any], ckpt_dir: str | None, step: int, name: str = "step") -> None:
    """Every rank reports; rank 0 may attach a checkpoint, whose local copy goes once it is stored."""
    import ray.train

    if ckpt_dir is None:
        ray.train.report(metrics)
        return
    ray.train.report(metrics, checkpoint=ray.train.Checkpoint.from_directory(ckpt_dir),
                     checkpoint_dir_name=f"{name}-{step:06d}", delete_local_checkpoint_after_upload=True)


class Ahead:
    """An iterator whose first item is fetched in a thread from the moment it is made.

    Why: the first batch of a run waits for the dataset's start-up (read, shuffle and tokenize tasks,
    each loading a tokenizer) and the model for its weights; fetched ahead, the two overlap instead of
    adding up (seconds on a small run, minutes where a large model loads from disk)."""

    def __init__(self, it: Any) -> None:
        import threading

        self._it, self._first, self._error = iter(it), None, None
        self._thread: Any = threading.Thread(target=self._pull, daemon=True)
        self._thread.start()

    def _pull(self) -> None:
        try:
            self._first = (next(self._it, None),)
        except BaseException as e:  # raised where the loop asks for the item, not in the thread
            self._error = e

    def __iter__(self) -> Ahead:
        return self

    def __next__(self) -> Any:
        if self._thread is None:
            return next(self._it)
        self._thread.join()
        self._thread = None
        if self._error is not None:
            raise self._error
        assert self._first is not None
        if self._first[0] is None:
            raise StopIteration
        return self._first[0]


def train_loop(config: dict[str, Any]) -> None:
    import ray.train
    import ray.train.torch
    import torch
    import torch.distributed as dist

    from train.config import TrainConfig
    from train.data import collate, load_tokenizer
    from train.model import build_model
    from train.step import Stepper

    cfg = TrainConfig.model_validate(config["cfg"])
    total_steps = int(config["total_steps"])
    ctx = ray.train.get_context()
    rank, world = ctx.get_world_rank(), ctx.get_world_size()
    torch.set_num_threads(cfg.cpus_per_worker)
    device = ray.train.torch.get_device()
    tok = load_tokenizer(cfg.base_model)
    shard = ray.train.get_dataset_shard("train")

    def epoch_batches() -> Any:
        return shard.iter_torch_batches(batch_size=cfg.micro_batch, collate_fn=collate(tok.pad_token_id),
                                        prefetch_batches=2, device="cpu")

    ahead: Ahead | None = Ahead(epoch_batches())  # the data's start-up runs while the model loads
    model = build_model(cfg)
    state = _load_checkpoint(model)
    kwargs = {"use_orig_params": True} if cfg.strategy == "fsdp" else None
    model = ray.train.torch.prepare_model(model, parallel_strategy=cfg.strategy, parallel_strategy_kwargs=kwargs)

    def all_sum(x: torch.Tensor) -> torch.Tensor:
        if world > 1:
            dist.all_reduce(x, op=dist.ReduceOp.SUM)
        return x

    stepper = Stepper(model, cfg, total_steps, world=world, device=device, all_sum=all_sum)
    opt, sched = stepper.opt, stepper.sched
    step, epoch0, skip_steps, history = 0, 0, 0, []
    if state:
        opt.load_state_dict(state["opt"])
        sched.load_state_dict(state["sched"])
        step, epoch0, skip_steps, history = state["step"], state["epoch"], state["step_in_epoch"], state["history"]
    history.append({"event": "start", "step": step, "world": world})
    accum = cfg.accum_steps
    crash_now = (cfg.crash_at_step is not None and rank == 0
                 and not (cfg.crash_marker and os.path.exists(cfg.crash_marker)))

    done = cfg.max_steps is not None and step >= cfg.max_steps
    t_last = time.perf_counter()  # one clock for the attempt: every second between steps lands in a step
    for epoch in range(epoch0, cfg.epochs):
        if done:
            break
        skip_micro = skip_steps * accum if epoch == epoch0 else 0
        in_epoch = skip_steps if epoch == epoch0 else 0
        group: list[dict[str, torch.Tensor]] = []
        it, ahead = (ahead or iter(epoch_batches())), None
        while not done:
            mb = next(it, None)
            if mb is not None and skip_micro:
                skip_micro -= 1
                continue
            if mb is not None:
                group.append(mb)
            if group and (len(group) == accum or mb is None):
                row = {"step": step + 1, "epoch": epoch, **stepper.step(group)}
                now = time.perf_counter()
                row.update(step_s=now - t_last, tokens_per_s=row["tokens"] / max(now - t_last, 1e-9),
                           ended_at=time.time())
                t_last = now  # this step's report and checkpoint count in the next step
                step, in_epoch, group = step + 1, in_epoch + 1, []
                history.append(row)
                done = cfg.max_steps is not None and step >= cfg.max_steps
                last = done or (epoch == cfg.epochs - 1 and mb is None)
                ckpt_dir = None
                if not last and step % cfg.checkpoint_every == 0:
                    with _full_params(model, cfg.strategy):
                        if rank == 0:
                            pos = {"step": step, "epoch": epoch, "step_in_epoch": in_epoch}
                            ckpt_dir = _save(model, tok, opt, sched, pos, history, cfg, final=False)
                _report(row, ckpt_dir, step)
                if crash_now and step == cfg.crash_at_step:
                    if cfg.crash_marker:
                        Path(cfg.crash_marker).write_text(str(step))
                    os._exit(1)  # fault injection (tests): the whole worker process dies here
            if mb is None:
                break
        skip_steps = 0
    pos = {"step": step, "epoch": cfg.epochs, "step_in_epoch": 0}
    with _full_params(model, cfg.strategy):
        ckpt_dir = _save(model, tok, opt, sched, pos, history, cfg, final=True) if rank == 0 else None
    _report({"step": step, "final": 1}, ckpt_dir, step, name="final")
