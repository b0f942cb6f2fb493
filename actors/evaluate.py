"""`rollwright eval`: the benchmark with the student served by an LLMServer actor.

Why through collect: evaluation is the same pipeline (browser pools, judges,
sink) with another policy, so it inherits resume, deadlines and fault
handling. The server is picked by what this machine has: vLLM serves the base
with the LoRA (`--enable-lora`) when there are GPUs *and* the `[vllm]` extra is
installed; otherwise the adapter is merged into the base and served with
`transformers serve` on CPU, and the result says why (`server_note`).
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from rollwright.config import CollectConfig

Server = Literal["vllm", "hf"]


def gpu_available() -> bool:
    import ray

    return ray.cluster_resources().get("GPU", 0) > 0


def vllm_installed() -> bool:
    return importlib.util.find_spec("vllm") is not None


@dataclass(frozen=True)
class ServerChoice:
    server: Server
    note: str = ""  # why not vLLM, when it was not picked on a machine with GPUs


def choose_server(gpu: Callable[[], bool] | None = None,
                  vllm: Callable[[], bool] | None = None) -> ServerChoice:
    """vLLM on GPUs when it is installed; transformers serve on CPU otherwise. The checks default to
    gpu_available / vllm_installed; they are arguments so both branches run on a machine without a GPU."""
    if not (gpu or gpu_available)():
        return ServerChoice("hf")
    if not (vllm or vllm_installed)():
        return ServerChoice("hf", "GPUs found but vLLM is not installed (pip install 'rollwright[vllm]'): "
                                  "serving the merged model with transformers serve on CPU")
    return ServerChoice("vllm")


def _local_dir(out: str) -> Path:
    """Where files a local server loads go: the run folder itself, or for an object-store run (s3://) a folder
    of its own under the temp dir (a model server reads a local directory)."""
    if "://" not in out:
        return Path(out)
    import hashlib
    import tempfile

    return Path(tempfile.gettempdir()) / f"rollwright-eval-{hashlib.sha256(out.encode()).hexdigest()[:12]}"


def serve_spec(base_model: str, adapter: str | None, out: str, server: Server) -> str:
    """The teacher spec that serves the student: vllm with the LoRA, or hf on a merged copy."""
    if server == "vllm":
        return f"vllm:{base_model}" + (f";lora=student={adapter}" if adapter else "")
    if not adapter:
        return f"hf:{base_model}"
    merged = _local_dir(out) / "merged-model"
    if not (merged / "config.json").exists():
        from transformers.utils import logging as hf_logging

        from train.adapters import merge_adapter

        hf_logging.disable_progress_bar()
        merge_adapter(base_model, adapter, str(merged))
    return f"hf:{merged}"


STUDENT_STOP = ["```\n", "``` "]  # a closing fence: the trained format opens one with the action right after it


def student_options(base_model: str, adapter: str | None, given: dict[str, Any] | None) -> dict[str, Any]:
    """The student's policy options: the base's tokenizer always (its own token counts set the prompt), and
    from a trained adapter the prompt_tokens and reply budget its training used, with a stop at the closing
    fence; what the caller gives wins."""
    from rollwright.models import context_tokens

    opts: dict[str, Any] = {"tokenizer": base_model, "context_tokens": context_tokens(base_model)}
    serving = None
    if adapter:
        from train.adapters import read_serving

        serving = read_serving(adapter)
    if serving and serving.get("prompt_tokens"):
        opts.update(prompt_tokens=serving["prompt_tokens"], max_tokens=serving["max_new_tokens"], stop=STUDENT_STOP)
    return {**opts, **(given or {})}


def run_eval(*, tasks: str, base_model: str, adapter: str | None, out: str, judges: list[str],
             limit: int | None = None, concurrency: int = 4, max_steps: int = 30, address: str | None = None,
             resume: bool = False, progress: str = "auto", today: str | None = None,
             policy_options: dict[str, Any] | None = None, eval_sites: str | None = None,
             train_sites: str | None = None) -> dict[str, Any]:
    """`eval_sites` picks the tasks by site (actors.site_sets); `train_sites`, when known, marks which of them
    the student saw in training (summary.json's `eval` section, the per-site table)."""
    from actors.pipeline import collect
    from actors.report import run_stats
    from actors.runtime import init_ray
    from actors.site_sets import BENCHMARK, eval_section, eval_tasks, parse_site_set

    task_list, section = None, None
    if eval_sites or train_sites:  # parsed before anything starts: a bad value fails in a second
        import datetime as dt

        from tasks.sets import load_tasks

        train = parse_site_set(train_sites) if train_sites else None
        day = dt.date.fromisoformat(today) if today else None
        if eval_sites:  # by site: the default set is built from them, any other set is filtered to them
            task_list = eval_tasks(parse_site_set(eval_sites), limit=limit, today=day,
                                   tasks=None if tasks == BENCHMARK else tasks)
        else:
            task_list = load_tasks(tasks, today=day)[:limit]
        section = eval_section(train, eval_sites or tasks, task_list)
    from rollwright.models import resolve_model

    base_model = resolve_model(base_model)  # smollm2-135m -> its cached folder; ModelNotFetched says how to fetch
    policy_options = student_options(base_model, adapter, policy_options)
    init_ray(address)
    choice = choose_server()
    spec = serve_spec(base_model, adapter, out, choice.server)
    cfg = CollectConfig(tasks=tasks, policy="student", teacher=spec, student_base=base_model, student_adapter=adapter,
                        judges=judges, limit=limit, concurrency=concurrency, per_pool=concurrency,
                        max_steps=max_steps, out=out, resume=resume, progress=progress, today=today,
                        policy_options=policy_options or {})
    summary = collect(cfg, tasks=task_list)
    if section is not None:
        from rollwright.store import RunStore

        RunStore(out).update_summary("eval", section)
    stats = run_stats(out)
    return {"collect": summary, "stats": stats, "served": spec, "server_note": choice.note, "sites": section}
