"""The docs build is a test: `mkdocs build --strict` must fail on a broken link or reference, and pass on ours.

`make test` once ran the build with --quiet, which hid the warnings that strict mode turns into a
failure; a page could break without anyone reading why. The first test plants both kinds of
breakage in a copy of the tree and reads the build fail naming each; the second builds the real tree.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MKDOCS = Path(sys.executable).with_name("mkdocs")
# what the build reads besides docs/: the config and the files its pages include as snippets
INCLUDED = ["mkdocs.yml", "bench/RESULTS.md", "cluster/configs/collect.example.yaml"]

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not MKDOCS.exists(), reason="mkdocs is in the [dev] extra")]


def _build(root: Path, site: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    return subprocess.run([str(MKDOCS), "build", "--strict", "--site-dir", str(site)], cwd=root, env=env,
                          capture_output=True, text=True, timeout=240)


def test_a_broken_link_or_reference_fails_the_strict_build(tmp_path):
    tree = tmp_path / "tree"
    shutil.copytree(ROOT / "docs", tree / "docs")
    for name in INCLUDED:
        (tree / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, tree / name)
    page = tree / "docs" / "troubleshooting.md"  # a page in the nav, so only the planted lines can warn
    page.write_text(page.read_text() + "\n\nSee [the missing page](no-such-page.md) and "
                    "[the missing symbol][webenv.no_such_symbol].\n")
    result = _build(tree, tmp_path / "site")
    log = result.stdout + result.stderr
    assert result.returncode != 0, log
    assert "no-such-page.md" in log and "webenv.no_such_symbol" in log, log
    assert "Aborted with 2 warnings in strict mode" in log, log


def test_the_docs_build_clean_in_strict_mode(tmp_path):
    result = _build(ROOT, tmp_path / "site")
    log = result.stdout + result.stderr
    assert result.returncode == 0, log
    assert "WARNING" not in log, log
