"""Agents: prompts and their parsers, OpenAI-compatible LLM clients and server pools, server launch specs, the scripted teacher and the student policy."""
