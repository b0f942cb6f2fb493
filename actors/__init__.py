"""Ray actors and the streaming pipeline that joins them; the only layer below the CLI that imports Ray.

    pipeline     the driver: bounded windows, exactly-once commits, resume (`collect(cfg)`)
    resources    what one collect brings up (sites, tasks, LLM servers, pools, judges, sink) and tears down
    episode      one Chromium and its episodes: deadlines, crash retries, bot checks, recycling (no Ray)
    browser_pool the BrowserPool actor (async, K episodes at once)
    llm_server   the LLMServer actor (vllm / transformers serve process, health checks, restarts)
    judging      Judge and Curator actors
    sink         the Sink actor (batched parquet shards, committed atomically) and resume repair
    sites_host   the offline sites in their own actor
    demo, evaluate, report, cli, eval_cli   the commands built on them
"""
