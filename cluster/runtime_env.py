"""The runtime_env a submitted job carries: the project folder as working_dir, extra pip packages, quiet env vars.

Why build it here: the excludes matter (a .venv or a runs/ folder would make
the upload huge), and every job should get the same offline, quiet settings.
"""

from __future__ import annotations

import os
from typing import Any

EXCLUDES = [".venv", ".venv/**", "runs", "runs/**", ".git", ".git/**", "**/__pycache__", "*.egg-info",
            ".pytest_cache", "**/*.parquet", "bench/out", "*.log"]

JOB_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "HF_HUB_OFFLINE": "1", "HF_HUB_DISABLE_UPDATE_CHECK": "1",
           "TOKENIZERS_PARALLELISM": "false", "RAY_DEDUP_LOGS": "0", "PYTHONUNBUFFERED": "1"}


def build_runtime_env(working_dir: str | None = ".", pip: list[str] | None = None,
                      env_vars: dict[str, str] | None = None) -> dict[str, Any]:
    env: dict[str, Any] = {"env_vars": {**JOB_ENV, **(env_vars or {})}}
    if working_dir:
        env["working_dir"] = os.path.abspath(working_dir)
        env["excludes"] = list(EXCLUDES)
    if pip:
        env["pip"] = list(pip)
    return env
