"""Shared fixtures: one inventory (real SQLite, built once per day and cached), the benchmark, a generated set."""

from __future__ import annotations

import datetime as dt

import pytest

from sites.inventory import Inventory, cached_inventory
from tasks.bookingarena import INVENTORY_SEED, bookingarena_local
from tasks.generator import generate

TODAY = dt.date(2027, 1, 10)


@pytest.fixture(scope="session")
def today() -> dt.date:
    return TODAY


@pytest.fixture(scope="session")
def inventory() -> Inventory:
    return Inventory(cached_inventory(seed=INVENTORY_SEED, today=TODAY))


@pytest.fixture(scope="session")
def bench(inventory):
    return bookingarena_local(today=TODAY, port=8700)


@pytest.fixture(scope="session")
def generated(inventory):
    return generate(800, seed=7, today=TODAY, inventory=inventory)
