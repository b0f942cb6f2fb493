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


@pytest.fixture(scope="session")
def page_server():
    """The pages in tests/policies/pages on 127.0.0.1 (a free port), as the site staylane.test."""
    import threading
    from functools import partial
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
    from pathlib import Path

    class Quiet(SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = ThreadingHTTPServer(("127.0.0.1", 0), partial(Quiet, directory=str(Path(__file__).parent / "pages")))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://staylane.test:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()
        httpd.server_close()


@pytest.fixture(scope="session")
async def browser():
    webenv = pytest.importorskip("webenv.browser", reason="webenv's browser has not landed")
    async with webenv.Browser.launch(host_map={"staylane.test": "127.0.0.1"}) as b:
        yield b
