"""Fixtures for webenv tests: one real Chromium and one static page server per test session.

The server (127.0.0.1, a free port) serves tests/webenv/pages/ plus three special paths:
/hang (headers and half a page, then nothing until the session ends), /download.bin
(an attachment) and /pixel.png (an empty image); `seen` and `session_header` record requests. The browser maps the
names site-a.test and site-b.test to 127.0.0.1, so pages have two origins like the
offline web's sites. Copy this pattern: session-scoped, real parts, nothing mocked.
"""

from __future__ import annotations

import threading
from functools import partial
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

from webenv import Browser, UrlPolicy

PAGES = Path(__file__).parent / "pages"
HOSTS = {"site-a.test": "127.0.0.1", "site-b.test": "127.0.0.1"}


class _Handler(SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:  # quiet
        pass

    def do_GET(self) -> None:
        self.server.seen.append(self.path)
        self.server.headers[self.path] = self.headers.get("X-Rollwright-Session")
        if self.path.startswith("/hang"):
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.end_headers()
            self.wfile.write(b"<!doctype html><title>Slow page</title><h1>Half a page</h1><a href='/second.html'>Go on</a>")
            self.wfile.flush()
            self.server.stop.wait(60)
            return
        if self.path.startswith("/download.bin"):
            body = b"\0" * 1024
            self.send_response(200)
            self.send_header("Content-Type", "application/octet-stream")
            self.send_header("Content-Disposition", "attachment; filename=file.bin")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            return
        if self.path.startswith("/pixel.png"):
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()


class PageServer:
    """A threaded static server on 127.0.0.1; `url(path, host)` builds page URLs, `seen` lists paths asked for."""

    def __init__(self) -> None:
        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), partial(_Handler, directory=str(PAGES)))
        self.httpd.daemon_threads = True
        self.httpd.seen = []
        self.httpd.headers = {}
        self.httpd.stop = threading.Event()
        self.port = self.httpd.server_address[1]
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def seen(self) -> list[str]:
        return self.httpd.seen

    @property
    def session_header(self) -> dict[str, str | None]:
        """path -> the X-Rollwright-Session header it was requested with (None if absent)."""
        return self.httpd.headers

    def url(self, path: str, host: str = "site-a.test") -> str:
        return f"http://{host}:{self.port}/{path.lstrip('/')}"

    def close(self) -> None:
        self.httpd.stop.set()
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture(scope="session")
def pages() -> PageServer:
    server = PageServer()
    server.thread.start()
    yield server
    server.close()


@pytest.fixture(scope="session")
async def browser() -> Browser:
    async with Browser.launch(headless=True, host_map=HOSTS) as b:
        yield b


@pytest.fixture
def policy() -> UrlPolicy:
    return UrlPolicy.offline(["*.test"])


@pytest.fixture
async def open_session(browser, pages, policy):
    """Factory: `await open_session("form.html", **new_session_kwargs)`; sessions are closed after the test."""
    made = []

    async def make(path: str, host: str = "site-a.test", **kw):
        kw.setdefault("policy", policy)
        s = await browser.new_session(pages.url(path, host), **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        await s.close()
