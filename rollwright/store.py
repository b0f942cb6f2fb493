"""The run folder: parquet shards committed atomically, on any pyarrow filesystem.

Layout: RUN/<table>/part-<name>.parquet plus RUN/<table>/_manifest.jsonl, one
line per committed shard. A shard is written under a temporary name and
renamed (or, on object stores where rename is a copy, listed in the manifest
only after its write finished); readers trust the manifest alone, so a driver
killed mid-write leaves no half shard behind in what is read, and a resume
sees exactly what was committed.
"""

from __future__ import annotations

import json
import os
import time
import uuid
from collections.abc import Iterable, Iterator
from typing import Any

import pyarrow as pa
import pyarrow.fs as pafs
import pyarrow.parquet as pq
from pydantic import BaseModel

from rollwright.schema import ARROW_SCHEMAS, from_rows, to_table

MANIFEST = "_manifest.jsonl"


class RunStore:
    """One run folder. `uri` is a local path or any URI pyarrow understands (s3://, gs://)."""

    def __init__(self, uri: str):
        if "://" in uri:
            self.fs, self.root = pafs.FileSystem.from_uri(uri)
        else:
            self.fs, self.root = pafs.LocalFileSystem(), os.path.abspath(uri)
        self.uri = uri
        self.fs.create_dir(self.root, recursive=True)

    def _dir(self, table: str) -> str:
        return f"{self.root}/{table}"

    # ------------------------------------------------------------ writing
    def commit(self, table: str, records: list[BaseModel] | pa.Table, name: str | None = None) -> str | None:
        """Write one shard and record it in the manifest; returns the shard name."""
        data = records if isinstance(records, pa.Table) else to_table(records, table)
        if data.num_rows == 0:
            return None
        name = name or f"{int(time.time() * 1000):013d}-{uuid.uuid4().hex[:8]}"
        d = self._dir(table)
        self.fs.create_dir(d, recursive=True)
        final, tmp = f"{d}/part-{name}.parquet", f"{d}/.tmp-{name}-{uuid.uuid4().hex[:6]}.parquet"
        with self.fs.open_output_stream(tmp) as f:
            pq.write_table(data, f, compression="zstd")
        self.fs.move(tmp, final)
        line = json.dumps({"shard": f"part-{name}.parquet", "rows": data.num_rows}) + "\n"
        self._append(f"{d}/{MANIFEST}", line)
        return name

    def _append(self, path: str, line: str) -> None:
        # Local files append in place (one small write is atomic enough for a
        # single writer); object stores have no append, so rewrite whole.
        if isinstance(self.fs, pafs.LocalFileSystem):
            if os.path.exists(path) and os.path.getsize(path):
                with open(path, "rb") as f:
                    f.seek(-1, os.SEEK_END)
                    if f.read(1) != b"\n":
                        line = "\n" + line  # close a torn line left by a kill mid-append
            with open(path, "a", encoding="utf-8") as f:
                f.write(line)
                f.flush()
                os.fsync(f.fileno())
            return
        old = self._read_text(path)
        if old and not old.endswith("\n"):
            old += "\n"
        tmp = f"{path}.tmp-{uuid.uuid4().hex[:6]}"
        with self.fs.open_output_stream(tmp) as f:
            f.write((old + line).encode())
        self.fs.move(tmp, path)

    def _read_text(self, path: str) -> str:
        try:
            with self.fs.open_input_stream(path) as f:
                return f.read().decode()
        except (FileNotFoundError, OSError):
            return ""

    def drop_rows_except(self, table: str, column: str, keep: set[str]) -> int:
        """Rewrite the shards holding rows whose `column` is not in `keep`, without those rows.

        Used by a resume to drop rows of a batch whose marker table never
        committed. Each affected shard is replaced by a filtered copy (written
        first), then the manifest is swapped in one rename; returns rows dropped."""
        import pyarrow.compute as pc

        d, dropped, lines, changed = self._dir(table), 0, [], False
        keep_arr = pa.array(sorted(keep), type=pa.string())
        for path in self.shards(table):
            t = pq.read_table(path, filesystem=self.fs)
            mask = pc.is_in(t.column(column), value_set=keep_arr)
            kept = t.filter(mask)
            shard = path.rsplit("/", 1)[1]
            if kept.num_rows == t.num_rows:
                lines.append({"shard": shard, "rows": t.num_rows})
                continue
            changed, dropped = True, dropped + t.num_rows - kept.num_rows
            if kept.num_rows:
                name = f"{shard[len('part-'):-len('.parquet')]}-r{uuid.uuid4().hex[:4]}"
                tmp = f"{d}/.tmp-{name}.parquet"
                with self.fs.open_output_stream(tmp) as f:
                    pq.write_table(kept, f, compression="zstd")
                self.fs.move(tmp, f"{d}/part-{name}.parquet")
                lines.append({"shard": f"part-{name}.parquet", "rows": kept.num_rows})
        if changed:
            tmp = f"{d}/{MANIFEST}.tmp-{uuid.uuid4().hex[:6]}"
            with self.fs.open_output_stream(tmp) as f:
                f.write("".join(json.dumps(x) + "\n" for x in lines).encode())
            self.fs.move(tmp, f"{d}/{MANIFEST}")
        return dropped

    # ------------------------------------------------------------ reading
    def shards(self, table: str) -> list[str]:
        out, seen = [], set()
        for line in self._read_text(f"{self._dir(table)}/{MANIFEST}").splitlines():
            try:
                shard = json.loads(line)["shard"]
            except (ValueError, KeyError):
                continue  # a torn last line from a kill mid-append: that shard never committed
            if shard not in seen:
                seen.add(shard)
                out.append(f"{self._dir(table)}/{shard}")
        return out

    def read_table(self, table: str, columns: list[str] | None = None) -> pa.Table:
        parts = [pq.read_table(p, filesystem=self.fs, columns=columns) for p in self.shards(table)]
        if not parts:
            schema = ARROW_SCHEMAS[table]
            if columns:
                schema = pa.schema([schema.field(c) for c in columns])
            return schema.empty_table()
        return pa.concat_tables(parts, promote_options="default")

    def iter_records(self, table: str) -> Iterator[Any]:
        """Records shard by shard, so a large run never sits in memory whole."""
        for p in self.shards(table):
            yield from from_rows(table, pq.read_table(p, filesystem=self.fs).to_pylist())

    def ids(self, table: str, column: str) -> set[str]:
        t = self.read_table(table, columns=[column])
        return set(t.column(column).to_pylist())

    # ------------------------------------------------------------ summary
    def update_summary(self, section: str, values: dict[str, Any]) -> dict[str, Any]:
        """Every command writes its figures under its own key of RUN/summary.json."""
        path = f"{self.root}/summary.json"
        text = self._read_text(path)
        summary = json.loads(text) if text.strip() else {}
        summary[section] = values
        tmp = f"{path}.tmp-{uuid.uuid4().hex[:6]}"
        with self.fs.open_output_stream(tmp) as f:
            f.write(json.dumps(summary, indent=2, default=str).encode())
        self.fs.move(tmp, path)
        return summary

    def summary(self) -> dict[str, Any]:
        text = self._read_text(f"{self.root}/summary.json")
        return json.loads(text) if text.strip() else {}


def batched(it: Iterable[Any], n: int) -> Iterator[list[Any]]:
    buf: list[Any] = []
    for x in it:
        buf.append(x)
        if len(buf) >= n:
            yield buf
            buf = []
    if buf:
        yield buf
