"""Task sets (bookingarena-local, WebVoyager, user files), task generation (programmatic and LLM), and date refresh."""
