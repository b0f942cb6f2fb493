"""Training benchmark: tokens/s of the Ray Train job against a plain single-process PEFT loop on the
same data and model, and the speed-up from 1 to 2 Ray Train workers, measured side by side in one run.

    .venv/bin/python -m bench.train [--examples 48] [--full] [--hidden 256] [--layers 4] [--no-write]

Quick size (`make bench`): 48 examples (3 steps of 16, 2 of them timed); `--full`: 128 (8 steps).

The model is a small random Mistral (train/tiny_model.py, wider than the test one so a step
is real work). Every path uses one torch thread per worker (the Ray worker's `cpus_per_worker=1`),
LoRA on q_proj/v_proj, micro-batch 4, global batch 16, one epoch. Throughput is steady state: all
tokens (padding excluded) over the wall time of steps 2..N, each step timed from the end of the
previous one, so data waits and Ray's per-step report count; start-up (Ray workers, model load, the
first batch) is reported apart. The plain loop runs before and after the Ray runs and is averaged,
since the 2-core machine is shared. Writes the `## train` section of bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import pathlib
import random
import shutil
import statistics
import sys
import tempfile
import time

from bench._entry import bench_main
from bench._machine import target

NOTE = ("- reading: Ray Data tokenizes in its own processes while the worker trains (the plain loop tokenizes "
        "inline); 1 -> 2 workers can gain at most what the machine's cores have spare (see the load above), and "
        "start-up (worker processes importing torch/transformers/peft) dominates wall time at this size.")
ACTIONS = ["click [12]", "type [7] [Paris]", "click [31]", "hover [5]", "go_back", "stop [done]"]


def make_examples(n: int, tree_lines: int = 40) -> list:
    from policies.student_prompt import student_target, student_user_text
    from rollwright.schema import Example

    rng = random.Random(0)
    out = []
    for i in range(n):
        k = i % len(ACTIONS)
        tree = "\n".join(f"[{j + i}] [{rng.choice(['button', 'link', 'StaticText'])}] [Hotel option {j} on page {i}]"
                         for j in range(rng.randint(tree_lines // 2, tree_lines)))
        prompt = student_user_text(f"Find a hotel in Paris for {i % 4 + 1} guests", ACTIONS[:k],
                                   f"http://127.0.0.1:8000/hotels/search?page={i}", tree)
        answer = student_target(f"Step {i}: the results show what the task needs, so I act.", ACTIONS[(k + i) % 6])
        out.append(Example(example_id=f"b{i}", traj_id=f"t{i}", task="t", prefix_len=k + 1, t=k, prompt=prompt,
                           target=answer))
    return out


def plain_loop(cfg, examples: list) -> dict:
    """The baseline: one process, no Ray; same encoding, model, optimizer, schedule and batch shape."""
    import torch
    from transformers import get_cosine_schedule_with_warmup

    from train.data import load_tokenizer
    from train.model import build_model
    from train.sft import encode_example, pad_batch

    torch.set_num_threads(cfg.cpus_per_worker)
    t_start = time.perf_counter()
    tok = load_tokenizer(cfg.base_model)
    model = build_model(cfg)
    params = [p for p in model.parameters() if p.requires_grad]
    steps = len(examples) // cfg.global_batch
    opt = torch.optim.AdamW(params, lr=cfg.lr)
    sched = get_cosine_schedule_with_warmup(opt, int(cfg.warmup_ratio * steps), steps)
    order = list(range(len(examples)))
    random.Random(cfg.seed).shuffle(order)
    loss_fn = torch.nn.CrossEntropyLoss(ignore_index=-100, reduction="sum")
    rates, t_last, startup = [], time.perf_counter(), None
    for s in range(steps):
        idx = order[s * cfg.global_batch:(s + 1) * cfg.global_batch]
        encs = [encode_example(tok, examples[i], cfg.max_len) for i in idx]
        micro = [pad_batch([e.input_ids for e in encs[j:j + cfg.micro_batch]],
                           [e.labels for e in encs[j:j + cfg.micro_batch]], tok.pad_token_id)
                 for j in range(0, len(encs), cfg.micro_batch)]
        n_target = sum((m["labels"][:, 1:] != -100).sum().item() for m in micro)
        model.train()
        for m in micro:
            logits = model(input_ids=m["input_ids"], attention_mask=m["attention_mask"]).logits
            loss = loss_fn(logits[:, :-1].float().reshape(-1, logits.size(-1)), m["labels"][:, 1:].reshape(-1))
            (loss / n_target).backward()
        torch.nn.utils.clip_grad_norm_(params, 1.0)
        opt.step()
        sched.step()
        opt.zero_grad(set_to_none=True)
        now = time.perf_counter()
        tokens = sum(m["attention_mask"].sum().item() for m in micro)
        if s == 0:
            startup = now - t_start
        else:
            rates.append((tokens, now - t_last))
        t_last = now
    return {"tokens_per_s": sum(t for t, _ in rates) / sum(d for _, d in rates), "startup_s": startup,
            "wall_s": time.perf_counter() - t_start}


def ray_job(cfg) -> dict:
    from train.job import run_training

    t0 = time.perf_counter()
    res = run_training(cfg)
    steps = [r for r in res.metrics if "loss" in r]
    rest = steps[1:]
    return {"tokens_per_s": sum(r["tokens"] for r in rest) / sum(r["step_s"] for r in rest),
            "startup_s": time.perf_counter() - t0 - sum(r["step_s"] for r in rest), "wall_s": res.wall_s,
            "steps": len(steps), "step_tokens_per_s": statistics.median(r["tokens_per_s"] for r in rest)}


def run(n_examples: int, hidden: int, layers: int) -> str:
    import os

    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    import ray
    import ray.data

    from rollwright.store import RunStore
    from train.config import TrainConfig
    from train.tiny_model import build_tiny_model

    model = build_tiny_model(pathlib.Path(tempfile.gettempdir()) / f"rollwright-bench-model-{hidden}x{layers}",
                             hidden=hidden, layers=layers, heads=8, kv_heads=4)
    work = pathlib.Path(tempfile.mkdtemp(prefix="rw-bench-train-"))
    examples = make_examples(n_examples)
    RunStore(str(work / "run")).commit("examples", examples)
    ray.init(num_cpus=3, object_store_memory=300 * 1024 * 1024, include_dashboard=False, log_to_driver=False)
    ray.data.DataContext.get_current().enable_progress_bars = False

    def cfg(workers: int, out: str) -> TrainConfig:
        return TrainConfig(run=str(work / "run"), base_model=str(model), out=str(work / out), workers=workers,
                           lora_dropout=0.0, checkpoint_every=10_000)

    plain_a = plain_loop(cfg(1, "plain"), examples)
    one = ray_job(cfg(1, "one"))
    two = ray_job(cfg(2, "two"))
    plain_b = plain_loop(cfg(1, "plain"), examples)
    ray.shutdown()
    shutil.rmtree(work, ignore_errors=True)
    plain = (plain_a["tokens_per_s"] + plain_b["tokens_per_s"]) / 2
    tokens_per_example = sum(len(e.prompt) + len(e.target) for e in examples) / len(examples) / 3.5
    lines = [
        f"- data: {n_examples} examples (~{tokens_per_example:.0f} tokens each by a chars/3.5 estimate), "
        f"1 epoch = {one['steps']} steps of 16; model: random Mistral hidden {hidden}, {layers} layers, vocab 512; "
        "LoRA q_proj/v_proj r=16; 1 torch thread per worker",
        f"- plain single-process PEFT loop: {plain:,.0f} tokens/s (runs before/after: "
        f"{plain_a['tokens_per_s']:,.0f} / {plain_b['tokens_per_s']:,.0f}; start-up {plain_a['startup_s']:.1f}s)",
        f"- Ray Train, 1 worker: {one['tokens_per_s']:,.0f} tokens/s -> ratio to plain "
        f"**{one['tokens_per_s'] / plain:.2f}** (target >= 0.85: {target(one['tokens_per_s'] / plain >= 0.85)}); start-up and first step {one['startup_s']:.1f}s, "
        f"wall {one['wall_s']:.1f}s",
        f"- Ray Train, 2 workers: {two['tokens_per_s']:,.0f} tokens/s -> speed-up 1 -> 2 workers "
        f"**{two['tokens_per_s'] / one['tokens_per_s']:.2f}x** on 2 shared cores; start-up {two['startup_s']:.1f}s, "
        f"wall {two['wall_s']:.1f}s",
        NOTE,
    ]
    return "\n".join(lines)


def _options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--examples", type=int, default=None, help="examples, 16 per step (48; --full: 128)")
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--layers", type=int, default=4)


def main(argv: list[str] | None = None) -> int:
    return bench_main("train", __doc__, argv, _options,
                      lambda a: run(a.examples or (128 if a.full else 48), a.hidden, a.layers))


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
