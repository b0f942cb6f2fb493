"""MkDocs hook: the reference pages are written from the code at build time, so they cannot drift.

A page asks for a generated block with a marker line:

    <!-- generated: cli -->       every `rollwright` command, walked from the Typer app
    <!-- generated: config -->    every key of the collect config file, from rollwright.config's models

The CLI block uses the same help records `--help` prints (Typer's own `get_help_record`), so a
flag, a default or a help text changed in code changes the page on the next build. The Python API
pages use mkdocstrings (`::: module`) instead.
"""

from __future__ import annotations

import sys
import typing
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
MARKERS = {"<!-- generated: cli -->": "cli", "<!-- generated: config -->": "config"}


def on_config(config: Any) -> Any:
    if str(ROOT) not in sys.path:  # the packages are imported from the checkout, installed or not
        sys.path.insert(0, str(ROOT))
    return config


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    for marker, what in MARKERS.items():
        if marker in markdown:
            markdown = markdown.replace(marker, cli_reference() if what == "cli" else config_reference())
    return markdown


# ---------------------------------------------------------------- CLI

def _literal(text: str) -> str:
    """Help texts are plain words, not Markdown: `URL[,URL...][;model=NAME]` must stay brackets, not be read as
    a reference-style link (mkdocs_autorefs fails the strict build on such a target). Code spans keep theirs."""
    parts = text.split("`")
    return "`".join(p if i % 2 else p.replace("[", "\\[").replace("]", "\\]") for i, p in enumerate(parts))


def _cell(text: Any) -> str:
    return _literal(" ".join(str(text).split()).replace("|", "\\|")) if text not in (None, "") else ""


def _split_help(help_text: str) -> tuple[str, list[str]]:
    """A command's docstring as (prose, example command lines)."""
    prose, examples = [], []
    for para in (help_text or "").strip().split("\n\n"):
        line = " ".join(para.split())
        if line.startswith("Example:"):
            examples.append(line.removeprefix("Example:").strip())
        elif line:
            prose.append(line)
    return "\n\n".join(prose), examples


def _commands(group: Any, ctx: Any, path: list[str]):
    """(path, command, context) for every command under `group`, in --help order, groups first."""
    for name in group.list_commands(ctx):
        cmd = group.get_command(ctx, name)
        if cmd is None or getattr(cmd, "hidden", False):
            continue
        sub = cmd.context_class(cmd, info_name=name, parent=ctx)
        yield [*path, name], cmd, sub
        if hasattr(cmd, "list_commands"):
            yield from _commands(cmd, sub, [*path, name])


def _param_rows(cmd: Any, ctx: Any) -> list[str]:
    rows = []
    for p in cmd.params:
        if getattr(p, "hidden", False):
            continue
        if type(p).__name__.endswith("Argument"):
            label = f"`{(p.metavar or p.name).upper()}`" + ("" if p.required else " (optional)")
            help_text = p.help or ""
        else:
            record = p.get_help_record(ctx)
            if record is None:
                continue
            label, help_text = f"`{record[0]}`", record[1]
        if p.required:
            help_text = f"**required**. {help_text}"
        rows.append(f"| {label} | {_cell(help_text)} |")
    return rows


def cli_reference() -> str:
    import typer.main

    from rollwright.cli import app

    root = typer.main.get_command(app)
    ctx = root.context_class(root, info_name="rollwright")
    out = [_cell(root.help), ""]
    for path, cmd, sub in _commands(root, ctx, ["rollwright"]):
        title = " ".join(path)
        prose, examples = _split_help(cmd.help or "")
        out += [f"## `{title}`", "", _literal(prose), ""]
        if hasattr(cmd, "list_commands"):
            names = [n for n in cmd.list_commands(sub) if not getattr(cmd.get_command(sub, n), "hidden", False)]
            out += ["Commands: " + ", ".join(f"[`{n}`](#{_anchor(title + ' ' + n)})" for n in names), ""]
            continue
        out += ["```text", cmd.get_usage(sub).strip(), "```", ""]
        for ex in examples:
            out += ["Example:", "", "```bash", ex, "```", ""]
        rows = _param_rows(cmd, sub)
        if rows:
            out += ["| argument / option | meaning |", "|---|---|", *rows, ""]
    return "\n".join(out)


def _anchor(title: str) -> str:
    """The id MkDocs' toc gives a heading `## \\`rollwright x y\\``."""
    return "-".join(title.lower().replace("`", "").split())


# ---------------------------------------------------------------- config

def _type_name(annotation: Any) -> str:
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return " \\| ".join(f"`{a}`" for a in typing.get_args(annotation))
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        return " or ".join(_type_name(a) for a in typing.get_args(annotation) if a is not type(None)) + " (optional)"
    if origin is not None:
        args = ", ".join(_type_name(a) for a in typing.get_args(annotation))
        return f"{getattr(origin, '__name__', str(origin))}[{args}]"
    return getattr(annotation, "__name__", str(annotation))


def _default(field: Any) -> str:
    if field.is_required():
        return "**required**"
    value = field.default_factory() if field.default_factory is not None else field.default
    if value is None:
        return "none"
    if value == {} or value == []:
        return "empty"
    return f"`{value}`"


def _section(model: Any, prefix: str) -> tuple[list[str], list[tuple[str, Any]]]:
    from pydantic import BaseModel

    rows, nested = [], []
    for name, field in model.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            nested.append((f"{prefix}{name}.", ann))
            continue
        rows.append(f"| `{prefix}{name}` | {_type_name(ann)} | {_default(field)} | {_cell(field.description)} |")
    return rows, nested


def config_reference() -> str:
    from rollwright.config import CollectConfig

    out = []
    todo: list[tuple[str, Any, str]] = [("", CollectConfig, "collect")]
    while todo:
        prefix, model, title = todo.pop(0)
        rows, nested = _section(model, prefix)
        doc = _cell(model.__doc__) if model.__doc__ and "BaseModel" not in model.__doc__ else ""
        out += [f"## `{title}`", "", doc, "", "| key | type | default | meaning |", "|---|---|---|---|", *rows, ""]
        todo += [(p, m, p.rstrip(".")) for p, m in nested]
    return "\n".join(out)
