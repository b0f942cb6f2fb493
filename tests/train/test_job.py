"""The Ray Train job on the tiny Mistral: it learns, survives a dead worker, scales without changing the step."""

from __future__ import annotations

import json

import pytest

from rollwright.store import RunStore
from tests.train.conftest import make_examples, write_run
from train.config import TrainConfig
from train.job import run_training

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("ray_session")]


@pytest.fixture(scope="module")
def overfit(tmp_path_factory, tiny_model):
    """16 distinct examples repeated 8 times (8 steps of 16), LoRA on q/v plus lm_head, merged at the end.

    Rank 0 is killed (os._exit) after step 3 on the first attempt; a checkpoint was taken at step 2.
    """
    root = tmp_path_factory.mktemp("overfit")
    rows = [e.model_copy(update={"example_id": f"{e.example_id}-{r}"}) for r in range(8) for e in make_examples(16)]
    run = write_run(root / "run", rows + make_examples(5, dataset="success", seed=7))
    cfg = TrainConfig(run=run, base_model=str(tiny_model), out=str(root / "adapter"), lr=1e-2, lora_dropout=0.0,
                      lora_modules=["q_proj", "v_proj", "lm_head"], merge=True, checkpoint_every=2,
                      crash_at_step=3, crash_marker=str(root / "crashed"), max_failures=1)
    return cfg, run_training(cfg)


def test_killed_worker_resumes_from_checkpoint(overfit):
    cfg, res = overfit
    assert open(cfg.crash_marker).read() == "3"  # the worker process really died after step 3
    starts = [r["step"] for r in res.metrics if r.get("event") == "start"]
    assert starts == [0, 2]  # the second attempt began at the step-2 checkpoint, not at step 0
    assert res.resumed_from_step == 2
    assert [r["step"] for r in res.metrics if "loss" in r] == list(range(1, 9))


def test_loss_falls_when_overfitting(overfit):
    cfg, res = overfit
    steps = [r for r in res.metrics if "loss" in r]
    assert res.steps == 8 and res.examples == 128  # only the 'partial' rows
    assert steps[-1]["loss"] < 0.75 * steps[0]["loss"]
    assert all(r["examples"] == 16 for r in steps)  # the global batch, every step


def test_metrics_written_to_adapter_and_run(overfit):
    cfg, res = overfit
    with open(f"{res.adapter_path}/metrics.jsonl") as f:
        steps = [r for r in map(json.loads, f) if "loss" in r]
    assert [r["step"] for r in steps] == list(range(1, 9))
    assert all(r["tokens_per_s"] > 0 and r["lr"] > 0 for r in steps)
    assert steps[0]["lr"] > steps[-1]["lr"]  # cosine decay
    summary = RunStore(cfg.run).summary()["train"]
    assert summary["steps"] == 8 and summary["final_loss"] == pytest.approx(steps[-1]["loss"])
    assert summary["dataset"] == "partial" and summary["resumed_from_step"] == 2


def test_a_step_is_timed_with_the_report_and_checkpoint_before_it(overfit):
    """What a user waits for: each step runs from the end of the step before, so that step's
    ray.train.report and checkpoint (every 2 steps here) count; the step times add up to the wall time."""
    cfg, res = overfit
    pairs = [(a, b) for a, b in zip(res.metrics, res.metrics[1:]) if "loss" in a and "loss" in b]
    assert len(pairs) >= 5  # 1-2 on the first attempt, 3-8 on the second
    for a, b in pairs:
        assert b["step_s"] == pytest.approx(b["ended_at"] - a["ended_at"], abs=0.002), (a["step"], b["step"])
        assert b["tokens_per_s"] == pytest.approx(b["tokens"] / b["step_s"])


def test_adapter_reloads_and_merges(overfit, tiny_model, tokenizer):
    import torch
    from transformers import AutoModelForCausalLM

    from train.adapters import is_adapter, load_student
    from train.sft import encode_example, pad_batch

    cfg, res = overfit
    assert is_adapter(res.adapter_path)
    enc = [encode_example(tokenizer, e, 4096) for e in make_examples(16)]
    b = pad_batch([e.input_ids for e in enc], [e.labels for e in enc], tokenizer.pad_token_id)
    student = load_student(str(tiny_model), res.adapter_path)
    base = AutoModelForCausalLM.from_pretrained(str(tiny_model))
    merged = AutoModelForCausalLM.from_pretrained(res.merged_path)
    assert not any("lora" in n for n, _ in merged.named_modules())
    with torch.no_grad():
        kw = {"input_ids": b["input_ids"], "attention_mask": b["attention_mask"], "labels": b["labels"]}
        s_out, b_out, m_out = student(**kw), base(**kw), merged(**kw)
    first = next(r["loss"] for r in res.metrics if "loss" in r)
    assert b_out.loss.item() == pytest.approx(first, rel=1e-4)  # LoRA starts as the identity
    assert s_out.loss.item() < res.final_loss  # the reloaded adapter is the trained one, one step past the last loss
    assert torch.allclose(s_out.logits, m_out.logits, atol=1e-4)
    assert not torch.allclose(s_out.logits, b_out.logits, atol=1e-2)


