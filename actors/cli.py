"""`rollwright collect | demo | submit | report` (placeholders until the pipeline issue builds them)."""

from __future__ import annotations

import typer

from rollwright.notbuilt import not_built


def register(app: typer.Typer) -> None:
    @app.command("collect")
    def collect() -> None:
        """Not built yet: the Ray pipeline issue."""
        not_built("collect", "the Ray pipeline issue")

    @app.command("demo")
    def demo() -> None:
        """Not built yet: the Ray pipeline issue."""
        not_built("demo", "the Ray pipeline issue")

    @app.command("submit")
    def submit() -> None:
        """Not built yet: the Ray pipeline issue."""
        not_built("submit", "the Ray pipeline issue")
