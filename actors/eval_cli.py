"""`rollwright eval`: the student on a benchmark, served by an LLMServer actor; prints the per-site table.

Registered by rollwright/cli.py right after `train` (so it sits with training in
--help); built here, on the pipeline, which train does not import.
"""

from __future__ import annotations

from typing import Optional

import typer


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_(
        tasks: str = typer.Option("bookingarena-local", "--tasks", help="task set or file"),
        policy: str = typer.Option("student", "--policy", help="student (the only policy eval serves itself)"),
        base_model: str = typer.Option(..., "--base-model", help="base model directory, or a fetched model name "
                                       "(smollm2-135m: rollwright model fetch)"),
        adapter: Optional[str] = typer.Option(None, "--adapter", help="LoRA adapter directory (from rollwright train)"),
        judge: list[str] = typer.Option(["oracle"], "--judge", help="judges, comma-separated or repeated (rule, "
                                        "oracle, llm, vlm)"),
        out: str = typer.Option(..., "--out", help="eval run folder"),
        limit: Optional[int] = typer.Option(None, "--limit", help="only the first N tasks"),
        concurrency: int = typer.Option(4, "--concurrency", help="episodes in flight"),
        max_steps: int = typer.Option(30, "--max-steps", help="steps per episode"),
        address: Optional[str] = typer.Option(None, "--address", help="Ray address (default: local Ray)"),
        resume: bool = typer.Option(False, "--resume", help="continue an interrupted eval"),
        eval_sites: Optional[list[str]] = typer.Option(
            None, "--eval-sites", help="test on these sites: names, variants:SEED:N or bookingarena-local, "
                                       "comma-separated or repeated (filters --tasks; variants get tasks drawn "
                                       "for them)"),
        train_sites: Optional[list[str]] = typer.Option(
            None, "--train-sites", help="the sites the student was trained on (marks eval sites seen/unseen), "
                                        "comma-separated or repeated"),
    ) -> None:
        """Evaluate the student: vLLM --enable-lora on GPUs when vllm is installed, else transformers serve (merged).

        Example: rollwright eval --tasks bookingarena-local --policy student --base-model M --adapter A --judge oracle --out runs/eval
        Example: rollwright eval --eval-sites variants:11:5 --train-sites variants:7:20 --base-model M --adapter A --out runs/e2
        """
        from actors.cli import _fail, _run_guarded

        if policy != "student":
            _fail("eval serves the student itself; collect other policies with `rollwright collect`")
        from actors.evaluate import run_eval
        from actors.report import format_stats, site_table
        from rollwright.cli_lists import joined, split_list

        judges = split_list(judge)
        if not judges:
            _fail("--judge names no judge (rule, oracle, llm, vlm)")
        eval_sites, train_sites = joined(eval_sites), joined(train_sites)  # run_eval takes site sets as spec strings
        if eval_sites or train_sites:  # a bad site set is one line, before anything starts
            from actors.site_sets import parse_site_set

            for value in (eval_sites, train_sites):
                if value is not None:
                    _run_guarded(parse_site_set, value)
        res = _run_guarded(run_eval, tasks=tasks, base_model=base_model, adapter=adapter, out=out, judges=judges,
                           limit=limit, concurrency=concurrency, max_steps=max_steps, address=address, resume=resume,
                           eval_sites=eval_sites, train_sites=train_sites)
        stats = res["stats"]
        if res.get("server_note"):
            typer.echo(f"rollwright eval: {res['server_note']}", err=True)
        typer.echo(format_stats(stats, f"eval {out} (served {res['served']})"))
        main = "oracle" if "oracle" in judges else judges[0]
        typer.echo(f"\nper site ({main} judge)\n" + site_table(stats["judged"], main, res.get("sites")))
