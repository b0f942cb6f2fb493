"""Which server eval picks, and what the demo says when the student's eval fails.

This machine has no GPU: `a_gpu` and `no_gpu` are test doubles for the GPU check, `vllm_here` and
`no_vllm` for the check that the `[vllm]` extra is installed.
"""

from __future__ import annotations

import pytest

from actors.evaluate import choose_server


def a_gpu() -> bool:
    return True


def no_gpu() -> bool:
    return False


def vllm_here() -> bool:
    return True


def no_vllm() -> bool:
    return False


def test_vllm_only_with_gpus_and_the_extra_installed():
    assert choose_server(gpu=a_gpu, vllm=vllm_here).server == "vllm"
    plain = choose_server(gpu=no_gpu, vllm=vllm_here)
    assert plain.server == "hf" and not plain.note
    missing = choose_server(gpu=a_gpu, vllm=no_vllm)
    assert missing.server == "hf" and "vLLM is not installed" in missing.note and "rollwright[vllm]" in missing.note


def test_the_installed_check_finds_what_is_installed():
    import importlib.util

    from actors.evaluate import vllm_installed

    assert vllm_installed() == (importlib.util.find_spec("vllm") is not None)


def test_eval_on_a_gpu_machine_without_vllm_serves_with_transformers(ray_session, tmp_path, monkeypatch):
    import actors.evaluate as evaluate
    from train.errors import AdapterError
    from train.tiny_model import default_tiny_model

    monkeypatch.setattr(evaluate, "gpu_available", a_gpu)
    monkeypatch.setattr(evaluate, "vllm_installed", no_vllm)
    # the hf branch merges the adapter first: a folder that is not one stops it there, before any server
    with pytest.raises(AdapterError, match="not a PEFT adapter"):
        evaluate.run_eval(tasks="bookingarena-local", base_model=str(default_tiny_model()),
                          adapter=str(tmp_path / "no-adapter"), out=str(tmp_path / "eval"), judges=["oracle"])


def test_the_demo_says_the_eval_failed_not_the_training(ray_session, tmp_path):
    from actors.demo import evaluate_student, student_lines
    from train.tiny_model import default_tiny_model

    trained = {"train": {"steps": 6, "examples": 12, "adapter_path": str(tmp_path / "no-adapter")}, "train_s": 3.0}
    failed = evaluate_student(str(tmp_path), str(default_tiny_model()), str(tmp_path / "no-adapter"), 1, 1)
    assert "not a PEFT adapter" in failed["eval_error"]
    screen = "\n".join(student_lines({**trained, **failed}))
    assert "6 LoRA steps" in screen and "student eval     failed: AdapterError" in screen
    assert "training failed" not in screen and "not trained" not in screen
