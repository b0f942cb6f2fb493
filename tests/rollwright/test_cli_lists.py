"""Every list option reads a repeated flag, commas, or both as one list (rollwright.cli_lists).

Each case stops the command at the first function it hands the list to (patched to record its
arguments and raise), so nothing heavy starts: no Ray, no browser, no model. A case runs the
command three ways, comma form, repeated form, and repeated with a duplicate, and the recorded
lists must match; an option turned back into a single string keeps only its last repeat and fails.
A last test walks the assembled CLI so a new list option cannot go untested.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

from rollwright.cli import app
from rollwright.cli_lists import joined, split_list


class _Stop(Exception):
    """Raised by a patched function once it has recorded what the command gave it."""


@dataclass(frozen=True)
class Case:
    command: tuple[str, ...]  # subcommand path, e.g. ("tasks", "generate")
    option: str
    items: tuple[str, str]  # two values; the comma form joins them
    base: tuple[str, ...]  # the rest of the command line that gets it to the patched function
    patch: str  # "module:attribute" that receives the list
    read: Callable[[dict[str, Any]], Any]  # the list as the patched function saw it
    unique: bool = True  # names: a repeat is dropped; sizes (--judge-params) keep it


def _kw(name: str) -> Callable[[dict[str, Any]], Any]:
    return lambda rec: rec["kwargs"][name]


def _arg(i: int) -> Callable[[dict[str, Any]], Any]:
    return lambda rec: rec["args"][i]


def _cfg(field: str) -> Callable[[dict[str, Any]], Any]:  # collect: the validated CollectConfig
    return lambda rec: getattr(rec["result"], field)


HERE = "@/"  # in a case's command line: the test's tmp_path
COLLECT = ("--tasks", "generated:2:0", "--out", "@/run")
CASES = [
    Case(("collect",), "--judge", ("rule", "oracle"), COLLECT, "rollwright.config:load_config", _cfg("judges")),
    Case(("collect",), "--agree", ("rule", "oracle"), COLLECT, "rollwright.config:load_config", _cfg("agree")),
    Case(("collect",), "--live-allow", ("cdn.example.org", "*.img.example.org"), COLLECT,
         "rollwright.config:load_config", _cfg("live_allow")),
    Case(("collect",), "--live-resolve", ("a.example=127.0.0.1", "b.example=offline"), COLLECT,
         "rollwright.config:load_config", _cfg("live_resolve")),
    Case(("demo",), "--train-sites", ("staylane", "variants:7:3"), (), "actors.demo:run_demo", _kw("train_sites")),
    Case(("demo",), "--eval-sites", ("staylane", "skyscout"), (), "actors.demo:run_demo", _kw("eval_sites")),
    Case(("submit",), "--pip", ("rich", "httpx"), ("--no-wait",), "cluster.jobs:submit_job", _kw("pip")),
    Case(("judge",), "--judge", ("rule", "oracle"), ("@/run",), "judge.runs:judge_run",
         _arg(1)),
    Case(("curate",), "--agree", ("rule", "oracle"), ("@/run",), "judge.runs:curate_run",
         _kw("agree")),
    Case(("eval",), "--judge", ("rule", "oracle"), ("--base-model", "m", "--out", "o"), "actors.evaluate:run_eval",
         _kw("judges")),
    Case(("eval",), "--eval-sites", ("staylane", "variants:11:2"), ("--base-model", "m", "--out", "o"),
         "actors.evaluate:run_eval", _kw("eval_sites")),
    Case(("eval",), "--train-sites", ("staylane", "variants:7:3"), ("--base-model", "m", "--out", "o"),
         "actors.evaluate:run_eval", _kw("train_sites")),
    Case(("tasks", "generate"), "--sites", ("staylane", "skyscout"), ("--n", "2", "--out", "@/t.jsonl"),
         "tasks.generator:generate", _kw("sites")),
    Case(("train",), "--lora-modules", ("q_proj", "v_proj"), ("@/run", "--base-model", "m", "--out", "o"),
         "train.config:TrainConfig", _kw("lora_modules")),
    Case(("experiment",), "--students", ("partial", "all"), ("datasets", "--out", "@/exp"),
         "report.experiments:run_experiment", _kw("students")),
    Case(("experiment",), "--lora-modules", ("q_proj", "v_proj"), ("datasets", "--out", "@/exp"),
         "report.experiments:run_experiment", _kw("lora_modules")),
    Case(("plan",), "--judge-params", ("70e9", "27e9"), ("--trajectories", "10", "--gpus", "8",
                                                         "--teacher-params", "70e9"),
         "cluster.plan:PlanInput", _kw("judge_params"), unique=False),
]
# options that are repeatable but whose values are specs that may hold commas themselves (URL,URL),
# so a repeat adds one whole spec and commas are not split
REPEAT_ONLY = {(("experiment",), "--teacher")}


def _record(monkeypatch: pytest.MonkeyPatch, target: str) -> dict[str, Any]:
    """Patch `target` once per test; each call overwrites what the last one recorded."""
    import importlib

    module_name, attr = target.split(":")
    module = importlib.import_module(module_name)
    real = getattr(module, attr)
    rec: dict[str, Any] = {}

    def fake(*args: Any, **kwargs: Any) -> Any:
        rec.clear()
        rec.update(args=args, kwargs=kwargs)
        if target == "rollwright.config:load_config":  # keep the validation: the config's list is what counts
            rec["result"] = real(*args, **kwargs)
        raise _Stop

    monkeypatch.setattr(module, attr, fake)
    if target == "actors.demo:run_demo":  # demo quiets Ray's environment first; not this test's business
        monkeypatch.setattr("actors.runtime.quiet_env", lambda: None)
    return rec


def _invoke(rec: dict[str, Any], case: Case, flags: list[str], where: Path) -> Any:
    extra = ["--", "true"] if case.command == ("submit",) else []
    base = [str(where / x[len(HERE):]) if x.startswith(HERE) else x for x in case.base]
    rec.clear()
    result = CliRunner().invoke(app, [*case.command, *flags, *base, *extra])
    assert isinstance(result.exception, _Stop), (result.output, result.exception)
    return case.read(rec)


def _flat(value: Any) -> Any:
    """Site sets reach run_demo and run_eval as spec strings, the rest as lists or a dict."""
    return split_list(value) if isinstance(value, str) else value


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{' '.join(c.command)} {c.option}")
def test_repeated_flags_give_the_comma_list(monkeypatch, tmp_path, case):
    a, b = case.items
    rec = _record(monkeypatch, case.patch)
    comma = _invoke(rec, case, [case.option, f"{a},{b}"], tmp_path)
    repeated = _invoke(rec, case, [case.option, a, case.option, b], tmp_path)
    mixed = _invoke(rec, case, [case.option, f"{a},{b}", case.option, a], tmp_path)
    expected = {x.split("=")[0]: x.split("=")[1] for x in (a, b)} if case.option == "--live-resolve" else [a, b]
    if case.patch == "cluster.plan:PlanInput":
        expected = [float(a), float(b)]
    assert _flat(comma) == expected
    assert _flat(repeated) == expected
    assert _flat(mixed) == (expected if case.unique else [*expected, float(a)])


def test_split_list_flattens_strips_and_keeps_first_order():
    assert split_list(["rule, oracle", "rule", "", " llm "]) == ["rule", "oracle", "llm"]
    assert split_list("a,,b") == ["a", "b"] and split_list(None) == []
    assert split_list(["7", "7,8"], unique=False) == ["7", "7", "8"]
    assert joined(["staylane", "skyscout,staylane"]) == "staylane,skyscout" and joined([]) is None


def _commands(group: Any, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any]]:
    """(subcommand path, command) for every leaf command; Typer ships its own click, so no isinstance."""
    out = []
    for name, cmd in group.commands.items():
        if hasattr(cmd, "commands"):
            out += _commands(cmd, (*path, name))
        else:
            out.append(((*path, name), cmd))
    return out


def _options() -> list[tuple[str, str, Any]]:
    return [(" ".join(path), max(p.opts, key=len), p) for path, cmd in _commands(typer.main.get_command(app))
            for p in cmd.params if p.param_type_name == "option"]


def test_every_list_option_is_covered():
    """A list option is one that takes several values (multiple) or says it takes commas."""
    found = {(cmd, opt) for cmd, opt, p in _options() if p.multiple or "comma" in (p.help or "")}
    covered = {(" ".join(c.command), c.option) for c in CASES} | {(" ".join(c), o) for c, o in REPEAT_ONLY}
    assert found == covered
    single = [(cmd, opt) for cmd, opt, p in _options() if "comma" in (p.help or "") and not p.multiple]
    assert not single, f"comma-separated but not repeatable: {single}"
