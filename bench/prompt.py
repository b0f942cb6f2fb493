"""The student's prompt on the real model: how often the acted-on element survives the cut, by budget.

    .venv/bin/python -m bench.prompt [--run RUN] [--tasks 40] [--budgets 640,768,896,1024] [--no-write]

A student cannot act on an element its prompt no longer shows, so this is the ceiling on grounding that
the tree budget sets before any training. Measured side by side in one run, on the same teacher steps
(every acting step of the run's trajectories, the prompt rebuilt from the page's whole tree): the page-order cut (the tree's lines kept by kind, then in page order) and the
ranked cut the student uses (policies.budget: the form's fields, steering controls and the elements the
task names first), each fit by `PromptFit` with SmolLM2's tokenizer (the tiny model's when SmolLM2 is not
fetched). Without --run it collects `generated:N:1` with the scripted teacher first (a minute or two).
"""

from __future__ import annotations

import argparse
import sys
import tempfile

from bench._entry import bench_main


def _pairs(run: str) -> list[tuple[str, str, str]]:
    """Every acting step of the run's trajectories: the student's prompt for it, the action, the whole tree."""
    from train.step_eval import held_out_steps

    return [(s.prompt, s.action, s.tree) for s in held_out_steps([run])]


def _collect(tasks: int, out: str) -> str:
    from actors.pipeline import collect
    from actors.runtime import init_ray
    from rollwright.config import CollectConfig

    init_ray(None)
    collect(CollectConfig(tasks=f"generated:{tasks}:1", policy="scripted", judges=["rule", "oracle"], curate=True,
                          agree=["rule", "oracle"], concurrency=4, per_pool=4, out=out, progress="off"))
    return out


def _measure(args: argparse.Namespace) -> str:
    from policies.student_prompt import PromptFit
    from rollwright.models import is_fetched, model_dir
    from train.data import load_tokenizer
    from train.prompt_recall import element_recall

    run = args.run or _collect(args.tasks, tempfile.mkdtemp(prefix="rollwright-bench-prompt-"))
    name = "smollm2-135m" if is_fetched("smollm2-135m") else None
    if name is None:
        from train.tiny_model import default_tiny_model

        path = str(default_tiny_model())
    else:
        path = str(model_dir(name))
    tok = load_tokenizer(path)
    pairs = _pairs(run)
    sizes = sorted(PromptFit.for_tokenizer(tok, 10**9).tokens(p) for p, _, _ in pairs)
    budgets = [int(b) for b in args.budgets.split(",")]
    rows = []
    for b in budgets:
        plain = element_recall(pairs, PromptFit.for_tokenizer(tok, b, rank=False))
        ranked = element_recall(pairs, PromptFit.for_tokenizer(tok, b))
        rows.append((b, plain, ranked))
    lines = [f"Tokenizer: {name or 'the tiny model (SmolLM2 not fetched)'}; {len(pairs)} teacher steps of "
             f"{run}; prompt tokens uncut: median {sizes[len(sizes) // 2]}, p90 {sizes[int(0.9 * len(sizes))]}, "
             f"max {sizes[-1]} (after the first cut, at 3,000 character-tokens). Steps acting on an element of the page: "
             f"{rows[0][1].steps}; an element the first cut dropped counts as lost.", "",
             "| prompt tokens | " + " | ".join(f"{b:,}" for b in budgets) + " |",
             "|---|" + "---|" * len(budgets),
             "| page-order cut | " + " | ".join(f"{p.rate:.3f}" for _, p, _ in rows) + " |",
             "| ranked cut (the student's) | " + " | ".join(f"{r.rate:.3f}" for _, _, r in rows) + " |",
             "| ranked / page-order | " + " | ".join(f"{r.rate / p.rate:.2f}" for _, p, r in rows) + " |"]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    def options(ap: argparse.ArgumentParser) -> None:
        ap.add_argument("--run", help="a run with curated examples (default: collect one)")
        ap.add_argument("--tasks", type=int, default=40, help="generated tasks to collect when no --run")
        ap.add_argument("--budgets", default="640,768,896,1024", help="prompt budgets, comma-separated")

    return bench_main("prompt", __doc__, argv, options, _measure, full="the same run (it is small)")


if __name__ == "__main__":
    sys.exit(main())
