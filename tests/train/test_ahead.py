"""train.loop.Ahead: the first batch is fetched while the worker loads its model, and nothing is lost."""

from __future__ import annotations

import threading

import pytest

from train.loop import Ahead


def test_the_first_item_is_fetched_before_it_is_asked_for_and_the_rest_follow_in_order():
    fetched = threading.Event()

    def items():
        fetched.set()
        yield from range(4)

    it = Ahead(items())
    assert fetched.wait(10)  # pulled in the background, before any next()
    assert next(it, None) == 0 and list(it) == [1, 2, 3] and next(it, None) is None


def test_an_empty_source_ends_at_once_and_an_error_comes_out_where_the_item_is_asked_for():
    assert next(Ahead(iter([])), None) is None

    def broken():
        raise RuntimeError("shard read failed")
        yield  # pragma: no cover

    it = Ahead(broken())
    with pytest.raises(RuntimeError, match="shard read failed"):
        next(it)
