"""The model a worker trains: the base causal LM, wrapped with a LoRA adapter unless full fine-tuning.

With bf16 the LoRA base weights load in bfloat16 (the adapter stays float32,
PEFT's default) and the forward pass runs under autocast; a full fine-tune
keeps float32 master weights and autocasts only the compute. Gradient
checkpointing uses the non-reentrant form, which DDP and PEFT both accept.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from train.config import TrainConfig
from train.errors import BaseModelError


def check_base_model(path: str) -> None:
    """Fail early with one line when the base path cannot be a model directory."""
    p = Path(path)
    if not p.is_dir():
        raise BaseModelError(f"base model not found: {path} (give a local model directory; hub names are not fetched)")
    if not (p / "config.json").exists():
        raise BaseModelError(f"base model {path} has no config.json: not a Hugging Face model directory")


def load_base(path: str, dtype: Any = None) -> Any:
    import torch
    from transformers import AutoModelForCausalLM

    check_base_model(path)
    try:
        return AutoModelForCausalLM.from_pretrained(path, dtype=dtype or torch.float32)
    except (OSError, ValueError, KeyError) as e:
        raise BaseModelError(f"cannot load base model {path}: {str(e).splitlines()[0]}") from e


def build_model(cfg: TrainConfig) -> Any:
    """The trainable model for `cfg` (not yet moved to a device or wrapped for DDP)."""
    import torch

    torch.manual_seed(cfg.seed)  # the same LoRA init on every worker and every attempt
    lora_bf16 = cfg.use_bf16 and not cfg.full_finetune
    model = load_base(cfg.base_model, torch.bfloat16 if lora_bf16 else torch.float32)
    model.config.use_cache = False
    if cfg.use_grad_ckpt:
        model.gradient_checkpointing_enable(gradient_checkpointing_kwargs={"use_reentrant": False})
    if cfg.full_finetune:
        return model
    from peft import LoraConfig, get_peft_model

    names = {n.rsplit(".", 1)[-1] for n, _ in model.named_modules()}
    missing = [m for m in cfg.lora_modules if m not in names]
    if missing:
        raise BaseModelError(f"base model {cfg.base_model} has no module named {', '.join(missing)} for LoRA")
    lora = LoraConfig(r=cfg.lora_r, lora_alpha=cfg.lora_alpha, lora_dropout=cfg.lora_dropout,
                      target_modules=list(cfg.lora_modules), task_type="CAUSAL_LM", bias="none")
    return get_peft_model(model, lora)


def trainable_state(model: Any) -> dict[str, Any]:
    """Only what training changes (the adapter, or every weight), for checkpoints."""
    return {n: p.detach().cpu().clone() for n, p in model.named_parameters() if p.requires_grad}


def load_trainable_state(model: Any, state: dict[str, Any]) -> None:
    params = dict(model.named_parameters())
    missing = [n for n in state if n not in params]
    if missing:
        raise BaseModelError(f"checkpoint does not match the model ({len(missing)} unknown weights, e.g. {missing[0]})")
    import torch

    with torch.no_grad():
        for n, v in state.items():
            params[n].copy_(v.to(params[n].device, params[n].dtype))
