"""Commands whose feature is not built yet say so, exit non-zero, and do nothing else."""

from __future__ import annotations

import typer


def not_built(feature: str, issue: str) -> None:
    typer.echo(f"rollwright: {feature} is not built yet ({issue}).", err=True)
    raise typer.Exit(code=3)
