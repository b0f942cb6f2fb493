"""`rollwright tasks ...`: list, show, generate, refresh-dates, llm-generate.

Every command ends with a short summary, and bad input (an unknown set, a
malformed file, a bad date, an unreachable LLM server) gives one line on
stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import datetime as dt
import json
import time
from pathlib import Path

import typer

from tasks.errors import TaskError


def _fail(msg: str) -> None:
    typer.echo(f"rollwright tasks: {msg}", err=True)
    raise typer.Exit(code=2)


def _date(text: str | None) -> dt.date | None:
    if text is None:
        return None
    try:
        return dt.date.fromisoformat(text)
    except ValueError:
        _fail(f"--today must be a date written YYYY-MM-DD, got {text!r}")


def _means(tasks) -> str:
    parts = []
    for d in ("easy", "medium", "hard"):
        xs = [len(t.constraints) for t in tasks if t.difficulty == d]
        if xs:
            parts.append(f"{d} {len(xs)} (mean {sum(xs) / len(xs):.2f} constraints)")
    return ", ".join(parts) or "no difficulties"


def _load(spec: str, port: int, today: dt.date | None):
    from tasks.sets import load_tasks

    try:
        return load_tasks(spec, port=port, today=today)
    except TaskError as e:
        _fail(str(e))


def register(app: typer.Typer) -> None:
    sub = typer.Typer(help="Task sets: list, show, generate (offline web or by LLM), refresh dates.",
                      no_args_is_help=True)

    @sub.command("list")
    def list_(set_: str = typer.Option("bookingarena-local", "--set", help="set name, generated:N:SEED, or a file"),
              as_json: bool = typer.Option(False, "--json", help="one Task record (JSON) per line"),
              today: str = typer.Option(None, help="the day dates are relative to (default: today), YYYY-MM-DD"),
              port: int = typer.Option(8700, help="port the offline sites are served on (start URLs)")) -> None:
        """List a task set.

        Example: rollwright tasks list --set bookingarena-local --json > bench.jsonl
        """
        tasks = _load(set_, port, _date(today))
        if as_json:
            for t in tasks:
                typer.echo(t.model_dump_json())
            return
        from rich.console import Console
        from rich.table import Table
        from rich.text import Text

        table = Table(show_lines=False)
        for col in ("id", "site", "difficulty", "#c", "task"):
            table.add_column(col, overflow="fold")
        for t in tasks:
            table.add_row(t.task_id, t.site, t.difficulty or "-", str(len(t.constraints)), Text(t.intent))
        console = Console()
        console.print(table)
        console.print(f"{len(tasks)} tasks: {_means(tasks)}")

    @sub.command("show")
    def show(task_id: str = typer.Argument(..., help="task id, e.g. ba-staylane-easy-1"),
             set_: str = typer.Option("bookingarena-local", "--set", help="set or file to look in"),
             today: str = typer.Option(None, help="YYYY-MM-DD (default: today)"),
             port: int = typer.Option(8700, help="offline sites port")) -> None:
        """Show one task with its ground-truth constraints.

        Example: rollwright tasks show ba-nestaway-hard-1
        """
        tasks = {t.task_id: t for t in _load(set_, port, _date(today))}
        t = tasks.get(task_id)
        if t is None:
            _fail(f"no task {task_id!r} in {set_} ({len(tasks)} tasks)")
        from rich.console import Console
        from rich.table import Table
        from rich.text import Text

        console = Console()
        console.print(Text(f"{t.task_id}  [{t.difficulty or '-'}] on {t.site}  ({t.source}"
                           f"{'' if t.feasible else ', INFEASIBLE'})"))
        console.print(Text(t.intent))
        console.print(Text(f"start: {t.start_url}"))
        table = Table("name", "value", "kind")
        for c in t.constraints:
            table.add_row(c.name, Text(json.dumps(c.value)), c.kind)
        console.print(table)
        console.print(f"{len(t.constraints)} constraints")

    @sub.command("generate")
    def generate_(n: int = typer.Option(1000, "--n", help="number of tasks"),
                  seed: int = typer.Option(0, help="random seed (same seed, same tasks)"),
                  sites: list[str] = typer.Option(["all"], help="'all', site names and variants:SEED:N, "
                                                  "comma-separated or repeated"),
                  out: Path = typer.Option(..., help="JSONL file to write"),
                  today: str = typer.Option(None, help="YYYY-MM-DD (default: today)"),
                  port: int = typer.Option(8700, help="offline sites port"),
                  infeasible_rate: float = typer.Option(0.03, help="share made infeasible on purpose"),
                  variants: int = typer.Option(0, "--variants", help="also draw tasks on N generated sites "
                                                                     "(rollwright sites serve --variants N)"),
                  variant_seed: int = typer.Option(0, "--variant-seed", help="seed of the generated sites")) -> None:
        """Generate training tasks for the offline web, with ground-truth constraints.

        --sites takes 'all', site names and variants:SEED:N, comma-separated or repeated; --variants N
        --variant-seed S adds N generated sites to them.

        Example: rollwright tasks generate --sites all --n 10000 --seed 1 --out train_tasks.jsonl
        Example: rollwright tasks generate --n 2000 --variants 50 --variant-seed 7 --out variant_tasks.jsonl
        """
        from rich.progress import Progress

        from rollwright.cli_lists import split_list
        from tasks.files import write_task_file
        from tasks.generator import generate

        if not 0 <= infeasible_rate <= 1:
            _fail("--infeasible-rate must be between 0 and 1")
        t0 = time.perf_counter()
        try:
            with Progress(transient=True) as bar:
                job = bar.add_task("drawing tasks", total=n)
                tasks = generate(n, seed=seed, today=_date(today), sites=split_list(sites), port=port,
                                 infeasible_rate=infeasible_rate, progress=lambda k: bar.advance(job, k),
                                 variants=variants, variant_seed=variant_seed)
        except TaskError as e:
            _fail(str(e))
        write_task_file(out, tasks)
        bad = sum(not t.feasible for t in tasks)
        typer.echo(f"wrote {len(tasks)} tasks to {out} in {time.perf_counter() - t0:.1f}s: {_means(tasks)}; "
                   f"{bad} infeasible (flagged)")

    @sub.command("refresh-dates")
    def refresh_dates(file: Path = typer.Argument(..., help="task file (.jsonl/.json, ours or WebVoyager's)"),
                      today: str = typer.Option(None, help="YYYY-MM-DD (default: today)"),
                      out: Path = typer.Option(None, help="write here instead of replacing FILE")) -> None:
        """Move past dates 1-4 months after today, keeping stay lengths and order.

        Example: rollwright tasks refresh-dates my_tasks.jsonl --today 2027-01-10
        """
        from tasks.files import load_task_file, write_task_file
        from tasks.refresh import refresh_tasks

        try:
            tasks = load_task_file(file)
        except TaskError as e:
            _fail(str(e))
        from tasks.webvoyager import is_webvoyager_layout, write_webvoyager_file

        fresh, moved = refresh_tasks(tasks, _date(today) or dt.date.today())
        target = out or file
        if is_webvoyager_layout(file) and all(t.source == "webvoyager" for t in fresh):
            write_webvoyager_file(target, fresh)  # keep WebVoyager's own layout
        else:
            write_task_file(target, fresh)
        typer.echo(f"{moved} of {len(tasks)} tasks had past dates and were moved; wrote {target}")

    @sub.command("llm-generate")
    def llm_generate_(site: str = typer.Option(..., help="a website URL, one of the 20 benchmark names, or 'all'"),
                      llm_url: str = typer.Option(..., help="OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1"),
                      llm_model: str = typer.Option(..., help="model name the server serves"),
                      per_difficulty: int = typer.Option(3, help="tasks wanted per difficulty"),
                      out: Path = typer.Option(..., help="JSONL file; tasks already in it count as already made"),
                      today: str = typer.Option(None, help="YYYY-MM-DD (default: today)"),
                      rounds: int = typer.Option(3, help="requests per site at most"),
                      examples: Path = typer.Option(None, help="task file whose intents (by difficulty) are the "
                                                              "few-shot examples; default: built-in seed tasks")) -> None:
        """Write new tasks for real websites with an LLM (stage 1 of the method).

        Example: rollwright tasks llm-generate --site https://www.kayak.com/ --llm-url http://127.0.0.1:8000/v1
        --llm-model meta-llama/Llama-3.3-70B-Instruct --out real_tasks.jsonl
        """
        import asyncio

        from policies.client import ChatClient
        from policies.errors import PolicyError
        from tasks.llm_run import run_llm_generation

        day = _date(today) or dt.date.today()

        async def generate() -> str:
            async with ChatClient(llm_url, model=llm_model, max_retries=2) as client:
                return await run_llm_generation(site, client, per_difficulty, out, day, rounds, examples,
                                                llm_url=llm_url, client_errors=(PolicyError,))

        try:
            summary = asyncio.run(generate())
        except TaskError as e:
            _fail(str(e))
        typer.echo(summary)

    app.add_typer(sub, name="tasks")
