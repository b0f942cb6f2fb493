"""The entry every benchmark shares: its flags, the run's clock, the figures printed and its section of RESULTS.md.

Why one helper: each benchmark's `main()` used to build the same parser, start the same clock and end the
same way; here `--full` and `--no-write` mean one thing everywhere, the load is read at the same moment in
every benchmark (after its flags parse, before it measures), and the section is written as
bench/_results.py writes it.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from bench._machine import Run
from bench._results import command, write_section


def bench_main(name: str, doc: str, argv: list[str] | None, options: Callable[[argparse.ArgumentParser], None],
               measure: Callable[[argparse.Namespace], str],
               full: str = "the bigger run the module's docstring describes") -> int:
    """Run benchmark `name` (bench/<name>.py): `options` adds its own flags, `measure` returns the figures
    (markdown), printed and written as the `## name` section unless `--no-write`."""
    ap = argparse.ArgumentParser(prog=f"python -m bench.{name}", description=doc.splitlines()[0])
    options(ap)
    ap.add_argument("--full", action="store_true", help=full)
    ap.add_argument("--no-write", action="store_true", help="print the figures; leave bench/RESULTS.md as it is")
    args = ap.parse_args(argv)
    clock = Run()
    body = measure(args)
    print(body)
    if not args.no_write:
        write_section(name, body, command(f"bench.{name}", argv), clock)
    return 0
