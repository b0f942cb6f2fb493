"""One test site for the session (Ray comes from tests/conftest.py: one per test run)."""

from __future__ import annotations

import pytest

from tests.actors.support import WalkSite


@pytest.fixture(scope="session")
def walk_site():
    site = WalkSite().start()
    yield site
    site.stop()
