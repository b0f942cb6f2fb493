"""`rollwright bench`: runs the benchmarks in bench/ (the same as `make bench`)."""

from __future__ import annotations

import subprocess
import sys

import typer


def register(app: typer.Typer) -> None:
    @app.command("bench")
    def bench(names: list[str] = typer.Argument(None, help="benchmarks to run (default: all), e.g. env sites")) -> None:
        """Run benchmarks; each prints ratios measured side by side and updates bench/RESULTS.md.

        Example: rollwright bench env
        """
        cmd = [sys.executable, "-m", "bench", *(names or [])]
        raise typer.Exit(subprocess.call(cmd))
