"""The run's Example shards as a streaming Ray Dataset of token sequences.

Pipeline: `read_parquet` on the shards the run's manifest lists (never a
directory glob, so an uncommitted shard is never read) -> keep the rows of the
chosen data set (`dataset` column equal to it: `rollwright curate --dataset X`
writes its rows labelled X, so "all" means the rows curated as "all") -> a global shuffle that reseeds every epoch (reproducible from `seed`) ->
tokenize in Ray Data tasks (`sft.encode_texts`). Ray Train splits the stream
equally across workers, which iterate it with `iter_torch_batches`.

Rows too long even after re-fitting the tree stay in the stream with
`too_long=True` and no tokens: a worker counts and skips them. Keeping them
keeps the equal split exact, so every worker runs the same number of
micro-batches and no collective waits on a worker that ran out.
"""

from __future__ import annotations

import functools
from typing import Any

from rollwright.objstore import StoreUnreachable
from rollwright.store import RunStore
from train.errors import NoExamples, TrainError

COLUMNS = ["example_id", "dataset", "prompt", "target"]


def _open(run: str) -> RunStore:
    try:
        return RunStore(run)
    except StoreUnreachable as e:  # a missing bucket, an endpoint that does not answer: one line
        raise TrainError(str(e)) from e


def example_shards(run: str) -> tuple[Any, list[str]]:
    store = _open(run)
    return store.fs, store.shards("examples")


def count_examples(run: str, dataset: str) -> int:
    """Rows labelled with the chosen data set, reading one column only."""
    store = _open(run)
    col = store.read_table("examples", columns=["dataset"]).column("dataset").to_pylist()
    return sum(1 for d in col if d == dataset)


@functools.lru_cache(maxsize=4)
def load_tokenizer(path: str) -> Any:
    """One tokenizer per process (Ray Data reuses its worker processes across tasks)."""
    from transformers import AutoTokenizer

    tok = AutoTokenizer.from_pretrained(path)
    if tok.pad_token_id is None:
        tok.pad_token = tok.eos_token
    return tok


class Tokenize:
    """Ray Data batch function: Example columns in, input_ids / labels / too_long out."""

    def __init__(self, tokenizer_path: str, max_len: int, reply_tokens: int | None = None):
        self.tokenizer_path, self.max_len, self.reply_tokens = tokenizer_path, max_len, reply_tokens

    def __call__(self, batch: Any) -> Any:
        import pyarrow as pa

        from train.errors import ExampleTooLong
        from train.sft import encode_texts

        tok = load_tokenizer(self.tokenizer_path)
        ids, labels, too_long = [], [], []
        for prompt, target in zip(batch.column("prompt").to_pylist(), batch.column("target").to_pylist()):
            try:
                enc = encode_texts(tok, prompt, target, self.max_len, self.reply_tokens)
                ids.append(enc.input_ids)
                labels.append(enc.labels)
                too_long.append(False)
            except ExampleTooLong:
                ids.append([])
                labels.append([])
                too_long.append(True)
        return pa.table({
            "input_ids": pa.array(ids, pa.list_(pa.int32())),
            "labels": pa.array(labels, pa.list_(pa.int32())),
            "too_long": pa.array(too_long, pa.bool_()),
        })


def keep_dataset(dataset: str):
    def keep(batch: Any) -> Any:
        import pyarrow.compute as pc

        return batch.filter(pc.equal(batch.column("dataset"), dataset))

    return keep


def read_examples(run: str, dataset: str) -> Any:
    """The run's committed Example rows of one data set (COLUMNS only), lazily, as a Ray Dataset.

    The read tasks run in Ray's worker processes, maybe on other nodes: they get the store's filesystem
    object, which carries an object store's endpoint and credentials (rollwright.objstore), so a run on
    s3:// is read there as it is here. Raises NoExamples when the run has no committed example shard."""
    import ray.data

    fs, shards = example_shards(run)
    if not shards:
        raise NoExamples(f"no examples in {run} (RUN/examples/ has no committed shards; run `rollwright curate`)")
    ds = ray.data.read_parquet(shards, filesystem=fs).select_columns(COLUMNS)
    return ds.map_batches(keep_dataset(dataset), batch_format="pyarrow")


def target_tokens(run: str, dataset: str, tokenizer_path: str) -> list[int]:
    """Token counts of the chosen data set's targets (with the EOS): what sets the served reply budget."""
    tok = load_tokenizer(tokenizer_path)
    table = _open(run).read_table("examples", columns=["dataset", "target"])
    targets = [t for d, t in zip(table.column("dataset").to_pylist(), table.column("target").to_pylist())
               if d == dataset]
    return [len(tok(t, add_special_tokens=False)["input_ids"]) + 1 for t in targets]


def build_dataset(run: str, tokenizer_path: str, dataset: str, max_len: int, seed: int, shuffle: bool,
                  reply_tokens: int | None = None) -> Any:
    """The lazy Ray Dataset the trainer streams; raises NoExamples when the run has no rows."""
    from ray.data import RandomSeedConfig

    ds = read_examples(run, dataset)
    if shuffle:
        ds = ds.random_shuffle(seed=RandomSeedConfig(seed=seed, reseed_after_execution=True))
    return ds.map_batches(Tokenize(tokenizer_path, max_len, reply_tokens), batch_format="pyarrow", batch_size=64)


def collate(pad_id: int):
    """iter_torch_batches collate_fn: skip too-long rows, right-pad the rest (see sft.pad_batch)."""

    def fn(batch: dict[str, Any]) -> dict[str, Any]:
        import torch

        from train.sft import IGNORE, pad_batch

        keep = [i for i, t in enumerate(batch["too_long"]) if not t]
        ids = [list(batch["input_ids"][i]) for i in keep]
        labels = [list(batch["labels"][i]) for i in keep]
        if not ids:  # a micro-batch of dropped rows still runs (a zero-loss dummy row) to keep DDP in step
            ids, labels = [[pad_id]], [[IGNORE]]
        out = pad_batch(ids, labels, pad_id)
        out["dropped"] = torch.tensor(len(batch["too_long"]) - len(keep))
        out["rows"] = torch.tensor(len(keep))
        return out

    return fn
