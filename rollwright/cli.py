"""The `rollwright` command. Each package registers its own commands, so this
file only assembles them; heavy imports (ray, torch, playwright) stay inside
the command functions, so `rollwright --help` starts fast."""

from __future__ import annotations

import importlib

import typer

app = typer.Typer(
    name="rollwright",
    help="Web-agent training data at scale: collect, judge (CSR), curate, train, evaluate.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

# command modules, each with `register(app)`; order is the order in --help (eval, built on the
# pipeline, comes from actors but sits after train).
COMMAND_MODULES = ["sites.cli", "tasks.cli", "actors.cli", "judge.cli", "train.cli", "actors.eval_cli",
                   "report.cli", "rollwright.bench_cli", "cluster.plan_cli", "rollwright.model_cli"]


def _assemble() -> None:
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(app)


_assemble()


def main() -> None:
    app()
