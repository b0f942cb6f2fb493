"""`rollwright demo`: the whole loop on one machine, in minutes.

Offline sites and a local Ray come up; the scripted teacher collects on a
slice of generated training tasks; rule and oracle judges score every step;
the curator keeps the prefixes both agree on; then a LoRA student is trained
on a tiny model built offline (train.tiny_model) and evaluated on a slice of
bookingarena-local. One summary screen at the end.

`--train-sites` / `--eval-sites` (actors.site_sets) split the sites: train on
variants (`variants:7:20`), test on the 20 hand-made sites the student never
saw (bookingarena-local, the default), or any other pair; the screen and
summary.json's `eval` section say which eval sites were seen in training.
"""

from __future__ import annotations

import datetime as dt
import time
from collections.abc import Callable
from typing import Any

import typer

from rollwright.config import CollectConfig


def _cause(e: BaseException) -> str:
    """One line naming what went wrong; an actor's error arrives wrapped by Ray, so its cause is shown."""
    cause = getattr(e, "cause", None)
    if type(e).__name__.startswith("RayTaskError") and isinstance(cause, BaseException):
        e = cause
    return f"{type(e).__name__}: {e}".splitlines()[0]


def _train_and_eval(out: str, concurrency: int, eval_tasks: int, train_sites: str = "all",
                    eval_sites: str = "bookingarena-local") -> dict[str, Any]:
    """Train, then evaluate; each failure is reported as its own (a failed eval keeps the trained student)."""
    from train.config import TrainConfig
    from train.job import run_training

    base, settings = demo_base()
    t0 = time.monotonic()
    try:
        res = run_training(TrainConfig(run=out, base_model=base, out=f"{out}/student", **settings))
    except Exception as e:  # the collected data stays; say what failed
        return {"skipped": f"training failed: {_cause(e)}"}
    student: dict[str, Any] = {"train": res.model_dump(), "train_s": time.monotonic() - t0, "base": base}
    return {**student, **evaluate_student(out, base, res.adapter_path, concurrency, eval_tasks,
                                          train_sites, eval_sites)}


# Six steps of four examples teach SmolLM2-135M the reply's format (3 of 4 held-out replies parse after
# them in the data-set experiment's curve), in about four minutes on 2 cores at this length; micro-batches of
# two keep the training worker near 7 GB (four at once took it past 12 GB beside other work and Ray killed it).
SMOLLM2_DEMO = {"max_steps": 6, "global_batch": 4, "micro_batch": 2, "max_len": 768, "reply_tokens": 128,
                "lr": 2e-3, "lora_modules": ["q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"]}
TINY_DEMO = {"max_steps": 6, "global_batch": 4, "micro_batch": 2, "max_len": 1024}


def demo_base() -> tuple[str, dict[str, Any]]:
    """SmolLM2-135M when `rollwright model fetch smollm2-135m` has run (make demo runs it), else the tiny random
    model built offline, whose replies never parse: the screen says which one the student is."""
    from rollwright.models import is_fetched, model_dir

    if is_fetched("smollm2-135m"):
        return str(model_dir("smollm2-135m")), SMOLLM2_DEMO
    from train.tiny_model import default_tiny_model

    return str(default_tiny_model()), TINY_DEMO


def evaluate_student(out: str, base: str, adapter: str, concurrency: int, eval_tasks: int,
                     train_sites: str = "all", eval_sites: str = "bookingarena-local") -> dict[str, Any]:
    """The demo's eval of a trained student: {"eval": stats, "served": spec, "sites": seen/unseen} or
    {"eval_error": cause}."""
    from actors.evaluate import run_eval

    try:
        ev = run_eval(tasks="bookingarena-local", base_model=base, adapter=adapter, out=f"{out}/eval",
                      judges=["oracle"], limit=eval_tasks, concurrency=concurrency, max_steps=4, progress="lines",
                      eval_sites=eval_sites, train_sites=train_sites)
    except Exception as e:  # the trained student stays; say that the eval (not training) failed
        return {"eval_error": _cause(e)}
    if ev.get("sites"):
        from rollwright.store import RunStore

        RunStore(out).update_summary("eval", {**ev["sites"], "run": f"{out}/eval"})
    return {"eval": ev["stats"], "served": ev["served"], "server_note": ev["server_note"], "sites": ev.get("sites")}


