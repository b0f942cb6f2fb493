"""A Starlette app served by uvicorn on 127.0.0.1 from a thread of the test process.

Why shared: the small test sites (tests/actors/support.py's WalkSite, tests/webenv/polite_site.py's
PoliteSite) differ in their pages only; starting and stopping a real server the same way keeps their
waits alike.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import uvicorn

from tests.support.scripted_llm import free_port


class ThreadServer:
    def __init__(self, app: Any) -> None:
        self.port = free_port()
        self._server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="error"))
        self._thread = threading.Thread(target=self._server.run, daemon=True)

    def start(self) -> None:
        self._thread.start()
        while not self._server.started:
            time.sleep(0.02)

    def stop(self) -> None:
        self._server.should_exit = True
        self._thread.join(timeout=10)
