"""GET over kept-alive HTTP/1.1 connections to one server: what the oracle's readers ask once per step.

Why not httpx: an episode runner reads the oracle after every observation, and httpx's request
machinery (a request and response model, header validation, a connection pool behind anyio) cost
about 1.5 ms of Python per read, measured: 15% of the whole loop's Python time in the scripted
teacher's benchmark (bench/pipeline.py). A read here writes one request on an idle connection and
parses a status line, a few headers and a body of known length. Plain http only, on one host and
port; a connection the server closed while idle (its keep-alive timeout) is replaced and the request
sent once more.
"""

from __future__ import annotations

import asyncio
from urllib.parse import urlsplit


class HttpError(OSError):
    """The server could not be reached, or its answer was not HTTP/1.1 as this client reads it."""


class KeepAliveGet:
    """`await get(path) -> (status, body)` against `base_url` (http://host:port), with fixed headers."""

    def __init__(self, base_url: str, headers: dict[str, str] | None = None, timeout: float = 5.0):
        u = urlsplit(base_url)
        if u.scheme != "http" or not u.hostname:
            raise ValueError(f"KeepAliveGet takes an http://host:port address, not {base_url!r}")
        self.host, self.port, self.timeout = u.hostname, u.port or 80, timeout
        self._prefix = (u.path or "").rstrip("/")
        lines = [f"Host: {u.netloc.rpartition('@')[2]}", *(f"{k}: {v}" for k, v in (headers or {}).items())]
        self._head = "".join(f"{line}\r\n" for line in lines).encode("latin-1")
        self._idle: list[tuple[asyncio.StreamReader, asyncio.StreamWriter]] = []

    async def get(self, path: str) -> tuple[int, bytes]:
        return await asyncio.wait_for(self._get(path), self.timeout)

    async def _get(self, path: str) -> tuple[int, bytes]:
        request = f"GET {self._prefix}{path} HTTP/1.1\r\n".encode("latin-1") + self._head + b"\r\n"
        while self._idle:  # a kept connection may have been closed by the server meanwhile: then a fresh one
            conn = self._idle.pop()
            try:
                return await self._exchange(conn, request)
            except (OSError, asyncio.IncompleteReadError, ValueError):
                conn[1].close()
            except BaseException:  # cut short (the deadline): what is left on it is unknown
                conn[1].close()
                raise
        try:
            conn = await asyncio.open_connection(self.host, self.port)
        except OSError as e:
            raise HttpError(f"GET {path}: cannot connect to {self.host}:{self.port}: {e}") from None
        try:
            return await self._exchange(conn, request)
        except (OSError, asyncio.IncompleteReadError, ValueError) as e:
            conn[1].close()
            raise HttpError(f"GET {path} from {self.host}:{self.port}: {e!r}") from None
        except BaseException:
            conn[1].close()
            raise

    async def _exchange(self, conn: tuple[asyncio.StreamReader, asyncio.StreamWriter],
                        request: bytes) -> tuple[int, bytes]:
        reader, writer = conn
        writer.write(request)
        head = await reader.readuntil(b"\r\n\r\n")
        status_line, *header_lines = head.decode("latin-1").split("\r\n")
        version, status = status_line.split(" ", 2)[:2]
        if not version.startswith("HTTP/1."):
            raise ValueError(f"not an HTTP/1 answer: {status_line[:80]!r}")
        headers = {}
        for line in header_lines:
            if line:
                k, _, v = line.partition(":")
                headers[k.strip().lower()] = v.strip()
        if headers.get("transfer-encoding", "").lower() == "chunked":
            body = await _chunks(reader)
        elif "content-length" in headers:
            body = await reader.readexactly(int(headers["content-length"]))
        else:  # the body runs to the end of the connection
            body = await reader.read()
            headers["connection"] = "close"
        if headers.get("connection", "").lower() == "close" or version == "HTTP/1.0":
            writer.close()
        else:
            self._idle.append(conn)
        return int(status), body

    async def aclose(self) -> None:
        for _, writer in self._idle:
            writer.close()
        self._idle = []


async def _chunks(reader: asyncio.StreamReader) -> bytes:
    out = []
    while True:
        size = int((await reader.readuntil(b"\r\n")).split(b";")[0], 16)
        if size == 0:
            await reader.readuntil(b"\r\n")  # no trailers are sent to us; the chunked body's last line
            return b"".join(out)
        out.append(await reader.readexactly(size))
        await reader.readexactly(2)
