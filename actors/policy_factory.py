"""Build a policy inside a browser actor from a PolicySpec.

Why here: a policy holds HTTP clients and, for the scripted teacher, page
knowledge; neither pickles well, so the driver sends a spec and each actor
builds its own. `module:factory` names any callable returning a Policy (a
plug-in point, and how tests bring a policy of their own through the CLI).
"""

from __future__ import annotations

import importlib
from typing import Any

from actors.errors import PolicyNotAvailable
from actors.specs import PolicySpec


def _import(path: str) -> Any:
    mod, _, attr = path.partition(":")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError) as e:
        raise PolicyNotAvailable(f"cannot import {path}: {e}") from None


def build_policy(spec: PolicySpec) -> Any:
    kind = spec.kind
    if ":" in kind:
        return _import(kind)(**spec.options)
    if kind == "scripted":
        cls = _import("policies.scripted:ScriptedTeacher")
        return cls(**spec.options)
    if kind in ("llm", "student"):
        if not spec.urls:
            raise PolicyNotAvailable(f"policy {kind} needs a server URL (--teacher URL, vllm:MODEL or hf:PATH)")
        from policies.specs import UrlSpec

        pool = _import("policies.server:pool_for_urls")(UrlSpec(urls=spec.urls, model=spec.model))
        if kind == "llm":
            return _import("policies.teacher:LLMTeacher")(pool, **spec.options)
        return _import("policies.student:StudentPolicy")(pool, **spec.options)
    raise PolicyNotAvailable(f"unknown policy {kind!r} (scripted, llm, student, or module:factory)")


def policy_label(spec: PolicySpec) -> str:
    """The label a spec's trajectories carry before the policy names itself (for error records)."""
    if spec.kind == "llm":
        return f"llm:{spec.model or 'server'}"
    if spec.kind == "student":
        return f"student:{spec.adapter or spec.base_model or 'server'}"
    return spec.kind
