"""`rollwright experiment datasets`: the paper's data-set ablation (successes only, all, partial successes).

The scripted teacher collects on generated training tasks; the run is curated
three ways and one LoRA student is trained on each; then, on two held-out
splits (bookingarena-local tasks the training never drew, and the same kinds
of task on variant sites of a seed the training never used), the base model
zero-shot, each student and the teacher are scored two ways:
- episodes, end to end through the pipeline (oracle SR and CSR, end reasons);
- offline step accuracy on the teacher's own held-out steps (train.step_eval:
  element, operation, step SR), from the prompt the served student builds.
A learning curve scores the partial-success student's checkpoints.

Every stage writes what it found to OUT/stages/NAME.json, and its runs resume,
so the same command after an interrupt goes on where it stopped.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Callable
from typing import Any

from report.experiments.common import CPU_CAVEAT, Experiment, Result
from report.tables import pct

DATASETS = [("success", "successes only"), ("all", "all trajectories"), ("partial", "partial successes (curated prefixes)")]
SPLITS = {"held-out-tasks": "bookingarena-local", "unseen-sites": "variants:101:5"}
REPLY_TOKENS = 128


def _stage(exp: Experiment, name: str, fn: Callable[[], Any]) -> Any:
    """Run `fn` once: its JSON result is kept in OUT/stages/NAME.json and read back on a rerun."""
    path = os.path.join(exp.out, "stages", f"{name}.json")
    if os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    value = fn()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        json.dump(value, f, default=str)
    os.replace(path + ".tmp", path)
    return value


def _examples(run: str) -> dict[str, int]:
    from rollwright.store import RunStore

    store = RunStore(run)
    if not store.shards("examples"):
        return {}
    col = store.read_table("examples", columns=["dataset"]).column("dataset").to_pylist()
    return dict(Counter(col))


def _episodes(stats: dict[str, Any], run: str) -> dict[str, Any]:
    """SR, CSR (oracle), episodes, and the end reasons: `errors` holds the ones that are errors."""
    from rollwright.store import RunStore

    j = ((stats.get("judged") or {}).get("judges") or {}).get("oracle") or {}
    table = RunStore(run).read_table("trajectories", columns=["status", "end_reason"])
    ends = Counter(zip(table.column("status").to_pylist(), table.column("end_reason").to_pylist()))
    reasons = Counter({reason: n for (status, reason), n in ends.items()})
    errors = {reason: n for (status, reason), n in ends.items() if status == "error"}
    return {"sr": j.get("sr"), "csr": j.get("csr"), "n": stats.get("trajectories", 0), "errors": errors,
            "end_reasons": dict(reasons)}


def _teacher_tasks(split: str, limit: int) -> list[Any]:
    from actors.site_sets import eval_tasks, parse_site_set

    return eval_tasks(parse_site_set(SPLITS[split]), limit=limit)


def run(out: str, run: str | None = None, tasks: int = 40, eval_tasks: int = 20, base_model: str | None = None,
        train_steps: int = 12, concurrency: int = 2, unseen_tasks: int = 10, other_tasks: int = 10,
        step_eval: int = 24, max_len: int = 1024, eval_max_steps: int = 12, global_batch: int = 8,
        lr: float = 1e-3, students: list[str] | None = None, lora_modules: list[str] | None = None,
        **_: Any) -> Result:
    """`students`: the data sets to train a student on (all three by default; a short run may train fewer,
    and the table says which were not trained). `lora_modules`: q_proj and v_proj by default."""
    from actors.pipeline import collect
    from actors.runtime import init_ray
    from judge.runs import curate_run
    from rollwright.config import CollectConfig
    from rollwright.models import resolve_model

    exp = Experiment("datasets", out)
    tiny = base_model is None
    if tiny:
        from train.tiny_model import default_tiny_model

        base_model = str(default_tiny_model())
    base = resolve_model(base_model)
    init_ray(None)
    if run is None:
        run = exp.run_dir("collect")
        _stage(exp, "collect", lambda: collect(CollectConfig(
            tasks=f"generated:{tasks}:0", policy="scripted", judges=["rule", "oracle"], curate=True,
            agree=["rule", "oracle"], concurrency=concurrency, per_pool=concurrency, max_steps=30, out=run,
            resume=True, progress="lines")) is not None)  # the stage records only that it finished
    exp.add_run("data", run, f"the scripted teacher on {tasks} generated training tasks, judged (rule, oracle)")

    def curate_all() -> dict[str, int]:
        import asyncio

        for ds, _ in DATASETS:
            if ds != "partial" or not _examples(run).get("partial"):
                asyncio.run(curate_run(run, agree=["rule", "oracle"], dataset=ds))
        return _examples(run)

    counts = _stage(exp, "curate", curate_all)
    sizes = {"held-out-tasks": eval_tasks, "unseen-sites": unseen_tasks}

    # the teacher on both splits: its SR row, and the held-out steps the offline accuracy scores
    teacher: dict[str, Any] = {}
    for split, n in sizes.items():
        d = exp.run_dir(f"teacher-{split}")
        teacher[split] = _stage(exp, f"teacher-{split}", lambda d=d, split=split, n=n: _teacher(
            d, split, n, concurrency))
        exp.add_run(f"teacher-{split}", d, f"the scripted teacher on {n} {split} tasks ({SPLITS[split]})")
    from train.step_eval import held_out_steps

    steps = {split: held_out_steps([exp.run_dir(f"teacher-{split}")], limit=step_eval) for split in sizes}

    serving = {"prompt_tokens": max_len - REPLY_TOKENS, "max_new_tokens": REPLY_TOKENS}
    models: list[dict[str, Any]] = [{"model": "base", "dataset": None, "adapter": None, "examples": 0}]
    curve: list[dict[str, Any]] = []
    wanted = students or [ds for ds, _ in DATASETS]
    for ds, _label in DATASETS:
        if not counts.get(ds) or ds not in wanted:
            models.append({"model": "student", "dataset": ds, "adapter": None, "examples": counts.get(ds, 0),
                           "note": "no examples: not trained" if not counts.get(ds) else
                           "not trained in this run (--students)"})
            continue
        trained = _stage(exp, f"train-{ds}", lambda ds=ds: _train(exp, run, base, ds, train_steps, max_len,
                                                                   global_batch, lr, lora_modules))
        models.append({"model": "student", "dataset": ds, "adapter": trained["adapter"],
                       "examples": min(trained["examples_seen"], counts[ds]), "curated": counts[ds], "train": trained})
        if ds == "partial":
            serving = {"prompt_tokens": trained["serving"]["prompt_tokens"],
                       "max_new_tokens": trained["serving"]["max_new_tokens"]}
            curve = _stage(exp, "curve", lambda trained=trained, serving=serving: _curve(trained, base, steps["held-out-tasks"],
                                                                        serving, global_batch))

    rows: list[dict[str, Any]] = []
    for m in models:
        for split, n in sizes.items():
            if m["model"] == "student" and m["dataset"] != "partial":
                n = min(n, other_tasks)
            row = {"model": m["model"], "dataset": m["dataset"], "split": split, "examples": m["examples"],
                   "curated": m.get("curated", m["examples"]), "tasks_asked": n}
            if m["model"] == "student" and not m["adapter"]:
                rows.append({**row, "sr": None, "csr": None, "n": 0, "errors": {}, "step": None, "note": m["note"]})
                continue
            tag = "base" if m["model"] == "base" else m["dataset"]
            acc = _stage(exp, f"steps-{tag}-{split}", lambda m=m, split=split: _steps(base, m["adapter"],
                                                                                      steps[split], serving))
            extra = {"step": acc, "train_steps": (m.get("train") or {}).get("steps")}
            if n == 0:  # --other-tasks 0: this student is scored on held-out steps only
                rows.append({**row, **extra, "sr": None, "csr": None, "n": 0, "errors": {}, "run": None,
                             "note": "episodes not run (--other-tasks 0); step accuracy only"})
                continue
            rid = f"eval-{tag}-{split}"
            ep = _stage(exp, rid, lambda m=m, split=split, n=n, rid=rid: _eval(exp, rid, base, m["adapter"], split,
                                                                              n, concurrency, eval_max_steps, serving))
            exp.add_run(rid, exp.run_dir(rid), f"{tag} on {n} {split} tasks")
            rows.append({**row, **ep, **extra, "run": rid})
    final = next((r for r in rows if r["dataset"] == "partial" and r["split"] == "held-out-tasks" and r.get("step")),
                 None)
    if final and curve and curve[-1]["step"] < final["train_steps"]:
        curve = [*curve, {"step": final["train_steps"], "examples": final["train_steps"] * global_batch,
                          **final["step"]}]
    for split, n in sizes.items():
        acc = {"n": len(steps[split]), "element": 1.0, "op": 1.0, "step_sr": 1.0, "note": "the steps are its own"}
        rows.append({"model": "teacher", "dataset": None, "split": split, "examples": None, "tasks_asked": n,
                     **teacher[split], "step": acc, "run": f"teacher-{split}"})
    return _write(exp, rows, curve, base_model, tiny, train_steps, serving, run)


def _teacher(d: str, split: str, n: int, concurrency: int) -> dict[str, Any]:
    """The scripted teacher on a split's first `n` tasks (the ones every model of that split is given)."""
    from actors.pipeline import collect
    from actors.report import run_stats
    from rollwright.config import CollectConfig

    collect(CollectConfig(tasks=f"{split} ({SPLITS[split]})", policy="scripted", judges=["oracle"],
                          concurrency=concurrency, per_pool=concurrency, max_steps=30, out=d, resume=True,
                          progress="lines"), tasks=_teacher_tasks(split, n))
    return _episodes(run_stats(d), d)


