"""`rollwright judge | curate` (placeholders until the judge issue builds them)."""

from __future__ import annotations

import typer

from rollwright.notbuilt import not_built


def register(app: typer.Typer) -> None:
    @app.command("judge")
    def judge() -> None:
        """Not built yet: the judge issue."""
        not_built("judge", "the judge issue")

    @app.command("curate")
    def curate() -> None:
        """Not built yet: the judge issue."""
        not_built("curate", "the judge issue")
