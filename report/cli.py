"""`rollwright report` and `rollwright experiment`."""

from __future__ import annotations

from typing import Optional

import typer


def register(app: typer.Typer) -> None:
    @app.command("report")
    def report(
        run: str = typer.Argument(..., help="run folder"),
        html: bool = typer.Option(True, "--html/--no-html", help="write RUN/report/ (--no-html: the summary screen only)"),
        out: Optional[str] = typer.Option(None, "--out", help="report folder (default RUN/report)"),
        serve: bool = typer.Option(False, "--serve", help="then serve the report on 127.0.0.1 until Ctrl-C"),
        port: int = typer.Option(8765, "--port", help="port for --serve (0: any free port)"),
        usd_per_mtok: Optional[float] = typer.Option(None, "--usd-per-mtok",
                                                     help="price of a million LLM tokens, for the cost per trajectory"),
    ) -> None:
        """Print a run's summary and write its static report: tables, plots, trajectory viewer (opens from disk).

        Example: rollwright report runs/demo --serve --port 8765
        """
        from actors.cli import _run_guarded
        from actors.report import format_stats, run_stats

        if not html:
            typer.echo(_run_guarded(_screen_only, run, run_stats, format_stats))
            return
        from report.build import build_report

        rep = _run_guarded(build_report, run, out=out, usd_per_mtok=usd_per_mtok)
        typer.echo(format_stats({**rep.counts, "judged": rep.judged}, f"run {run}"))
        typer.echo(f"\nwrote {rep.index} ({rep.wall_s:.1f}s); trajectories: {rep.viewer}")
        if serve:
            from report.serve import serve as serve_dir

            serve_dir(rep.dir, port, typer.echo)

    @app.command("experiment")
    def experiment(
        name: str = typer.Argument(..., help="datasets | constraints | judge-inputs | teachers"),
        out: str = typer.Option(..., "--out", help="experiment folder (its runs and its report go here)"),
        run: Optional[str] = typer.Option(None, "--run", help="an existing run to start from (collected, judged)"),
        tasks: Optional[int] = typer.Option(None, "--tasks", help="generated training tasks to collect when no --run "
                                            "is given (datasets: 40; others: 12)"),
        eval_tasks: Optional[int] = typer.Option(None, "--eval-tasks", help="held-out bookingarena-local tasks per "
                                                 "model (datasets: 20; others: 4)"),
        base_model: Optional[str] = typer.Option(None, "--base-model", help="student base: a model folder or a "
                                                 "fetched name such as smollm2-135m (default: the tiny one)"),
        train_steps: Optional[int] = typer.Option(None, "--train-steps", help="optimizer steps per student "
                                                  "(datasets: 24; others: 6)"),
        unseen_tasks: Optional[int] = typer.Option(None, "--unseen-tasks", help="datasets: tasks on unseen variant "
                                                   "sites per model (10)"),
        other_tasks: Optional[int] = typer.Option(None, "--other-tasks", help="datasets: tasks per split for the "
                                                  "success and all students (10)"),
        step_eval: Optional[int] = typer.Option(None, "--step-eval", help="datasets: held-out teacher steps "
                                                "scored offline per split (24)"),
        max_len: Optional[int] = typer.Option(None, "--max-len", help="datasets: training length; prompts are cut "
                                              "to it less the reply budget (1024)"),
        eval_max_steps: Optional[int] = typer.Option(None, "--eval-max-steps", help="datasets: steps per "
                                                     "evaluation episode (12)"),
        students: Optional[list[str]] = typer.Option(None, "--students", help="datasets: the data sets to train "
                                                     "a student on, comma-separated or repeated (all three)"),
        lr: Optional[float] = typer.Option(None, "--lr", help="datasets: the students' learning rate (1e-3)"),
        global_batch: Optional[int] = typer.Option(None, "--global-batch", help="datasets: examples per "
                                                   "optimizer step (8)"),
        lora_modules: Optional[list[str]] = typer.Option(None, "--lora-modules", help="datasets: LoRA target "
                                                         "modules, comma-separated or repeated (q_proj,v_proj)"),
        concurrency: int = typer.Option(4, "--concurrency", help="episodes in flight"),
        teacher: Optional[list[str]] = typer.Option(None, "--teacher",
                                                    help="teachers: a teacher spec or 'scripted'; repeat the flag"),
        llm_url: Optional[str] = typer.Option(None, "--llm-url", help="judge-inputs: LLM server for llm/vlm judges"),
        llm_model: Optional[str] = typer.Option(None, "--llm-model", help="judge-inputs: model name on that server"),
    ) -> None:
        """Run one of the paper's experiments and write its table (run ids behind every number) into OUT/report/.

        datasets: the data-set ablation (success / all / partial), each trained and evaluated.
        constraints: per-constraint success of --run. judge-inputs: --run judged again per input variant,
        each against the oracle. teachers: --teacher specs compared on bookingarena-local.

        Example: rollwright experiment datasets --base-model smollm2-135m --out runs/exp
        Example: rollwright experiment datasets --out runs/exp-datasets --run runs/demo
        """
        from actors.cli import _fail, _run_guarded
        from report.experiments import BUILT, NOT_BUILT, run_experiment
        from rollwright.cli_lists import split_list

        if name in NOT_BUILT:
            _fail(f"experiment {name!r} is not built yet ({NOT_BUILT[name]})")
        if name not in BUILT:
            _fail(f"unknown experiment {name!r}: one of {', '.join(sorted([*BUILT, *NOT_BUILT]))}")
        from actors.runtime import quiet_env

        quiet_env()
        sizes = {"tasks": tasks, "eval_tasks": eval_tasks, "train_steps": train_steps, "unseen_tasks": unseen_tasks,
                 "other_tasks": other_tasks, "step_eval": step_eval, "max_len": max_len,
                 "eval_max_steps": eval_max_steps, "lr": lr, "global_batch": global_batch,
                 "students": split_list(students) if students else None,
                 "lora_modules": split_list(lora_modules) if lora_modules else None}
        res = _run_guarded(run_experiment, name, out=out, run=run, base_model=base_model, concurrency=concurrency,
                           teachers=teacher, llm_url=llm_url, llm_model=llm_model,
                           **{k: v for k, v in sizes.items() if v is not None})
        typer.echo(res.text)
        typer.echo(f"\nwrote {res.page}")


def _screen_only(run: str, run_stats, format_stats) -> str:  # type: ignore[no-untyped-def]
    import os

    if "://" not in run and not os.path.isdir(run):
        raise FileNotFoundError(f"no run folder at {run}")
    return format_stats(run_stats(run), f"run {run}")
