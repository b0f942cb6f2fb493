"""`rollwright collect | demo | submit`: the pipeline's commands (`report` is report/cli.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import typer


def _fail(msg: str, code: int = 2) -> None:
    typer.echo(f"rollwright: {msg}", err=True)
    raise typer.Exit(code=code)


def _run_guarded(fn: Any, *a: Any, **kw: Any) -> Any:
    """Known errors become one clear line; nothing already committed is lost (the sink flushed)."""
    from actors.errors import PipelineError
    from cluster.errors import ClusterError
    from rollwright.config import ConfigError

    try:
        return fn(*a, **kw)
    except (ConfigError, PipelineError, ClusterError, FileNotFoundError) as e:
        _fail(str(getattr(e, "cause", None) or e))  # an actor's error arrives wrapped by Ray: show the cause
    except KeyboardInterrupt:
        _fail("interrupted; what was committed stays committed (rerun with --resume)", 130)
    except Exception as e:  # dependency errors (bad task file, unreachable server): one line, not a traceback
        cause = getattr(e, "cause", None)
        if type(e).__name__.startswith("RayTaskError") and isinstance(cause, Exception):
            e = cause  # an actor raised it: report the actor's error, not Ray's wrapper
        if isinstance(e, (PipelineError, ConfigError)):
            _fail(str(e))
        if type(e).__module__.split(".")[0] in {"tasks", "sites", "policies", "judge", "webenv", "train",
                                                 "rollwright", "actors", "cluster", "pydantic"}:
            _fail(f"{type(e).__name__}: {e}".splitlines()[0])
        raise


def print_collect(out: dict[str, Any]) -> None:
    st = out.get("statuses", {})
    lines = [f"run        {out.get('out')}",
             f"episodes   {out['episodes']} this run ({out.get('skipped_resume', 0)} skipped as committed), "
             f"{out.get('total_committed', out['committed'])} committed in total",
             f"steps      {out['steps']}  ({out['steps_per_s']}/s over {out['wall_s']}s)",
             "status     " + ", ".join(f"{k} {v}" for k, v in sorted(st.items())) if st else "status     -"]
    for name, j in out.get("judges", {}).items():
        lines.append(f"judge {name:<5} SR {j['sr']:.3f}  CSR {j['csr']:.3f}  (n={j['n']})")
    if out.get("live"):
        from judge.crossjudge import agreement_lines

        lines += agreement_lines(out.get("agreement") or {}) or ["agree      - (judges are compared when two or more ran)"]
    if out.get("examples") or out.get("curation_errors"):
        lines.append(f"examples   {out.get('examples', 0)}")
    if out.get("curation_errors"):
        lines.append(f"curation   {out['curation_errors']} trajectories failed to curate "
                     "(their records' `curation_error` says why)")
    if out.get("crashes") or out.get("actor_retries"):
        lines.append(f"faults     browser crashes {out['crashes']}, actor retries {out['actor_retries']}")
    from actors.run_stats import politeness_line

    if politeness_line(out):
        lines.append(politeness_line(out))
    typer.echo("\n".join(lines))


def register(app: typer.Typer) -> None:
    @app.command("collect")
    def collect(
        tasks: Optional[str] = typer.Option(None, "--tasks", help="bookingarena-local, generated:N:SEED, a task file; "
                                            "with --live: webvoyager, realweb or a task file"),
        policy: Optional[str] = typer.Option(None, "--policy", help="scripted | llm | student | module:factory"),
        teacher: Optional[str] = typer.Option(None, "--teacher", help="URL[,URL...], vllm:MODEL or hf:PATH"),
        model: Optional[str] = typer.Option(None, "--model", help="model name sent to the LLM server"),
        episodes_per_task: Optional[int] = typer.Option(None, "--episodes-per-task", help="episodes per task (1)"),
        max_steps: Optional[int] = typer.Option(None, "--max-steps", help="steps per episode (30)"),
        screenshots: Optional[str] = typer.Option(None, "--screenshots", help="none | final | all"),
        concurrency: Optional[int] = typer.Option(None, "--concurrency", help="episodes in flight (4)"),
        per_pool: Optional[int] = typer.Option(None, "--per-pool", help="episodes per Chromium (8)"),
        pools: Optional[int] = typer.Option(None, "--pools", help="browser-pool actors"),
        address: Optional[str] = typer.Option(None, "--address", help="Ray address (default: local Ray)"),
        sites: Optional[str] = typer.Option(None, "--sites", help="running offline sites, http://127.0.0.1:PORT"),
        judge: Optional[list[str]] = typer.Option(None, "--judge", help="streaming judges, comma-separated or "
                                                  "repeated, e.g. rule,oracle; live: rule,llm,vlm,webvoyager"),
        judge_llm: Optional[str] = typer.Option(None, "--judge-llm", help="llm/vlm judges' model: teacher, "
                                                 "URL[,URL...], vllm:MODEL[;tp=N] or hf:PATH"),
        curate: bool = typer.Option(False, "--curate", help="curate examples while collecting (needs --judge)"),
        agree: Optional[list[str]] = typer.Option(None, "--agree", help="judges that must agree, comma-separated or "
                                                  "repeated (default: all judges)"),
        limit: Optional[int] = typer.Option(None, "--limit", help="only the first N tasks"),
        today: Optional[str] = typer.Option(None, "--today", help="ISO date treated as today"),
        bot_rate: Optional[float] = typer.Option(None, "--bot-rate", help="bot-check rate of started sites"),
        out: Optional[str] = typer.Option(None, "--out", help="run folder (local path or s3://, gs://)"),
        resume: bool = typer.Option(False, "--resume", help="skip episodes already committed in OUT"),
        progress: Optional[str] = typer.Option(None, "--progress", help="auto | bar | lines | off"),
        live: bool = typer.Option(False, "--live", help="start URLs on the open web: no oracle, a safe proxy per "
                                  "browser pool, politeness on, judges compared with each other"),
        live_resolve: Optional[list[str]] = typer.Option(None, "--live-resolve", help="tests and private mirrors "
                                                         "only: NAME=IP or NAME=IP:PORT, comma-separated or "
                                                         "repeated (NAME=offline: the offline sites), resolved in "
                                                         "the proxy"),
        live_allow: Optional[list[str]] = typer.Option(None, "--live-allow", help="more host patterns a live run "
                                                       "may load, comma-separated or repeated (e.g. a site's CDN)"),
        webvoyager_k: Optional[int] = typer.Option(None, "--webvoyager-k", help="screenshots the webvoyager judge "
                                                   "sees (15)"),
        reference_answers: Optional[str] = typer.Option(None, "--reference-answers", help="reference answers for "
                                                        "the webvoyager judge (WebVoyager's reference_answer.json)"),
        config: Optional[Path] = typer.Option(None, "--config", help="YAML file (flags override it)"),
    ) -> None:
        """Collect trajectories on Ray: browser pools, optional streaming judges and curation, parquet sink.

        Example: rollwright collect --tasks generated:20:0 --policy scripted --judge rule,oracle --curate --out runs/a
        Example: rollwright collect --tasks webvoyager --live --policy llm --teacher vllm:MODEL --judge llm,vlm,webvoyager --judge-llm http://HOST:8001/v1 --out runs/wv
        """
        from rollwright.config import load_config

        overrides = dict(tasks=tasks, policy=policy, teacher=teacher, model=model,
                         episodes_per_task=episodes_per_task, max_steps=max_steps, screenshots=screenshots,
                         concurrency=concurrency, per_pool=per_pool, pools=pools, address=address, sites=sites,
                         judges=judge or None, judge_llm=judge_llm, curate=curate or None, agree=agree or None,
                         limit=limit, today=today, bot_rate=bot_rate, out=out, resume=resume or None,
                         progress=progress, live=live or None, live_resolve=live_resolve or None,
                         live_allow=live_allow or None)
        wv = {k: v for k, v in (("k", webvoyager_k), ("answers", reference_answers)) if v is not None}
        if wv:
            overrides["webvoyager_judge"] = wv
        cfg = _run_guarded(load_config, config, overrides)
        if cfg.curate and not cfg.judges:
            _fail("--curate needs --judge (e.g. --judge rule,oracle)")
        from actors.pipeline import collect as run_collect

        summary = _run_guarded(run_collect, cfg)
        print_collect(summary)
        if summary.get("episodes", 0) and summary["statuses"].get("error", 0) == summary["episodes"]:
            _fail("every episode ended in error; see the trajectories' `error` field", 1)

    @app.command("demo")
    def demo(
        out: Optional[str] = typer.Option(None, "--out", help="run folder (default: a fresh folder under runs/)"),
        tasks: int = typer.Option(12, "--tasks", help="generated training tasks to collect on"),
        concurrency: int = typer.Option(4, "--concurrency", help="episodes in flight"),
        train: bool = typer.Option(True, "--train/--no-train", help="train and evaluate the student when available"),
        eval_tasks: int = typer.Option(4, "--eval-tasks", help="tasks the student is evaluated on"),
        train_sites: list[str] = typer.Option(["all"], "--train-sites", help="sites the training tasks are drawn "
                                              "on: names, variants:SEED:N or all (the 20 hand-made), "
                                              "comma-separated or repeated"),
        eval_sites: list[str] = typer.Option(["bookingarena-local"], "--eval-sites", help="sites the student is "
                                             "tested on: bookingarena-local (the 20 hand-made), names or "
                                             "variants:SEED:N, comma-separated or repeated"),
    ) -> None:
        """The whole loop on this machine: offline sites, local Ray, scripted teacher, judges, curation, student.

        Example: rollwright demo --out runs/demo
        Example: rollwright demo --train-sites variants:7:20 --eval-sites bookingarena-local --out runs/unseen
        """
        from actors.demo import run_demo
        from actors.runtime import quiet_env
        from actors.site_sets import parse_site_set
        from rollwright.cli_lists import joined

        train_set, eval_set = joined(train_sites) or "", joined(eval_sites) or ""  # site sets are spec strings
        for value in (train_set, eval_set):  # one clear line before Ray, Chromium or a model start
            _run_guarded(parse_site_set, value)
        quiet_env()
        from report.build import report_line

        _run_guarded(run_demo, out=out, n_tasks=tasks, concurrency=concurrency, train=train, eval_tasks=eval_tasks,
                     train_sites=train_set, eval_sites=eval_set, report=report_line)

    @app.command("submit", context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
    def submit(
        ctx: typer.Context,
        address: str = typer.Option("http://127.0.0.1:8265", "--address", help="Ray dashboard / Jobs API address"),
        working_dir: Path = typer.Option(Path("."), "--working-dir", help="uploaded as the job's working_dir"),
        pip: Optional[list[str]] = typer.Option(None, "--pip", help="extra pip packages for the job, "
                                                "comma-separated or repeated"),
        wait: bool = typer.Option(True, "--wait/--no-wait", help="follow the job's logs until it ends"),
        timeout: float = typer.Option(3600, "--timeout", help="seconds to wait for the job"),
    ) -> None:
        """Submit a rollwright command to a Ray cluster through the Jobs API (runtime_env: working_dir, pip).

        Example: rollwright submit --address http://HEAD:8265 -- rollwright collect --tasks generated:50:0 --out /data/r1
        """
        entry = list(ctx.args)
        if not entry:
            _fail("give the command after --, e.g. rollwright submit -- rollwright collect ...")
        from cluster.jobs import submit_job
        from rollwright.cli_lists import split_list

        result = _run_guarded(submit_job, address, entry, working_dir=str(working_dir),
                              pip=split_list(pip), wait=wait, timeout_s=timeout)
        typer.echo(f"job {result['job_id']}: {result['status']}")
        if wait and result["status"] != "SUCCEEDED":
            raise typer.Exit(code=1)
