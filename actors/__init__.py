"""Ray actors (browser pools, LLM servers, judges, sink) and the streaming pipeline that joins them. The only layer below the CLI that imports Ray."""
