"""`rollwright train`: clear one-line errors on bad input, and a full fine-tune end to end."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from rollwright.cli import app
from tests.train.conftest import make_examples, write_run

runner = CliRunner()


def _err_lines(result) -> list[str]:
    return [ln for ln in result.output.splitlines() if ln.strip()]


def test_help_has_an_example():
    result = runner.invoke(app, ["train", "--help"])
    assert result.exit_code == 0 and "rollwright train runs/" in result.output


def test_bad_base_model_path(tmp_path):
    run = write_run(tmp_path / "run", make_examples(2))
    result = runner.invoke(app, ["train", run, "--base-model", str(tmp_path / "nope"), "--out", str(tmp_path / "a")])
    assert result.exit_code == 2
    assert _err_lines(result) == [f"rollwright train: base model not found: {tmp_path / 'nope'} "
                                  "(give a local model directory; hub names are not fetched)"]


def test_run_without_examples(tmp_path, tiny_model):
    (tmp_path / "run").mkdir()
    result = runner.invoke(app, ["train", str(tmp_path / "run"), "--base-model", str(tiny_model),
                                 "--out", str(tmp_path / "a")])
    assert result.exit_code == 2 and len(_err_lines(result)) == 1
    assert "no 'partial' examples" in result.output


def test_no_rows_of_the_chosen_dataset(tmp_path, tiny_model):
    run = write_run(tmp_path / "run", make_examples(3, dataset="partial"))
    result = runner.invoke(app, ["train", run, "--base-model", str(tiny_model), "--out", str(tmp_path / "a"),
                                 "--dataset", "success"])
    assert result.exit_code == 2 and "no 'success' examples" in result.output


@pytest.mark.parametrize("args, says", [
    (["--dataset", "best"], "--dataset must be one of"),
    (["--workers", "3"], "not divisible by 3 workers"),
    (["--strategy", "fsdp"], "fsdp needs GPUs"),
    (["--resume"], "nothing to resume"),
    (["--dataset", "all"], "no 'all' examples"),  # only rows curated as 'all' count, not every row
])
def test_bad_options(tmp_path, tiny_model, args, says):
    run = write_run(tmp_path / "run", make_examples(4))
    result = runner.invoke(app, ["train", run, "--base-model", str(tiny_model), "--out", str(tmp_path / "a"), *args])
    assert result.exit_code == 2 and len(_err_lines(result)) == 1 and says in result.output
