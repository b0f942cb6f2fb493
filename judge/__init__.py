"""The constraint framework: extraction, per-step CSR judges (llm, vlm, rule, oracle), agreement, metrics and curation into training examples."""
