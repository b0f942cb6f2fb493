"""Task fixtures for the scripted-teacher tests; the offline web and Chromium are tests/conftest.py's."""

from __future__ import annotations

import pytest

from tests.conftest import OFFLINE_TODAY as TODAY


@pytest.fixture(scope="session")
def arena_tasks(sites_server):
    from bench.teacher import for_port
    from tasks.sets import load_tasks

    return for_port(load_tasks("bookingarena-local", today=TODAY), sites_server.port)
