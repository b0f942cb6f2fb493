"""`rollwright train | eval` (placeholders until the distillation issue builds them)."""

from __future__ import annotations

import typer

from rollwright.notbuilt import not_built


def register(app: typer.Typer) -> None:
    @app.command("train")
    def train() -> None:
        """Not built yet: the distillation issue."""
        not_built("train", "the distillation issue")

    @app.command("eval")
    def eval_() -> None:
        """Not built yet: the distillation issue."""
        not_built("eval", "the distillation issue")
