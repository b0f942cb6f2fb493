"""The constraint framework: extraction, per-step CSR judges (llm, vlm, rule, oracle), agreement, metrics and curation into training examples.

Public API (the pipeline and the CLI use these):

    judge.registry.make_judge(name, **cfg) -> Judge        # "rule", "oracle", "llm", "vlm", "llm@screenshot+url"
    judge.base.Judge                                       # protocol: name, inputs, async judge(task, step, history) -> Verdict
    judge.base.JudgeInputs.parse("screenshot+url+history")  # the judge-input ablation
    await judge.scoring.score_trajectory(traj, judges, cache=None) -> list[Verdict]   # every step, every judge
    await judge.scoring.score_trajectories(trajs, judges, cache=None) -> list[Verdict]
    judge.agreement.agree(verdicts_by_judge, judges) -> list[Verdict]                 # per-constraint agreement
    judge.curate.curate(traj, verdicts_by_judge, agree=[...], dataset="partial") -> list[Example]
    await judge.curate.curate_async(traj, verdicts_by_judge, agree, dataset, relabeller) -> (examples, plan)
    judge.metrics.summarize(trajs, verdicts) -> dict ; judge.tables.print_tables(summary)
    judge.metrics.judge_accuracy(verdicts, oracle_verdicts) -> dict per constraint kind
    await judge.extract.extract_constraints(client, task_text, today) -> list[Constraint]
    await judge.runs.judge_run(run, judges, ...) / curate_run(run, ...)              # what the CLI runs

Errors: `judge.errors` (JudgeError tree). A judge that cannot judge returns a Verdict with
status "unjudged" and csr None; metrics and curation never count it as 0 or 1.
"""
