"""Task sets (bookingarena-local, WebVoyager, user files), task generation (programmatic and LLM), and date refresh.

Public API (import from the modules; this file imports nothing heavy):
    tasks.sets.load_tasks(spec, port=8700, today=None) -> list[Task]
        spec: "bookingarena-local" | "webvoyager" | "generated:N[:SEED]" | a .jsonl/.json path
    tasks.bookingarena.bookingarena_local(today=None, port=8700, inventory_seed=0) -> list[Task]
    tasks.generator.generate(n, seed=0, today=None, sites="all", port=8700, infeasible_rate=0.03) -> list[Task]
    tasks.feasibility.matches(inventory, site, {name: value}) -> list   (empty: infeasible)
    tasks.files.load_task_file(path) / write_task_file(path, tasks)   (errors: tasks.errors.TaskFileError)
    tasks.webvoyager.load_webvoyager(path=None, today=None) -> list[Task]
    tasks.refresh.refresh_task(task, today) / refresh_tasks(tasks, today)
    tasks.llm_generate.llm_generate(client, site, today, per_difficulty, existing=()) -> GenerationReport
    tasks.realweb.REAL_SITES / START_URLS   (the 20 real BookingArena websites)
"""
