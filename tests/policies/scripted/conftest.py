"""One offline-web server and one Chromium for the scripted-teacher tests (the tests/sites pattern)."""

from __future__ import annotations

import datetime as dt

import pytest

TODAY = dt.date(2027, 1, 10)


@pytest.fixture(scope="session")
def sites_server():
    from sites.server import SitesServer

    with SitesServer(port=0, oracle_port=0, today=TODAY, seed=0) as srv:
        yield srv


@pytest.fixture(scope="session")
async def sites_browser(sites_server):
    webenv = pytest.importorskip("webenv.browser")
    async with webenv.Browser.launch(host_map=sites_server.host_map()) as b:
        yield b


@pytest.fixture(scope="session")
def arena_tasks(sites_server):
    from bench.teacher import for_port
    from tasks.sets import load_tasks

    return for_port(load_tasks("bookingarena-local", today=TODAY), sites_server.port)
