"""`rollwright plan`: hours, GPU-hours, browser nodes and tokens of a collection, before running it."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def _fail(msg: str) -> None:
    typer.echo(f"rollwright plan: {msg}", err=True)
    raise typer.Exit(2)


def _n(x: float) -> str:
    for unit, div in (("T", 1e12), ("B", 1e9), ("M", 1e6)):
        if abs(x) >= div:
            return f"{x / div:.2f}{unit}"
    return f"{x:,.0f}"


def report(inp, out) -> str:
    """The one-screen answer: totals, one line per model, browsers, tokens, and what bounds the run."""
    from cluster.plan import GPUS

    gpu, c = GPUS[inp.gpu], inp.costs
    lines = [f"plan       {inp.trajectories:,} trajectories on {inp.gpus} x {gpu.name}",
             f"steps      {out.steps:,.0f} ({c.steps_per_trajectory:.1f} a trajectory), {out.step_rate:.1f} steps/s",
             f"hours      {out.hours:,.1f}  ({out.hours / 24:.1f} days)",
             f"GPU-hours  {out.gpu_hours:,.0f}  ({out.gpus_used} of {inp.gpus} GPUs serving)",
             f"bound      {out.bound}",
             "",
             f"{'model':<9} {'params':>6} {'tp':>3} {'servers':>7} {'batch':>5}  {'calls':>9} {'hours':>7}"
             f" {'prompt tok':>10} {'computed':>9} {'completion':>10}"]
    for m in out.models:
        lines.append(f"{m.role:<9} {m.params / 1e9:>5.0f}B {m.tp:>3} {m.replicas:>7} {m.batch:>5}  {m.calls:>9,.0f}"
                     f" {m.hours:>7.1f} {_n(m.prompt_tokens):>10} {_n(m.prefill_tokens):>9} {_n(m.completion_tokens):>10}")
    b = inp.browsers
    lines += ["",
              f"browsers   {out.browser_nodes} node(s) of {b.node_cpus} CPUs: {out.browser_cpus:,.1f} CPUs busy at "
              f"{c.browser_cpu_s:.3f} CPU-s a step, {out.episodes_in_flight:,} episodes in flight "
              f"(~{out.episodes_in_flight * c.browser_mib_per_episode / 1024:,.1f} GiB)"]
    teacher, judges = out.models[0], out.models[1:]
    tok = (f"tokens     teacher prompt {_n(teacher.prompt_tokens)} ({_n(teacher.prefill_tokens)} computed), "
           f"completion {_n(teacher.completion_tokens)}")
    if judges:
        tok += (f"; judges prompt {_n(sum(m.prompt_tokens for m in judges))}, completion "
                f"{_n(sum(m.completion_tokens for m in judges))}")
    lines.append(tok)
    if out.gpus_for_target is not None:
        lines.append(f"in {inp.target_hours:g} h   {out.gpus_for_target} GPUs of this kind "
                     f"({'met' if out.hours <= inp.target_hours else 'not met'} with {inp.gpus})")
    lines += ["", "what bounds it:"]
    for m in out.models:
        lines.append(f"  {m.role}: {m.prefill_share:.0%} of a server's time in prefill (compute), the rest in decode "
                     f"(waiting on {m.decode_bound}); {m.batch} sequences a server ({m.batch_bound}); "
                     f"a call takes {m.call_latency_s:.1f} s")
    lines.append(f"  browsers: {'the bound' if out.bound.startswith('browser') else 'not the bound'}; "
                 f"CPU {c.browser_cpu_s:.3f} s and wall {c.browser_wall_s:.2f} s a step outside the LLM")
    lines += [f"  note: {n}" for n in out.notes]
    lines.append(f"costs      {c.source or 'given'}; tokens {c.token_estimate}")
    return "\n".join(lines)


def register(app: typer.Typer) -> None:
    @app.command("plan")
    def plan_cmd(
        trajectories: int = typer.Option(..., "--trajectories", help="trajectories to collect"),
        gpus: int = typer.Option(..., "--gpus", help="GPUs for the LLM servers"),
        teacher_params: float = typer.Option(..., "--teacher-params", help="teacher size, e.g. 70e9"),
        judge_params: Optional[list[str]] = typer.Option(None, "--judge-params", help="llm judges' sizes, "
                                                         "comma-separated or repeated, e.g. 70e9,27e9"),
        judge_on: str = typer.Option("every-step", "--judge-on", help="every-step (CSR per step) | last-step"),
        gpu: str = typer.Option("a100-40gb", "--gpu", help="a100-40gb | a100-80gb | l40s | h100-80gb | h200"),
        teacher_tp: Optional[int] = typer.Option(None, "--teacher-tp", help="GPUs per teacher server (default: "
                                                 "the fewest that hold its batch)"),
        hours: Optional[float] = typer.Option(None, "--hours", help="a target: GPUs it would take"),
        costs: Optional[Path] = typer.Option(None, "--costs", help="per-step costs JSON (default: cluster/costs.json, "
                                             "written by `rollwright bench costs`)"),
        steps_per_trajectory: Optional[float] = typer.Option(None, "--steps-per-trajectory"),
        prompt_tokens: Optional[float] = typer.Option(None, "--prompt-tokens", help="teacher prompt tokens a step"),
        completion_tokens: Optional[float] = typer.Option(None, "--completion-tokens", help="teacher reply tokens"),
        judge_prompt_tokens: Optional[float] = typer.Option(None, "--judge-prompt-tokens"),
        judge_completion_tokens: Optional[float] = typer.Option(None, "--judge-completion-tokens"),
        browser_cpu_s: Optional[float] = typer.Option(None, "--browser-cpu-s", help="browser CPU seconds a step"),
        weight_bytes: float = typer.Option(2.0, "--weight-bytes", help="bytes a weight: 2 bf16, 1 fp8"),
        kv_bytes: float = typer.Option(2.0, "--kv-bytes", help="bytes a KV-cache value: 2 bf16, 1 fp8"),
        bandwidth_efficiency: float = typer.Option(0.7, "--bandwidth-efficiency", help="share of HBM bandwidth "
                                                   "a decode step reaches (assumed)"),
        prefill_mfu: float = typer.Option(0.5, "--prefill-mfu", help="share of peak FLOPs in prefill (assumed)"),
        browser_nodes: Optional[int] = typer.Option(None, "--browser-nodes", help="browser nodes you have"),
        node_cpus: int = typer.Option(16, "--node-cpus", help="CPUs of a browser node"),
        as_json: bool = typer.Option(False, "--json", help="print the plan as JSON"),
    ) -> None:
        """Plan a collection: hours, GPU-hours, browser nodes and token totals, from per-step costs.

        Example: rollwright plan --trajectories 150000 --gpus 32 --teacher-params 70e9 --judge-params 70e9,27e9
        """
        from pydantic import ValidationError

        from cluster.costs import load
        from cluster.plan import GPUS, Browsers, PlanInput, Serving, plan
        from rollwright.cli_lists import split_list

        if gpu not in GPUS:
            _fail(f"unknown --gpu {gpu!r} (known: {', '.join(GPUS)})")
        if judge_on not in ("every-step", "last-step"):
            _fail("--judge-on must be every-step or last-step")
        try:
            judges = [float(x) for x in split_list(judge_params, unique=False)]  # two judges may share a size
        except ValueError:
            _fail(f"--judge-params: not numbers: {','.join(judge_params or [])!r}")
        try:
            c = load(costs)
        except (OSError, ValueError) as e:
            _fail(f"cannot read the costs file: {e}")
        given = dict(steps_per_trajectory=steps_per_trajectory, prompt_tokens=prompt_tokens,
                     completion_tokens=completion_tokens, judge_prompt_tokens=judge_prompt_tokens,
                     judge_completion_tokens=judge_completion_tokens, browser_cpu_s=browser_cpu_s)
        given = {k: v for k, v in given.items() if v is not None}
        if given:
            c = c.model_copy(update={**given, "source": f"{c.source}; given: {', '.join(given)}"})
        try:
            inp = PlanInput(trajectories=trajectories, gpus=gpus, gpu=gpu, teacher_params=teacher_params,
                            teacher_tp=teacher_tp, judge_params=judges, judge_on=judge_on, target_hours=hours,
                            costs=c, serving=Serving(weight_bytes=weight_bytes, kv_bytes=kv_bytes,
                                                     bandwidth_efficiency=bandwidth_efficiency,
                                                     prefill_mfu=prefill_mfu),
                            browsers=Browsers(node_cpus=node_cpus, nodes=browser_nodes))
            out = plan(inp)
        except ValidationError as e:
            err = e.errors()[0]
            _fail(f"{'.'.join(map(str, err['loc']))}: {err['msg']}")
        except ValueError as e:
            _fail(str(e))
        typer.echo(out.model_dump_json(indent=2) if as_json else report(inp, out))