def student_lines(student: dict[str, Any]) -> list[str]:
    """The summary screen's lines about the student: trained or why not, evaluated or why not."""
    if "train" not in student:
        return [f"student          not trained: {student['skipped']}"]
    tr = student["train"]
    base = student.get("base", "")
    which = ("SmolLM2-135M-Instruct" if "smollm2" in base else
             "the tiny random model (its replies never parse; `rollwright model fetch smollm2-135m` for a real one)")
    lines = [f"student          {tr['steps']} LoRA steps of {which} on {tr['examples']} examples "
             f"({student['train_s']:.0f}s) -> {tr['adapter_path']}"]
    if "eval" not in student:
        return lines + [f"student eval     failed: {student['eval_error']}"]
    ev = student["eval"]
    j = (ev["judged"].get("judges") or {}).get("oracle") or {}
    sites = student.get("sites") or {}
    where = sites.get("eval_sites") or "bookingarena-local"
    lines.append(f"student eval     {ev['trajectories']} {where} tasks: "
                 f"SR {_f(j.get('sr'))}  CSR {_f(j.get('csr'))} (oracle), served {student['served']}")
    if sites.get("train_sites"):
        lines.append(f"sites            trained on {sites['train_sites']}, tested on {where}: "
                     f"{len(sites['seen'])} eval sites seen in training, {len(sites['unseen'])} unseen")
    if student.get("server_note"):
        lines.append(f"                 {student['server_note']}")
    if sites:
        from actors.report import site_table

        lines.append(site_table(ev["judged"], "oracle", sites))
    return lines


def run_demo(out: str | None = None, n_tasks: int = 16, concurrency: int = 4, train: bool = True,
             policy: str = "scripted", eval_tasks: int = 4, train_sites: str = "all",
             eval_sites: str = "bookingarena-local", report: Callable[[str], str] | None = None) -> dict[str, Any]:
    """`report(out)` builds the run's report and returns the screen's line for it; the command passes
    report.build's (the report package sits above actors, so this module does not import it)."""
    from actors.pipeline import collect
    from actors.report import format_stats, run_stats
    from actors.runtime import init_ray
    from actors.site_sets import parse_site_set, training_tasks

    t0 = time.monotonic()
    train_set = parse_site_set(train_sites)  # both before anything starts: a bad value fails in a second
    parse_site_set(eval_sites)
    out = out or f"runs/demo-{dt.datetime.now():%Y%m%d-%H%M%S}"
    typer.echo(f"rollwright demo -> {out}")
    tasks = training_tasks(train_set, n_tasks, seed=0)
    init_ray(None)
    cfg = CollectConfig(tasks=f"generated:{n_tasks}:0" + ("" if train_sites == "all" else f" on {train_sites}"),
                        policy=policy, judges=["rule", "oracle"], curate=True,
                        agree=["rule", "oracle"], concurrency=concurrency, per_pool=concurrency, max_steps=30,
                        out=out, progress="auto")
    collected = collect(cfg, tasks=tasks)
    student: dict[str, Any] = {"skipped": "--no-train"}
    if train:
        student = _train_and_eval(out, concurrency, eval_tasks, train_sites, eval_sites)
    stats = run_stats(out)
    screen = [format_stats(stats, f"\n== rollwright demo: {out}"),
              f"collect          {collected['steps_per_s']} steps/s over {collected['wall_s']}s"]
    screen += student_lines(student)
    screen.append(f"time             {time.monotonic() - t0:.0f}s")
    if report is not None:
        screen.append(report(out))
    typer.echo("\n".join(screen))
    return {"collect": collected, "student": student, "stats": stats}


def _f(x: Any) -> str:
    return "-" if x is None else f"{x:.3f}"
