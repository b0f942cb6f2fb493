"""Session fixtures for the policies tests: the tiny model, and one real `transformers serve` on it.

The server is started once per test session through policies.server.ServerProcess
(so the launcher is exercised too) and stopped at the end; tests that kill it
restart it before they return.
"""

from __future__ import annotations

import pytest

from policies.server import ServerProcess
from policies.specs import HfServeSpec
from tests.support.tiny_model import default_tiny_model


@pytest.fixture(scope="session")
def tiny_model():
    return default_tiny_model()


@pytest.fixture(scope="session")
def hf_server(tiny_model):
    server = ServerProcess(HfServeSpec(path=str(tiny_model), max_model_len=2048), startup_timeout_s=180)
    server.start()
    try:
        yield server
    finally:
        server.stop()
