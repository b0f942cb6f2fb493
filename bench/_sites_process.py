"""The offline web in a process of its own, and generated tasks pointed at it.

Why apart: the pipeline, memory and cost benchmarks all time work against one sites process that they do
not measure, and each needs the same tasks on that process's port; kept here, none of them imports another.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


def start_sites() -> tuple[subprocess.Popen, dict[str, Any]]:
    code = ("import json,sys,time\nfrom sites.server import SitesServer\ns=SitesServer(port=0,oracle_port=0).start()\n"
            "print(json.dumps({'port':s.port,'host_map':s.host_map(),'hosts':s.hosts(),'oracle_url':s.oracle_url}),"
            "flush=True)\nsys.stdin.read()\n")
    proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                            cwd=ROOT)
    return proc, json.loads(proc.stdout.readline())


def tasks_at(spec: str, port: int) -> list[Any]:
    """The task set `spec` with every start URL on the sites process's `port`."""
    from actors.resources import _with_port
    from tasks.sets import load_tasks

    return _with_port(load_tasks(spec, port=port), port)
