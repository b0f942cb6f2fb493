"""The offline web and its Chromium come from tests/conftest.py: one of each per test run."""

from __future__ import annotations

import pytest

from tests.conftest import OFFLINE_TODAY as TODAY  # noqa: F401 - tests import TODAY from here


@pytest.fixture(scope="session")
def server(sites_server):
    return sites_server  # one offline web per test run (tests/conftest.py)


@pytest.fixture(scope="session")
def browser(sites_browser):
    return sites_browser


@pytest.fixture(autouse=True)
def _no_faults(server):
    yield
    server.faults.clear()
