"""A tiny site for the politeness and bot-check tests: real HTTP (uvicorn on 127.0.0.1), every page load
recorded at the server with its time, host and user agent, so a test measures spacing where a site's
operator would.

Paths: /page (a small page with an image: one page load, one subresource), /slow (answers after 0.3 s;
`max_inflight` counts the most it served at once), /busy (429 with Retry-After: 1), /oops (503),
/plant/<name> (a page the test plants, with its status).
"""

from __future__ import annotations

import asyncio
import time
from dataclasses import dataclass

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, Response
from starlette.routing import Route

from tests.support.thread_server import ThreadServer


@dataclass
class Hit:
    """One request as the server saw it: its time (monotonic), host, path with query, user agent."""

    t: float
    host: str
    path: str
    user_agent: str


class PoliteSite:
    def __init__(self, planted: dict[str, tuple[int, str]] | None = None) -> None:
        self.hits: list[Hit] = []
        self.inflight = 0
        self.max_inflight = 0
        self.planted = dict(planted or {})
        app = Starlette(routes=[Route("/page", self._page), Route("/slow", self._slow), Route("/busy", self._busy),
                                Route("/oops", self._oops), Route("/pixel.png", self._pixel),
                                Route("/plant/{name}", self._plant)])
        self._http = ThreadServer(app)
        self.port = self._http.port

    def start(self) -> PoliteSite:
        self._http.start()
        return self

    def stop(self) -> None:
        self._http.stop()

    def url(self, path: str, host: str = "site-a.test") -> str:
        return f"http://{host}:{self.port}{path}"

    def times(self, host: str, path: str = "") -> list[float]:
        return [h.t for h in self.hits if h.host == host and h.path.startswith(path)]

    def _hit(self, request: Request) -> None:
        u = request.url
        self.hits.append(Hit(time.monotonic(), u.hostname or "", u.path + (f"?{u.query}" if u.query else ""),
                             request.headers.get("user-agent", "")))

    async def _page(self, request: Request) -> Response:
        self._hit(request)
        return HTMLResponse("<title>A page</title><h1>Rooms</h1><img src='/pixel.png' alt='pic'>"
                            "<a href='/page?next=1'>Next</a>")

    async def _pixel(self, request: Request) -> Response:
        self._hit(request)
        return Response(status_code=204)

    async def _slow(self, request: Request) -> Response:
        self._hit(request)
        self.inflight += 1
        self.max_inflight = max(self.max_inflight, self.inflight)
        try:
            await asyncio.sleep(0.3)
        finally:
            self.inflight -= 1
        return HTMLResponse("<title>Slow</title><p>took a while</p>")

    async def _busy(self, request: Request) -> Response:
        self._hit(request)
        return HTMLResponse("<title>Too Many Requests</title>", status_code=429, headers={"Retry-After": "1"})

    async def _oops(self, request: Request) -> Response:
        self._hit(request)
        return HTMLResponse("<title>Error</title><p>server error</p>", status_code=503)

    async def _plant(self, request: Request) -> Response:
        self._hit(request)
        status, body = self.planted[request.path_params["name"]]
        return HTMLResponse(body, status_code=status)