def _train(exp: Experiment, run: str, base: str, ds: str, steps: int, max_len: int, global_batch: int,
           lr: float, lora_modules: list[str] | None = None) -> dict[str, Any]:
    from train.adapters import read_serving
    from train.config import TrainConfig
    from train.job import run_training

    out = exp.run_dir(f"student-{ds}")
    every = max(1, steps // 3)
    storage = f"{os.path.dirname(out)}/.student-{ds}.ray-train"
    resume = any(n.startswith("step-") for n in os.listdir(f"{storage}/train")) if os.path.isdir(
        f"{storage}/train") else False  # an interrupted run goes on from its last checkpoint
    res = run_training(TrainConfig(run=run, base_model=base, out=out, dataset=ds, max_steps=steps, resume=resume,  # type: ignore[arg-type]
                                   global_batch=global_batch, micro_batch=min(4, global_batch), max_len=max_len,
                                   reply_tokens=REPLY_TOKENS, lr=lr, checkpoint_every=every, keep_checkpoints=4,
                                   lora_modules=lora_modules or ["q_proj", "v_proj"]))
    return {"adapter": res.adapter_path, "steps": res.steps, "examples_seen": res.steps * global_batch,
            "final_loss": res.final_loss, "wall_s": res.wall_s, "dropped": res.dropped_too_long,
            "serving": read_serving(res.adapter_path), "storage": storage, "resumed_from": res.resumed_from_step,
            "config": {"max_len": max_len, "lr": lr, "global_batch": global_batch, "dataset": ds,
                       "lora_modules": lora_modules or ["q_proj", "v_proj"]}}


def _eval(exp: Experiment, rid: str, base: str, adapter: str | None, split: str, n: int, concurrency: int,
          max_steps: int, serving: dict[str, Any]) -> dict[str, Any]:
    from actors.evaluate import run_eval

    opts = {"prompt_tokens": serving["prompt_tokens"], "max_tokens": serving["max_new_tokens"]}
    ev = run_eval(tasks="bookingarena-local", base_model=base, adapter=adapter, out=exp.run_dir(rid),
                  judges=["oracle"], limit=n, concurrency=concurrency, max_steps=max_steps, progress="lines",
                  policy_options=opts, eval_sites=SPLITS[split], train_sites="all", resume=True)
    return _episodes(ev["stats"], exp.run_dir(rid))


def _steps(base: str, adapter: str | None, steps: list[Any], serving: dict[str, Any]) -> dict[str, Any]:
    from train.data import load_tokenizer
    from train.step_eval import load_for_scoring, score_steps

    model = load_for_scoring(base, adapter=adapter)
    return score_steps(model, load_tokenizer(base), steps, prompt_tokens=serving["prompt_tokens"],
                       max_new_tokens=serving["max_new_tokens"]).figures()


def _curve(trained: dict[str, Any], base: str, steps: list[Any], serving: dict[str, Any],
           global_batch: int) -> list[dict[str, Any]]:
    """Step accuracy of the partial student's intermediate checkpoints and its final adapter."""
    import glob

    from train.config import TrainConfig
    from train.data import load_tokenizer
    from train.step_eval import load_for_scoring, score_steps

    cfg = TrainConfig(run=".", base_model=base, out=os.path.join(trained["storage"], "curve-model"), **{k: v for k, v in trained["config"].items()
                                                                        if k in ("max_len", "lr", "global_batch", "lora_modules")})
    points: list[dict[str, Any]] = []
    for ckpt in sorted(glob.glob(os.path.join(trained["storage"], "train", "step-*", "state.pt"))):
        step = int(os.path.basename(os.path.dirname(ckpt)).split("-")[-1])
        model = load_for_scoring(base, state=ckpt, train_cfg=cfg)
        acc = score_steps(model, load_tokenizer(base), steps, prompt_tokens=serving["prompt_tokens"],
                          max_new_tokens=serving["max_new_tokens"]).figures()
        points.append({"step": step, "examples": step * global_batch, **acc})
    return points


def _write(exp: Experiment, rows: list[dict[str, Any]], curve: list[dict[str, Any]], base_model: str, tiny: bool,
           train_steps: int, serving: dict[str, Any], run: str) -> Result:
    from report.experiments.datasets_page import caveats, curve_plot, curve_table, figures_table

    tables = [figures_table(exp, rows, split) for split in SPLITS] + ([curve_table(curve)] if curve else [])
    plots = curve_plot(exp, curve, rows)
    page = exp.write_page(
        f"Data-set ablation: the run {run} curated three ways, one LoRA student of {base_model} trained on each; "
        "the base zero-shot, every student and the scripted teacher scored on held-out tasks and on unseen sites.",
        tables, caveats(rows, tiny, train_steps, serving) + ([CPU_CAVEAT] if tiny else []),
        {"rows": rows, "curve": curve, "serving": serving, "base_model": base_model}, plots)
    text = "\n".join(
        f"{r['split']:<15} {r['model']:<8} {r['dataset'] or '-':<8} ex {r['examples'] if r['examples'] is not None else '-':>5}"
        f"  n {r.get('n', 0):>3}  SR {pct(r.get('sr')):>5}  CSR {pct(r.get('csr')):>5}"
        f"  el {pct((r.get('step') or {}).get('element')):>5}  op {pct((r.get('step') or {}).get('op')):>5}"
        f"  errors {sum((r.get('errors') or {}).values())}" for r in rows)
    return Result(text=text, page=page, figures={"rows": rows, "curve": curve})
