"""`rollwright sites ...` commands (placeholder until issue builds them)."""

from __future__ import annotations

import typer

from rollwright.notbuilt import not_built


def register(app: typer.Typer) -> None:
    sub = typer.Typer(help="sites commands (not built yet)", no_args_is_help=True)

    @sub.command("list")
    def _list() -> None:
        """Not built yet."""
        not_built("sites", "the offline-web issue")

    app.add_typer(sub, name="sites")
