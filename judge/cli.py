"""`rollwright judge` and `rollwright curate`: thin Typer wrappers over `judge.runs`."""

from __future__ import annotations

import asyncio
from typing import Optional

import typer


def _fail(msg: str) -> None:
    typer.echo(f"rollwright: {msg}", err=True)
    raise typer.Exit(code=2)


def _progress(total: int, label: str):
    from rich.progress import Progress

    p = Progress(transient=True)
    task = p.add_task(label, total=total or None)
    return p, (lambda n: p.advance(task, n))


def _count(run: str) -> int:
    try:
        from rollwright.store import RunStore

        return sum(1 for _ in RunStore(run).shards("trajectories")) and RunStore(run).read_table(
            "trajectories", columns=["traj_id"]).num_rows
    except Exception:  # noqa: BLE001 - only sizes the progress bar
        return 0


def register(app: typer.Typer) -> None:
    @app.command("judge")
    def judge(
        run: str = typer.Argument(..., help="run folder (local path or s3://...) with trajectories/"),
        judge: list[str] = typer.Option(["rule"], "--judge", "-j", help="rule, oracle, llm, vlm, webvoyager; "
                                        "comma-separated or repeated for several"),
        llm_url: Optional[str] = typer.Option(None, help="OpenAI-compatible base URL for llm/vlm judges and --extract"),
        llm_model: Optional[str] = typer.Option(None, help="model name on that server"),
        inputs: Optional[str] = typer.Option(None, help="what llm/vlm judges see: tree+url (llm default), screenshot, "
                                             "screenshot+url (vlm default), screenshot+url+history"),
        extract: bool = typer.Option(False, "--extract", help="also measure LLM constraint extraction against the "
                                     "tasks' ground-truth constraints"),
        batch: int = typer.Option(16, help="trajectories per verdict shard"),
        concurrency: int = typer.Option(16, help="judge calls in flight"),
        retries: int = typer.Option(2, help="re-asks of an LLM judge whose answer is unreadable"),
        webvoyager_k: int = typer.Option(15, "--webvoyager-k", help="screenshots the webvoyager judge sees: the "
                                         "last k of each trajectory (15 in WebVoyager's evaluation)"),
        reference_answers: Optional[str] = typer.Option(None, "--reference-answers", help="reference answers for "
                                                        "the webvoyager judge: WebVoyager's reference_answer.json "
                                                        "or {task_id: answer}"),
    ) -> None:
        """Judge every step of every trajectory in RUN (per-step CSR); resumable; writes RUN/verdicts.

        Example: rollwright judge runs/demo --judge rule --judge oracle
        Example: rollwright judge runs/live --judge rule --judge webvoyager --llm-url http://127.0.0.1:8000/v1 --llm-model M
        """
        from judge.errors import JudgeError
        from judge.runs import judge_run
        from judge.tables import print_tables
        from rollwright.cli_lists import split_list

        if batch < 1 or concurrency < 1 or retries < 0 or webvoyager_k < 1:
            _fail("--batch, --concurrency and --webvoyager-k must be >= 1, --retries >= 0")
        judges = split_list(judge)
        if not judges:
            _fail("--judge names no judge (rule, oracle, llm, vlm, webvoyager)")
        p, tick = _progress(_count(run), "judging")
        try:
            with p:
                summary = asyncio.run(judge_run(run, judges, llm_url=llm_url, llm_model=llm_model, inputs=inputs,
                                                extract=extract, batch=batch, concurrency=concurrency,
                                                retries=retries, progress=tick,
                                                webvoyager={"k": webvoyager_k, "answers": reference_answers}))
        except (JudgeError, ValueError, OSError) as e:
            _fail(str(e))
        print_tables(summary)
        tr = summary["this_run"]
        typer.echo(f"judged {tr.get('judged', 0)} (trajectory, judge) pairs, skipped {tr.get('skipped', 0)} already "
                   f"judged; cache hits {tr['cache_hits']}; summary in {run}/summary.json")
        if "extraction" in summary:
            a = summary["extraction"]["all"]
            typer.echo(f"extraction over {summary['extraction']['tasks']} tasks: precision {a['precision']}, "
                       f"recall {a['recall']}")

    @app.command("curate")
    def curate(
        run: str = typer.Argument(..., help="run folder with trajectories/ and verdicts/"),
        agree: Optional[list[str]] = typer.Option(None, help="judges that must agree, comma-separated or repeated "
                                                  "(e.g. rule,llm); default: every judge in the run except the "
                                                  "oracle"),
        dataset: str = typer.Option("partial", help="partial (curated prefixes), success (successes only), all"),
        relabel: str = typer.Option("template", help="hindsight relabeller: template (offline default) or llm"),
        llm_url: Optional[str] = typer.Option(None, help="server for --relabel llm"),
        llm_model: Optional[str] = typer.Option(None, help="model for --relabel llm"),
    ) -> None:
        """Turn judged trajectories into training examples (RUN/examples); resumable.

        Example: rollwright curate runs/demo --agree rule,oracle --dataset partial
        """
        from judge.errors import JudgeError
        from judge.runs import curate_run
        from rollwright.cli_lists import split_list

        chosen = split_list(agree) or None
        p, tick = _progress(_count(run), "curating")
        try:
            with p:
                s = asyncio.run(curate_run(run, agree=chosen, dataset=dataset, relabel=relabel, llm_url=llm_url,
                                           llm_model=llm_model, progress=tick))
        except (JudgeError, ValueError, OSError) as e:
            _fail(str(e))
        rate = s["agreement_rate"]
        typer.echo(f"curated {s.get('curated', 0)} trajectories ({s.get('skipped', 0)} already done) into "
                   f"'{dataset}' with judges {'+'.join(s['agree']) or '-'}: kept {s.get('kept', 0)}, relabelled "
                   f"{s.get('relabelled', 0)}, {s.get('examples', 0)} examples"
                   + (f"; judges agree on {100 * rate:.1f}% of constraints" if rate is not None else ""))
        typer.echo(f"examples in {run}/examples: {s['examples_in_run']}")
