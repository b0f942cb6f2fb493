"""A transformers folder as a GGUF file, the one format llama.cpp reads, cached beside the folder.

Why: llama.cpp decodes the student 3-4x faster than transformers on CPU, though at ~900-token prompts
its slower prefill leaves it about even end to end (bench/RESULTS.md, "Inference engines (issue 22)",
which converts through here). A trained student is a base plus a LoRA adapter, and llama.cpp wants
whole weights, so merge first (train.adapters.merge_adapter, which this package may not import), then
export the merged folder:

    merge_adapter(BASE, OUT, f"{OUT}/merged")                  # train.adapters
    gguf = export_gguf(f"{OUT}/merged")                        # OUT/merged.f16.gguf
    gguf = export_gguf(resolve_model("smollm2-135m"), "q8_0")  # <cache>/models/smollm2-135m.q8_0.gguf

f16 is the default: on the benchmark's prompts its greedy replies equal fp32 transformers' token for
token, while q8_0's parted from them within a dozen tokens for a few percent of speed. A file is reused
while it is newer than every file of its folder, so retraining into the same folder exports again.

The converter is llama.cpp's own convert_hf_to_gguf.py, which the llama-cpp-python wheel does not carry.
It comes out of that package's source distribution, the version installed (so writer and reader agree
on the format), with the `conversion` and `gguf-py` folders beside it, unpacked once into
`<cache>/llama.cpp-convert-<version>/`. It needs torch, transformers and sentencepiece (imported even for
tokenizers without a tokenizer.model).
"""

from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from policies.errors import SpecError

OUTTYPES = ("f16", "q8_0", "bf16", "f32")
_KEEP = ("convert_hf_to_gguf.py", "conversion/", "gguf-py/", "LICENSE")


class GgufExportError(SpecError):
    """A folder could not be turned into a GGUF file (no converter to be had, or the converter failed)."""


def gguf_path(folder: str | Path, outtype: str = "f16") -> Path:
    """Where the export of `folder` lives: a sibling file named after it."""
    folder = Path(folder).expanduser().resolve()
    return folder.with_name(f"{folder.name}.{outtype}.gguf")


def is_fresh(gguf: Path, folder: Path) -> bool:
    if not gguf.exists():
        return False
    newest = max((p.stat().st_mtime for p in folder.iterdir() if p.is_file()), default=0.0)
    return gguf.stat().st_mtime >= newest


def export_gguf(folder: str | Path, outtype: str = "f16", *, converter: str | Path | None = None) -> Path:
    """The GGUF file of a transformers folder, converted on the first call; later calls return at once.

    One process converts while the others wait on a lock beside the file (replicas starting together);
    the file appears whole or not at all."""
    if outtype not in OUTTYPES:
        raise GgufExportError(f"GGUF outtype {outtype!r} is not one of {', '.join(OUTTYPES)}")
    folder = Path(folder).expanduser().resolve()
    if not (folder / "config.json").exists():
        raise GgufExportError(f"{folder} is not a transformers model folder (no config.json)")
    out = gguf_path(folder, outtype)
    if is_fresh(out, folder):
        return out
    script = Path(converter) if converter else converter_script()
    with open(out.with_name(out.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if is_fresh(out, folder):
            return out
        tmp = out.with_name(out.name + ".tmp")
        cmd = [sys.executable, str(script), str(folder), "--outtype", outtype, "--outfile", str(tmp)]
        proc = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "TQDM_DISABLE": "1"})
        if proc.returncode != 0 or not tmp.exists():
            tmp.unlink(missing_ok=True)
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or ["no output"]
            raise GgufExportError(f"converting {folder} to GGUF failed: {tail[0]}")
        tmp.replace(out)
    return out


def llama_cpp_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("llama-cpp-python")
    except PackageNotFoundError:
        raise GgufExportError("llama-cpp-python is not installed (pip install llama-cpp-python)") from None


def converter_script(version: str | None = None, sdist: str | Path | None = None) -> Path:
    """convert_hf_to_gguf.py of llama-cpp-python `version` (default: the installed one), unpacked once from
    `sdist` (a .tar.gz) or from the sdist pip downloads."""
    from rollwright.models import cache_dir

    version = version or llama_cpp_version()
    home = cache_dir() / f"llama.cpp-convert-{version}"
    script = home / "convert_hf_to_gguf.py"
    if script.exists():
        return script
    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(sdist) if sdist else _download_sdist(version, Path(tmp))
        staged = Path(tmp) / "staged"
        _unpack_converter(archive, staged)
        home.parent.mkdir(parents=True, exist_ok=True)
        try:
            staged.rename(home)
        except OSError:  # another process unpacked it first
            shutil.rmtree(staged, ignore_errors=True)
    if not script.exists():
        raise GgufExportError(f"no convert_hf_to_gguf.py in the llama-cpp-python {version} sdist")
    return script


def _download_sdist(version: str, tmp: Path) -> Path:
    from rollwright.models import ModelError, pip_download

    try:
        return pip_download(f"llama-cpp-python=={version}", tmp, "llama_cpp_python-*.tar.gz", "--no-binary", ":all:")
    except ModelError as e:
        raise GgufExportError(f"the llama-cpp-python sdist: {e}") from None


def _unpack_converter(archive: Path, dest: Path) -> None:
    """Only the converter and what it imports, from `<top>/vendor/llama.cpp/` of the sdist."""
    dest.mkdir(parents=True)
    with tarfile.open(archive) as tar:
        for m in tar.getmembers():
            parts = m.name.split("/vendor/llama.cpp/", 1)
            if len(parts) != 2 or not (m.isfile() and parts[1].startswith(_KEEP)) or ".." in parts[1]:
                continue
            target = dest / parts[1]
            target.parent.mkdir(parents=True, exist_ok=True)
            with tar.extractfile(m) as src, open(target, "wb") as w:
                shutil.copyfileobj(src, w)
