"""The GGUF export's cache: a fresh file is reused, a stale one exported again, failures in one line."""

import os
import time

import pytest

from policies.gguf_export import GgufExportError, export_gguf, gguf_path


def model_folder(tmp_path):
    folder = tmp_path / "merged"
    folder.mkdir()
    (folder / "config.json").write_text("{}")
    return folder


def test_a_fresh_export_is_reused_without_a_converter(tmp_path):
    folder = model_folder(tmp_path)
    exported = gguf_path(folder)
    assert exported == tmp_path / "merged.f16.gguf"
    exported.write_bytes(b"GGUF")  # newer than the folder's files
    assert export_gguf(folder, converter=tmp_path / "no-such-converter.py") == exported


def test_a_stale_export_is_converted_again(tmp_path):
    folder = model_folder(tmp_path)
    exported = gguf_path(folder, "q8_0")
    exported.write_bytes(b"GGUF")
    old = time.time() - 60
    os.utime(exported, (old, old))  # older than config.json: converted again, here by a converter that fails
    with pytest.raises(GgufExportError, match="failed") as e:
        export_gguf(folder, "q8_0", converter=tmp_path / "no-such-converter.py")
    assert "\n" not in str(e.value) and exported.read_bytes() == b"GGUF"  # the old file is left as it was


@pytest.mark.parametrize("outtype,folder_ok,message", [("q4_k", True, "outtype 'q4_k'"),
                                                       ("f16", False, "no config.json")])
def test_bad_requests_give_one_clear_line(tmp_path, outtype, folder_ok, message):
    folder = model_folder(tmp_path) if folder_ok else tmp_path
    with pytest.raises(GgufExportError, match=message):
        export_gguf(folder, outtype)