def _one_worker_step(cfg, examples):
    """The step one worker takes on `examples`, without Ray: the same Stepper and collate the job runs."""
    import pyarrow as pa

    from train.data import Tokenize, collate, load_tokenizer
    from train.model import build_model, trainable_state
    from train.step import Stepper

    table = pa.Table.from_pylist([{"prompt": e.prompt, "target": e.target} for e in examples])
    rows = Tokenize(cfg.base_model, cfg.max_len)(table).to_pylist()
    batch = collate(load_tokenizer(cfg.base_model).pad_token_id)
    group = [batch({k: [r[k] for r in rows[i:i + cfg.micro_batch]] for k in rows[0]})
             for i in range(0, len(rows), cfg.micro_batch)]
    model = build_model(cfg)
    row = Stepper(model, cfg, total_steps=1).step(group)
    return row, {k.removeprefix("base_model.model."): v for k, v in trainable_state(model).items()}


def test_two_workers_take_the_step_one_worker_takes(tmp_path, tiny_model, s3_server):
    """16 examples = one global batch: the 2-worker job (through the CLI, `rollwright train ... --workers 2`,
    end to end) gets the loss one worker computes before the step and the adapter it has after it.

    The run is in a bucket (`s3://`, the tests' S3 server): the workers stream it through Ray Data and the
    job writes its figures back there, as a cluster's training job does. One job shows both: each costs
    seconds of worker start-up on two cores."""
    from safetensors.torch import load_file
    from typer.testing import CliRunner

    from rollwright.cli import app

    examples = make_examples(16)
    run = write_run(s3_server.uri(), examples)
    cfg = TrainConfig(run=run, base_model=str(tiny_model), out=str(tmp_path / "a1"), lr=1e-2, lora_dropout=0.0)
    one, w1 = _one_worker_step(cfg, examples)
    cli = CliRunner().invoke(app, ["train", run, "--base-model", str(tiny_model), "--out", str(tmp_path / "a2"),
                                   "--workers", "2", "--lr", "1e-2", "--lora-dropout", "0"])
    assert cli.exit_code == 0, cli.output
    assert "trained 1 steps on 16 'partial' examples" in cli.output
    with open(tmp_path / "a2" / "metrics.jsonl") as f:
        two = [r for r in map(json.loads, f) if "loss" in r]
    assert [r["examples"] for r in two] == [one["examples"]] == [16]
    assert two[0]["loss"] == pytest.approx(one["loss"], rel=1e-5)
    assert two[0]["target_tokens"] == one["target_tokens"]
    w2 = {k.removeprefix("base_model.model."): v for k, v in load_file(tmp_path / "a2" /
                                                                        "adapter_model.safetensors").items()}
    w1 = {k.replace(".default.weight", ".weight"): v for k, v in w1.items()}
    assert w1.keys() == w2.keys() and len(w1) == 8  # 2 layers x (q, v) x (A, B)
    for k in w1:
        assert (w1[k] - w2[k]).abs().max().item() < 1e-5, k  # gradients averaged over workers, not summed
    assert any(k.endswith("lora_B.weight") and w1[k].abs().max() > 0 for k in w1)  # the step did move B
    assert RunStore(run).summary()["train"]["steps"] == 1  # written back to the bucket


def test_resume_continues_after_the_last_checkpoint(overfit):
    """`--resume` in a new run: a second epoch starts from the finished run's last checkpoint (step 8)."""
    cfg, first = overfit
    again = cfg.model_copy(update={"resume": True, "epochs": 2, "max_steps": 9, "crash_at_step": None,
                                   "merge": False})
    res = run_training(again)
    starts = [r["step"] for r in res.metrics if r.get("event") == "start"]
    assert starts == [0, 2, 8] and res.resumed_from_step == 8
    steps = [r for r in res.metrics if "loss" in r]
    assert [r["step"] for r in steps] == list(range(1, 10)) and steps[-1]["epoch"] == 1
    assert steps[-1]["loss"] < steps[0]["loss"]
