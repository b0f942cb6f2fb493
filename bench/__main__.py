"""python -m bench [name ...]: run each bench/<name>.py (all by default) in its own process."""

from __future__ import annotations

import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).parent


def main(argv: list[str]) -> int:
    names = argv or sorted(p.stem for p in HERE.glob("*.py") if not p.stem.startswith("_"))
    rc = 0
    for name in names:
        print(f"== bench/{name}.py", flush=True)
        rc |= subprocess.call([sys.executable, "-m", f"bench.{name}"])
    return rc


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
