"""Imports run downward: train and cluster sit beside actors, under the CLI, and import neither.

The `rollwright` command assembles every package's commands (rollwright/cli.py); `eval` is built on
the pipeline (actors), so it is registered from there, not from train.

Across the whole tree, two rules from DESIGN.md are checked on the source (imports inside functions count,
as they run the same module code, only later): no module reaches, directly or round a loop, back to
itself, and no module imports a package above its own in LAYERS.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[2]
ABOVE = ("actors", "rollwright.cli")  # what train and cluster must not reach up to

# DESIGN.md's order, floor first; the command modules of every package (`cli`, `*_cli`) sit on top of
# them all, and the benchmarks above the CLI. `report` builds on the pipeline's summaries (actors.report).
LAYERS = (("rollwright",), ("webenv", "sites", "tasks"), ("policies", "judge"), ("actors", "train", "cluster"),
          ("report",), ("<cli>",), ("bench",))
RANK = {pkg: i for i, layer in enumerate(LAYERS) for pkg in layer}
# upward imports known and waiting on a file outside this change, each with the way out
KNOWN_UPWARD: dict[tuple[str, str], str] = {}


def imported_modules(package: str) -> list[tuple[str, str]]:
    """(file, module) for every import in a package, function-level ones included."""
    out = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                out += [(path.name, a.name) for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                out.append((path.name, node.module))
    return out


def module_graph(root: Path = ROOT) -> dict[str, dict[str, int]]:
    """module -> {project module it imports: line}, relative and function-level imports included.

    `from pkg import name` is an edge to `pkg.name` when that is a module, else to `pkg` (its `__init__`);
    a submodule's implicit import of its own package is left out, as it is no loop of ours."""
    files = {}
    for pkg in RANK:
        for path in (root / pkg).rglob("*.py") if pkg != "<cli>" else ():
            parts = list(path.relative_to(root).with_suffix("").parts)
            files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path

    def known(name: str) -> str | None:
        while name and name not in files:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, dict[str, int]] = {}
    for mod, path in files.items():
        here = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        edges = graph.setdefault(mod, {})
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = here.split(".")[: len(here.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in files else base for a in node.names]
            else:
                continue
            for t in targets:
                if (m := known(t)) and m != mod:
                    edges.setdefault(m, node.lineno)
    return graph


def import_cycles(graph: dict[str, dict[str, int]]) -> list[tuple[list[str], list[str]]]:
    """For each group of modules that reach each other (Tarjan's components): one loop through its first
    module (a -> ... -> a), and the whole group, which may hold more loops than the one named."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups: list[set[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = set()
            while (w := stack.pop()) != v:
                group.add(w)
            if group:
                groups.append(group | {v})

    for v in sorted(graph):
        if v not in index:
            visit(v)
    cycles = []
    for group in groups:  # a shortest way back to the group's first module, for a readable message
        start = min(group)
        paths, seen = [[start]], {start}
        while paths:
            path = paths.pop(0)
            nxt = sorted(w for w in graph[path[-1]] if w in group)
            if start in nxt:
                cycles.append((path + [start], sorted(group)))
                break
            for w in nxt:
                if w not in seen:
                    seen.add(w)
                    paths.append(path + [w])
    return cycles


def layer_of(module: str) -> int:
    last = module.rpartition(".")[2]
    if last == "cli" or last.endswith("_cli"):
        return RANK["<cli>"]
    return RANK[module.split(".")[0]]


def upward_imports(graph: dict[str, dict[str, int]]) -> list[str]:
    return [f"{m} (line {line}) imports {t}, a layer above it" for m, edges in sorted(graph.items())
            for t, line in edges.items() if layer_of(t) > layer_of(m) and (m, t) not in KNOWN_UPWARD]


def test_no_module_imports_itself_round_a_loop():
    cycles = import_cycles(module_graph())
    assert not cycles, "import loops: " + "; ".join(f"{' -> '.join(loop)} (of {len(group)} modules reaching "
                                                    f"each other: {', '.join(group)})" for loop, group in cycles)


def test_no_module_imports_a_package_above_it():
    graph = module_graph()
    assert not upward_imports(graph), "\n".join(upward_imports(graph))
    stale = [k for k in KNOWN_UPWARD if k[1] not in graph.get(k[0], {})]
    assert not stale, f"no longer imported, remove from KNOWN_UPWARD: {stale}"


def test_the_checks_see_a_loop_and_an_upward_import(tmp_path):
    for name, text in {"sites/__init__.py": "", "sites/a.py": "def f():\n    from sites import b\n",
                       "sites/b.py": "from .a import f\nfrom judge.x import y\n", "judge/__init__.py": "",
                       "judge/x.py": "y = 1\n"}.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_text(text)
    graph = module_graph(tmp_path)
    assert import_cycles(graph) == [(["sites.a", "sites.b", "sites.a"], ["sites.a", "sites.b"])]
    assert upward_imports(graph) == ["sites.b (line 2) imports judge.x, a layer above it"]


@pytest.mark.parametrize("package", ["train", "cluster"])
def test_imports_run_downward(package):
    upward = [(f, m) for f, m in imported_modules(package) if any(m == a or m.startswith(a + ".") for a in ABOVE)]
    assert not upward


def test_train_and_eval_commands_are_both_registered():
    from rollwright.cli import app

    runner = CliRunner()
    top = runner.invoke(app, ["--help"])
    assert top.exit_code == 0 and top.output.index(" train ") < top.output.index(" eval ")
    for cmd, example in (("train", "rollwright train runs/"), ("eval", "rollwright eval --tasks")):
        result = runner.invoke(app, [cmd, "--help"])
        assert result.exit_code == 0 and example in result.output.replace("\n", " "), result.output


def test_an_unreachable_jobs_api_is_one_line_from_the_cli():
    from cluster.errors import JobsUnreachable
    from cluster.jobs import submit_job
    from rollwright.cli import app

    with pytest.raises(JobsUnreachable, match="cannot reach the Ray Jobs API"):
        submit_job("http://127.0.0.1:1", ["true"], working_dir=None)
    result = CliRunner().invoke(app, ["submit", "--address", "http://127.0.0.1:1", "--", "true"])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert [ln for ln in result.output.splitlines() if ln.strip()] == [
        ln for ln in result.output.splitlines() if "cannot reach the Ray Jobs API" in ln]
