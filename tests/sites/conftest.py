"""One offline-web server (and, for browser tests, one Chromium) per test session."""

from __future__ import annotations

from datetime import date

import pytest

from sites.server import SitesServer

TODAY = date(2027, 1, 10)


@pytest.fixture(scope="session")
def server():
    with SitesServer(port=0, oracle_port=0, today=TODAY, seed=0) as srv:
        yield srv


@pytest.fixture(scope="session")
async def browser(server):
    webenv = pytest.importorskip("webenv.browser")
    async with webenv.Browser.launch(host_map=server.host_map()) as b:
        yield b


@pytest.fixture(autouse=True)
def _no_faults(server):
    yield
    server.faults.clear()
