"""Builds BrowserGym's own venv (`.bench-venvs/browsergym`), the one bench.env runs BrowserGym in.

    .venv/bin/python -m bench.peer.build_venv [--venv DIR]

BrowserGym pins an old Playwright (browsergym-core 0.14.3 wants playwright 1.44) that cannot share
the project's venv, so it gets one of its own, installed from PyPI. bench.env builds it on first use
by itself; this script does the same step alone, ahead of a benchmark or to check that it builds.
Playwright's own browser download is never needed: bg_patch.py points BrowserGym at our Chromium.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bench import _browsergym


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--venv", type=Path, default=_browsergym.VENV, help="where to build it")
    a = ap.parse_args(argv)
    venv = _browsergym.ensure(a.venv.resolve())
    print(f"BrowserGym venv: {venv.note}")
    return 0 if venv.python is not None else 1


if __name__ == "__main__":
    raise SystemExit(main())
