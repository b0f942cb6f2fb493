"""A run written through the real store writer without a browser: for the report's tests and benchmark.

Why not a collection: the report reads records, and a 10,000-trajectory run
would take hours to collect here. The records have the shapes a collect
writes (steps with trees, some screenshots, per-step verdicts of two judges,
curated examples with hindsight-relabelled tasks); their content is made up,
so the numbers they give mean nothing about any agent or judge.
"""

from __future__ import annotations

import io
import random
from typing import Any

from rollwright.schema import (
    Constraint,
    ConstraintVerdict,
    Example,
    PageState,
    Step,
    Task,
    Trajectory,
    Verdict,
    traj_id,
)
from rollwright.store import RunStore

SITES = ["harborline", "trivista", "farepilot", "staynest", "busline"]
CONSTRAINTS = [("location", "Paris", "location"), ("start_date", "2027-02-08", "date"),
               ("end_date", "2027-02-10", "date"), ("guests", 2, "count"), ("pet_friendly", True, "amenity"),
               ("max_price", 200, "price"), ("made_selection", True, "selection")]
ENDS = [("stopped", "stop"), ("max_steps", "max_steps"), ("stopped", "stop"), ("error", "episode_timeout"),
        ("stopped", "repeated_action")]


def png(width: int = 64, height: int = 40, color: tuple[int, int, int] = (31, 111, 139)) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.new("RGB", (width, height), color).save(buf, format="PNG")
    return buf.getvalue()


def tree(rng: random.Random, lines: int) -> str:
    words = ["Search", "Paris", "Guests", "Check-in", "Filters", "Price", "Book", "Reviews", "Map", "Next"]
    return "\n".join(f"[{i}] [{rng.choice(['button', 'link', 'textbox', 'heading'])}] [{rng.choice(words)} {i}]"
                     for i in range(lines))


def make_trajectory(i: int, rng: random.Random, *, steps: int | None = None, tree_lines: int = 40,
                    shot: bytes | None = None, intent: str | None = None, reasoning: str | None = None,
                    page_text: str | None = None) -> tuple[Trajectory, list[Verdict], list[Example]]:
    site = SITES[i % len(SITES)]
    diff = ["easy", "medium", "hard"][i % 3]
    cons = [Constraint(name=n, value=v, kind=k) for n, v, k in CONSTRAINTS[: 3 + (i % 3) * 2]]  # type: ignore[arg-type]
    task = Task(task_id=f"task-{i:05d}", site=site, start_url=f"http://{site}.test/", difficulty=diff,  # type: ignore[arg-type]
                intent=intent or f"On {site}, find a place in Paris for {2 + i % 3} guests from February 8 to 10",
                constraints=cons, source="generated")
    n = steps if steps is not None else 3 + rng.randrange(10)
    status, end = ENDS[(i // 5) % len(ENDS)]
    trace: list[Step] = []
    for t in range(n):
        last = t == n - 1
        action = "stop [done]" if last and status == "stopped" else f"click [{10 + t}]"
        trace.append(Step(t=t, url=f"http://{site}.test/search?q=paris&step={t}", axtree=page_text or tree(rng, tree_lines),
                          reasoning=reasoning or f"Step {t}: the form needs the dates next.", action=action,
                          screenshot=shot if (shot is not None and (last or t == 0)) else None,
                          parse_error="no action found" if t == 1 and i % 7 == 0 else None,
                          action_error="element 11 not found" if t == 2 and i % 11 == 0 else None,
                          latency_ms=120.0, oracle=PageState(site=site, kind="results", facts={"location": "Paris"})))
    tid = traj_id(task.task_id, "scripted", 0, 0)
    traj = Trajectory(traj_id=tid, task=task, policy="scripted", steps=trace, status=status,  # type: ignore[arg-type]
                      end_reason=end, error="episode past its deadline" if status == "error" else None)
    reach = rng.randrange(len(cons) + 1)  # constraints met by the end, in order, one more every other step
    verdicts: list[Verdict] = []
    for t in range(n):
        met = min(reach, (t + 1) // 2 + (reach if t == n - 1 else 0))
        for judge in ("oracle", "rule"):
            cvs = []
            for ci, c in enumerate(cons):
                m = ci < met
                if judge == "rule" and rng.random() < 0.06:
                    m = not m
                cvs.append(ConstraintVerdict(name=c.name, ground_truth=c.value, agent_state=c.value if m else None,
                                             matching=m))
            csr = sum(1 for c in cvs if c.matching) / len(cvs)
            verdicts.append(Verdict(traj_id=tid, judge=judge, t=t, constraints=cvs, csr=csr))
    examples: list[Example] = []
    oracle_csr = [v.csr or 0.0 for v in verdicts if v.judge == "oracle"]
    c_max = max(oracle_csr) if oracle_csr else 0.0
    if c_max > 0:
        tp = oracle_csr.index(c_max)
        relabel = trace[tp].action.startswith("stop") and c_max < 1
        text = f"On {site}, search for places in Paris" if relabel else task.intent
        keep = list(range(tp + 1 if trace[tp].action.startswith("stop") else tp)) or [0]
        for t in keep:
            examples.append(Example(example_id=f"{tid}-{t}", traj_id=tid, task=text, prefix_len=len(keep), t=t,
                                    relabelled=relabel, dataset="partial", prompt="p", target="a"))
    return traj, verdicts, examples


def write_run(path: str, n: int, *, shard: int = 50, seed: int = 0, shots: bool = True, tree_lines: int = 40,
              special: dict[int, dict[str, Any]] | None = None) -> RunStore:
    """n trajectories in shards of `shard`, each shard committed (trajectories, verdicts, examples) as a sink does.

    `special` gives chosen trajectories their own intent / reasoning / page_text / steps (the XSS tests)."""
    rng = random.Random(seed)
    store = RunStore(path)
    shot = png() if shots else None
    for start in range(0, n, shard):
        trajs, verdicts, examples = [], [], []
        for i in range(start, min(n, start + shard)):
            tr, vs, ex = make_trajectory(i, rng, shot=shot, tree_lines=tree_lines, **(special or {}).get(i, {}))
            trajs.append(tr)
            verdicts += vs
            examples += ex
        store.commit("trajectories", trajs)
        store.commit("verdicts", verdicts)
        store.commit("examples", examples)
    return store
