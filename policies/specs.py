"""Typed LLM server specs, and the spec strings the CLI takes (`--teacher ...`).

    http://h1:8000/v1,http://h2:8000/v1[;model=NAME]    servers that already run (model found via /v1/models if omitted)
    vllm:MODEL[;tp=N][;lora=NAME=PATH][;max_model_len=N][;replicas=N][;gpu_memory_utilization=F]
    hf:PATH[;device=cpu][;max_model_len=N][;replicas=N]  `transformers serve` on a local model directory
    hf:NAME[;...]                                        the same on a fetched model (`rollwright model fetch NAME`)

A launchable spec (`VllmSpec`, `HfServeSpec`) knows its command line; the
process itself is run by `policies.server.ServerProcess`. Servers bind to
127.0.0.1 unless a host is given.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, Field, ValidationError

from policies.errors import SpecError


class UrlSpec(BaseModel):
    kind: Literal["urls"] = "urls"
    urls: list[str] = Field(description="OpenAI-compatible base URLs, e.g. http://host:8000/v1")
    model: str | None = Field(default=None, description="model name to request; None: ask /v1/models")


class VllmSpec(BaseModel):
    kind: Literal["vllm"] = "vllm"
    model: str = Field(description="HF model id or local path given to `vllm serve`")
    tensor_parallel_size: int = Field(default=1, ge=1, description="GPUs per server")
    lora_modules: dict[str, str] = Field(default_factory=dict, description="adapter name -> path (--lora-modules)")
    max_model_len: int | None = Field(default=None, description="context length cap (--max-model-len)")
    gpu_memory_utilization: float | None = Field(default=None, gt=0, le=1)
    replicas: int = Field(default=1, ge=1, description="how many servers to launch")
    extra_args: list[str] = Field(default_factory=list)

    @property
    def served_model(self) -> str:
        """The name requests use: the first adapter when LoRA modules are given, else the model."""
        return next(iter(self.lora_modules), self.model)

    def command(self, port: int, host: str = "127.0.0.1") -> list[str]:
        """`vllm serve` for this spec; every flag is one vLLM documents (tests/policies/vllm_serve_flags.md).

        Prefix caching is asked for by name (stickiness in policies.pool is worth nothing without it).
        With several GPUs the workers are vLLM's own processes (`mp`): the GPUs are the ones Ray gave
        this server's actor in its placement group (CUDA_VISIBLE_DEVICES), on one node; vLLM's Ray
        backend would instead place workers of its own, outside that reservation."""
        exe = shutil.which("vllm") or "vllm"
        cmd = [exe, "serve", self.model, "--host", host, "--port", str(port),
               "--tensor-parallel-size", str(self.tensor_parallel_size), "--enable-prefix-caching"]
        if self.tensor_parallel_size > 1:
            cmd += ["--distributed-executor-backend", "mp"]
        if self.lora_modules:
            cmd += lora_serve_args(self.lora_modules)
        if self.max_model_len:
            cmd += ["--max-model-len", str(self.max_model_len)]
        if self.gpu_memory_utilization:
            cmd += ["--gpu-memory-utilization", str(self.gpu_memory_utilization)]
        return cmd + list(self.extra_args)


VLLM_LORA_RANKS = (8, 16, 32, 64, 128, 256, 320, 512)  # what vLLM takes for --max-lora-rank (and 1)


def lora_rank(adapter: str | Path) -> int | None:
    """The rank `r` in a local adapter folder's adapter_config.json (PEFT's format); None for an
    adapter that is not a local folder (a hub id: vLLM reads it, we cannot)."""
    config = Path(adapter).expanduser() / "adapter_config.json"
    if not config.exists():
        return None
    try:
        return int(json.loads(config.read_text())["r"])
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise SpecError(f"cannot read the LoRA rank from {config}: {type(e).__name__}: {e}") from None


def lora_serve_args(modules: dict[str, str]) -> list[str]:
    """The `vllm serve` arguments that serve LoRA adapters (name -> folder); the one place that builds them.

    vLLM refuses adapters above --max-lora-rank (default 16), so the flag carries the largest adapter's
    rank, rounded up to a value vLLM accepts."""
    args = ["--enable-lora", "--lora-modules", *(f"{k}={v}" for k, v in modules.items())]
    ranks = [r for r in map(lora_rank, modules.values()) if r is not None]
    if ranks:
        top = max(ranks)
        allowed = [r for r in VLLM_LORA_RANKS if r >= top]
        if not allowed:
            raise SpecError(f"LoRA rank {top} is above what vLLM serves ({VLLM_LORA_RANKS[-1]})")
        args += ["--max-lora-rank", str(allowed[0])]
    return args


class HfServeSpec(BaseModel):
    kind: Literal["hf"] = "hf"
    path: str = Field(description="local model directory, preloaded and used for every request")
    device: str = Field(default="cpu", description="--device: cpu, auto, cuda:0")
    max_model_len: int | None = None
    replicas: int = Field(default=1, ge=1)
    extra_args: list[str] = Field(default_factory=list)

    @property
    def served_model(self) -> str:
        return self.path  # a pinned `transformers serve` only answers requests naming its model

    def command(self, port: int, host: str = "127.0.0.1") -> list[str]:
        exe = shutil.which("transformers") or str(Path(sys.executable).with_name("transformers"))
        cmd = [exe, "serve", "--host", host, "--port", str(port), "--device", self.device, "--log-level", "warning"]
        if self.max_model_len:
            cmd += ["--max-model-len", str(self.max_model_len)]
        return cmd + list(self.extra_args) + [self.path]


TeacherSpec = UrlSpec | VllmSpec | HfServeSpec
LaunchSpec = VllmSpec | HfServeSpec

_OPTIONS = {
    "vllm": {"tp": int, "lora": str, "max_model_len": int, "replicas": int, "gpu_memory_utilization": float},
    "hf": {"device": str, "max_model_len": int, "replicas": int},
    "urls": {"model": str},
}


def _options(kind: str, parts: list[str]) -> dict[str, list]:
    out: dict[str, list] = {}
    for part in parts:
        key, eq, value = part.partition("=")
        key = key.strip()
        if not eq or key not in _OPTIONS[kind]:
            raise SpecError(f"unknown option {part!r} for a {kind} spec; known: {', '.join(_OPTIONS[kind])}")
        try:
            out.setdefault(key, []).append(_OPTIONS[kind][key](value.strip()))
        except ValueError:
            raise SpecError(f"option {key}: {value!r} is not a {_OPTIONS[kind][key].__name__}") from None
    return out


def parse_teacher_spec(text: str) -> TeacherSpec:
    """Parse a spec string (module docstring); SpecError with one clear line on anything else."""
    try:
        return _parse(text)
    except ValidationError as e:
        err = e.errors()[0]
        raise SpecError(f"bad teacher spec {text!r}: {'.'.join(map(str, err['loc']))}: {err['msg']}") from None


def _parse(text: str) -> TeacherSpec:
    text = (text or "").strip()
    head, *rest = [p for p in text.split(";")] if text else [""]
    if text.startswith(("http://", "https://")):
        urls = [u.strip() for u in head.split(",") if u.strip()]
        bad = [u for u in urls if not u.startswith(("http://", "https://"))]
        if bad:
            raise SpecError(f"not an http(s) URL: {bad[0]!r}")
        opts = _options("urls", rest)
        return UrlSpec(urls=urls, model=opts.get("model", [None])[-1])
    kind, colon, target = head.partition(":")
    if not colon or kind not in ("vllm", "hf") or not target.strip():
        raise SpecError(f"bad teacher spec {text!r}: expected URL[,URL...], vllm:MODEL or hf:PATH")
    opts = _options(kind, rest)
    one = {k: v[-1] for k, v in opts.items()}
    if kind == "vllm":
        loras = {}
        for item in opts.get("lora", []):
            name, eq, path = item.partition("=")
            if not eq or not name or not path:
                raise SpecError(f"lora option must be NAME=PATH, got {item!r}")
            loras[name] = path
        return VllmSpec(model=target.strip(), tensor_parallel_size=one.get("tp", 1), lora_modules=loras,
                        max_model_len=one.get("max_model_len"), replicas=one.get("replicas", 1),
                        gpu_memory_utilization=one.get("gpu_memory_utilization"))
    from rollwright.models import ModelError, resolve_model

    try:
        target = resolve_model(target.strip())  # a model name (smollm2-135m) -> its cached folder
    except ModelError as e:
        raise SpecError(str(e)) from None
    path = Path(target).expanduser()
    if not (path / "config.json").exists():
        raise SpecError(f"hf spec: {str(path)!r} is not a model directory (no config.json)")
    return HfServeSpec(path=str(path.resolve()), device=one.get("device", "cpu"),
                       max_model_len=one.get("max_model_len"), replicas=one.get("replicas", 1))
