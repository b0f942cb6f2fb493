"""A collect driver on the walk site, run as its own process so a test can SIGKILL it.

    python -m tests.actors.walk_driver --address GCS --port P --n 12 --out RUN [--resume]
"""

from __future__ import annotations

import argparse

from actors.pipeline import collect
from rollwright.config import CollectConfig
from rollwright.schema import Task
from tests.actors.support import HOST


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--address", required=True)
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--n", type=int, default=12)
    ap.add_argument("--pages", type=int, default=4)
    ap.add_argument("--out", required=True)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--judges", default="rule")
    a = ap.parse_args()
    tasks = [Task(task_id=f"walk-{i:04d}", site="walk", start_url=f"http://{HOST}:{a.port}/?pages={a.pages}",
                  intent=f"walk {i}") for i in range(a.n)]
    cfg = CollectConfig(tasks="walk", policy="tests.actors.support:make_policy", policy_options={"delay_s": 0.15},
                        out=a.out, resume=a.resume, address=a.address, concurrency=3, per_pool=3, progress="lines",
                        judges=a.judges, windows={"sink_batch_rows": 2})
    info = {"port": a.port, "host_map": {HOST: "127.0.0.1"}, "hosts": [HOST], "oracle_url": None}
    print(collect(cfg, sites_info=info, tasks=tasks), flush=True)


if __name__ == "__main__":
    main()
