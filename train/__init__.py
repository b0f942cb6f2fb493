"""Distillation: SFT examples from curated rows, the Ray Train LoRA job, adapters and student evaluation."""
