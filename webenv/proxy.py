"""`SafeProxy`: the browser's only way out on the open web, a forward proxy of ours on 127.0.0.1.

Why a proxy, when every request already passes `UrlPolicy.check` in the session: that check
reads URL strings. A public-looking name can resolve to 10.0.0.5 or 127.0.0.1 (an internal
name, or DNS rebinding: a name that answers a public address to whoever checks and a private
one to whoever connects next). Only the party that connects can know where a connection goes,
so the proxy resolves each host itself, refuses the request if any address is off limits
(`webenv.addresses`: loopback, private, link-local, CGNAT, multicast, reserved...), and then
connects to an address it checked, never resolving again.

Pins (`allow_addrs`, exact (address, port) pairs) are the one way through to a local address:
the offline web served under names of the open web (shop.example.com -> 127.0.0.1:8700) pins
its own port, and every other service on loopback (the oracle, Ray) stays unreachable.

Speaks HTTP/1.1: absolute-form requests (`GET http://host/path`, forwarded with the body framed
as the client framed it, answered with `Connection: close`) and `CONNECT host:port` tunnels
(https, wss), nothing else. A refusal is a 403 with a short plain-text reason and an
`X-Rollwright-Refused` header, and is kept in `refusals` (bounded) for the run's summary.
Memory per connection is bounded by `max_head_bytes` and one read buffer; connections beyond
`max_connections` get a 503.
"""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
import time
from collections import deque
from collections.abc import Iterable
from urllib.parse import urlsplit

from webenv.addresses import IPAddress, address_risk, ip_of
from webenv.resolve import ResolveError, Resolver, SystemResolver
from webenv.urlpolicy import UrlPolicy

_CHUNK = 64 * 1024
_HOP = {"connection", "keep-alive", "proxy-connection", "proxy-authorization", "proxy-authenticate", "te",
        "trailer", "upgrade"}


class _Answer(Exception):
    """End a request with this status and reason (refused: count it as a refusal)."""

    def __init__(self, status: int, reason: str, refused: bool = False) -> None:
        super().__init__(reason)
        self.status, self.reason, self.refused = status, reason, refused


def _pin(entry: tuple[str, int] | str) -> tuple[IPAddress, int]:
    """`("127.0.0.1", 8700)`, `"127.0.0.1:8700"` or `"[::1]:8700"` as (address, port)."""
    if isinstance(entry, str):
        host, _, port = entry.rpartition(":")
        entry = (host.strip("[]"), int(port))
    return ipaddress.ip_address(entry[0]), int(entry[1])


def _parse_head(head: bytes) -> tuple[str, list[tuple[str, str]]]:
    """The first line and the header fields of a request or response head."""
    lines = head.decode("latin-1").split("\r\n")
    fields = []
    for line in lines[1:]:
        if not line:
            continue
        name, sep, value = line.partition(":")
        if not sep or not name or name != name.strip() or line[0] in " \t":
            raise _Answer(400, "malformed header line")
        fields.append((name, value.strip()))
    if len(fields) > 200:
        raise _Answer(431, "too many header fields")
    return lines[0], fields


def _get(fields: list[tuple[str, str]], name: str) -> str | None:
    return next((v for k, v in fields if k.lower() == name), None)


def _forwarded(fields: list[tuple[str, str]], host: str | None = None) -> list[str]:
    """Header lines to pass on: hop-by-hop fields (and those `Connection` names) dropped, Host
    set to the target's authority, `Connection: close` added."""
    named = {t.strip().lower() for t in (_get(fields, "connection") or "").split(",")}
    out = [f"{k}: {v}" for k, v in fields
           if k.lower() not in _HOP and k.lower() not in named and not (host and k.lower() == "host")]
    if host:
        out.insert(0, f"Host: {host}")
    return out + ["Connection: close"]


class SafeProxy:
    """An HTTP(S) forward proxy on `host:port` (0: any free port) that resolves names with `resolver`
    (default: the system's), applies `policy` (allow- and deny-lists, schemes), refuses every
    non-public address not pinned in `allow_addrs`, and connects to the address it checked.
    Use `async with SafeProxy(...) as proxy:` or `await proxy.start()` / `await proxy.close()`;
    `proxy.url` is what Chromium's --proxy-server takes."""

    def __init__(self, *, resolver: Resolver | None = None, allow_addrs: Iterable[tuple[str, int] | str] = (),
                 policy: UrlPolicy | None = None, host: str = "127.0.0.1", port: int = 0,
                 connect_timeout_s: float = 10.0, idle_timeout_s: float = 60.0, max_connections: int = 512,
                 max_head_bytes: int = 64 * 1024, max_refusals: int = 1000) -> None:
        self.resolver = resolver or SystemResolver()
        self.allow_addrs = {_pin(a) for a in allow_addrs}
        self.policy = policy
        self.host, self.port, self._port = host, port, port  # _port: the one asked for (0: any, on each start)
        self.connect_timeout_s = connect_timeout_s  # resolving and connecting, each
        self.idle_timeout_s = idle_timeout_s  # no byte either way for this long ends a connection
        self.max_connections = max_connections
        self.max_head_bytes = max_head_bytes
        self.refusals: deque[tuple[str, str]] = deque(maxlen=max_refusals)  # (host, reason), the latest
        self.refused_total = 0
        self._server: asyncio.Server | None = None
        self._tasks: set[asyncio.Task] = set()

    # ----- life cycle ---------------------------------------------------------------------------
    @property
    def started(self) -> bool:
        return self._server is not None

    @property
    def url(self) -> str:
        if self._server is None:
            raise RuntimeError("SafeProxy.url before start()")
        return f"http://{self.host}:{self.port}"

    async def start(self) -> SafeProxy:
        if self._server is None:
            self._server = await asyncio.start_server(self._serve, self.host, self._port, limit=self.max_head_bytes)
            self.port = self._server.sockets[0].getsockname()[1]
        return self

    async def close(self) -> None:
        if self._server is None:
            return
        self._server.close()
        for t in list(self._tasks):
            t.cancel()
        await asyncio.gather(*self._tasks, return_exceptions=True)
        await self._server.wait_closed()
        self._server = None

    async def __aenter__(self) -> SafeProxy:
        return await self.start()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    def allow(self, ip: str, port: int) -> None:
        """Pin one more (address, port) (a site server that started after the proxy)."""
        self.allow_addrs.add(_pin((ip, port)))

    # ----- the checks ---------------------------------------------------------------------------
    def _refuse(self, host: str, reason: str) -> _Answer:
        self.refused_total += 1
        self.refusals.append((host, reason))
        return _Answer(403, reason, refused=True)

    async def admit(self, url: str, host: str, port: int) -> list[IPAddress]:
        """The addresses a request for `url` (at `host:port`) may connect to, or raises the refusal."""
        reason = self.policy.check(url) if self.policy is not None else None
        if reason:
            raise self._refuse(host, reason)
        literal = ip_of(host)
        if literal is not None:
            ips = [literal]
        else:
            try:
                ips = await asyncio.wait_for(self.resolver.resolve(host, port), self.connect_timeout_s)
            except (TimeoutError, ResolveError) as e:
                raise _Answer(502, f"cannot resolve {host}: {str(e) or 'timed out'}") from None
        for ip in ips:
            risk = address_risk(ip)
            if risk and (ip, port) not in self.allow_addrs:
                why = f"{risk} address {ip}" if literal is not None else f"{host} resolves to {risk} address {ip}"
                raise self._refuse(host, f"{why}, which is refused")
        return ips

    async def _connect(self, host: str, ips: list[IPAddress], port: int) -> tuple[asyncio.StreamReader,
                                                                                  asyncio.StreamWriter]:
        """A connection to the first of the checked addresses that answers (a literal: no lookup)."""
        for ip in ips:
            try:
                return await asyncio.wait_for(asyncio.open_connection(str(ip), port, limit=self.max_head_bytes),
                                              self.connect_timeout_s)
            except (TimeoutError, OSError):
                continue
        raise _Answer(502, f"cannot connect to {host}:{port}")

    # ----- one client connection ----------------------------------------------------------------
    async def _serve(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        task = asyncio.current_task()
        self._tasks.add(task)
        try:
            if len(self._tasks) > self.max_connections:
                raise _Answer(503, "too many connections")
            head = await asyncio.wait_for(reader.readuntil(b"\r\n\r\n"), self.idle_timeout_s)
            line, fields = _parse_head(head)
            method, target, _version = (line.split(" ") + ["", ""])[:3]
            if method.upper() == "CONNECT":
                await self._tunnel(target, reader, writer)
            else:
                await self._forward(method, target, fields, reader, writer)
        except _Answer as a:
            await self._answer(writer, a)
        except asyncio.LimitOverrunError:
            await self._answer(writer, _Answer(431, "request head too large"))
        except (TimeoutError, asyncio.IncompleteReadError, ConnectionError, OSError):
            pass  # the client or the server went away or went quiet: nothing to tell anyone
        finally:
            writer.close()
            self._tasks.discard(task)

    async def _answer(self, writer: asyncio.StreamWriter, a: _Answer) -> None:
        reason = "".join(c if " " <= c < "\x7f" else "?" for c in a.reason)[:300]
        body = f"{'refused by the proxy' if a.refused else 'proxy error'}: {reason}\n".encode()
        head = [f"HTTP/1.1 {a.status} {'Forbidden' if a.status == 403 else 'Error'}",
                "Content-Type: text/plain; charset=utf-8", f"Content-Length: {len(body)}", "Connection: close"]
        if a.refused:
            head.append(f"X-Rollwright-Refused: {reason}")
        with contextlib.suppress(ConnectionError, OSError):
            writer.write(("\r\n".join(head) + "\r\n\r\n").encode() + body)
            await self._drain(writer)

    async def _tunnel(self, target: str, reader: asyncio.StreamReader,
                      writer: asyncio.StreamWriter) -> None:
        try:
            parts = urlsplit(f"//{target}")
            host, port = (parts.hostname or "").rstrip(".").lower(), parts.port
        except ValueError:
            raise _Answer(400, f"malformed CONNECT target {target[:100]!r}") from None
        if not host or port is None or parts.path or parts.username:
            raise _Answer(400, f"malformed CONNECT target {target[:100]!r}")
        ips = await self.admit(f"https://{target}/", host, port)
        up_r, up_w = await self._connect(host, ips, port)
        try:
            writer.write(b"HTTP/1.1 200 Connection Established\r\n\r\n")
            await self._drain(writer)
            await self._splice((reader, writer), (up_r, up_w))
        finally:
            up_w.close()

    async def _forward(self, method: str, target: str, fields: list[tuple[str, str]],
                       reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        try:
            parts = urlsplit(target)
            scheme, host, port = parts.scheme.lower(), (parts.hostname or "").rstrip(".").lower(), parts.port
        except ValueError:
            raise _Answer(400, f"malformed request target {target[:100]!r}") from None
        if not scheme:
            raise _Answer(400, "not a proxy request (absolute URL or CONNECT expected)")
        if scheme == "https":
            raise _Answer(400, "https goes through CONNECT")
        if scheme != "http":
            raise self._refuse(host or target[:100], f"{scheme}: URLs are refused (http and https only)")
        if not host:
            raise _Answer(400, "request target without a host")
        length, coding = _get(fields, "content-length"), (_get(fields, "transfer-encoding") or "").lower()
        chunked = coding.replace(" ", "").endswith("chunked")
        if (coding and not chunked) or (length is not None and (chunked or not length.isdigit())):
            raise _Answer(400, "ambiguous request body framing")  # what a smuggled second request hides in
        port = port or 80
        ips = await self.admit(target, host, port)
        up_r, up_w = await self._connect(host, ips, port)
        path = (parts.path or "/") + (f"?{parts.query}" if parts.query else "")
        lines = [f"{method} {path} HTTP/1.1", *_forwarded(fields, parts.netloc.rpartition("@")[2])]
        up_w.write(("\r\n".join(lines) + "\r\n\r\n").encode("latin-1"))
        body = asyncio.ensure_future(self._body(reader, up_w, length, chunked))  # while the answer comes
        try:
            await self._respond(method.upper() == "HEAD", up_r, writer)
        finally:
            body.cancel()
            await asyncio.gather(body, return_exceptions=True)
            up_w.close()

    async def _respond(self, head_only: bool, up_r: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        """The server's answer to the client: interim 1xx heads, then the final head (hop-by-hop fields
        dropped, `Connection: close`) and its body, framed as the server framed it, so a server that
        keeps the connection open does not hold the client until the idle deadline."""
        while True:
            line, fields = _parse_head(await self._read(up_r.readuntil(b"\r\n\r\n")))
            parts = line.split(" ")
            if not line.startswith("HTTP/") or len(parts) < 2 or not parts[1].isdigit():
                raise _Answer(502, "malformed response from the server")
            status = int(parts[1])
            writer.write(("\r\n".join([line, *_forwarded(fields)]) + "\r\n\r\n").encode("latin-1"))
            if not 100 <= status < 200 or status == 101:
                break
        if head_only or status in (101, 204, 304):
            await self._drain(writer)
            return
        length = _get(fields, "content-length")
        chunked = "chunked" in (_get(fields, "transfer-encoding") or "").lower()
        length = length if length and length.isdigit() and not chunked else None
        await self._body(up_r, writer, length, chunked, to_eof=not chunked and length is None)

    # ----- moving bytes -------------------------------------------------------------------------
    async def _read(self, coro) -> bytes:
        return await asyncio.wait_for(coro, self.idle_timeout_s)

    async def _drain(self, writer: asyncio.StreamWriter) -> None:
        """Wait for the peer to take what was written (the back-pressure that keeps buffers small), but
        not for ever: a peer that stops reading is as gone as one that stops writing."""
        await asyncio.wait_for(writer.drain(), self.idle_timeout_s)

    async def _body(self, src: asyncio.StreamReader, dst: asyncio.StreamWriter, length: str | None, chunked: bool,
                    to_eof: bool = False) -> None:
        """Copy one message body as its head framed it (a length, chunks, or until the end)."""
        if chunked:
            while True:
                size_line = await self._read(src.readuntil(b"\r\n"))
                dst.write(size_line)
                try:
                    size = int(size_line.split(b";", 1)[0].strip(), 16)
                except ValueError:
                    raise ConnectionError("malformed chunk size") from None
                if size == 0:
                    while (trailer := await self._read(src.readuntil(b"\r\n"))) != b"\r\n":
                        dst.write(trailer)
                    dst.write(trailer)
                    break
                await self._copy(src, dst, size + 2)
        elif length is not None:
            await self._copy(src, dst, int(length))
        elif to_eof:
            await self._copy(src, dst, None)
        await self._drain(dst)

    async def _copy(self, src: asyncio.StreamReader, dst: asyncio.StreamWriter, n: int | None) -> None:
        """`n` bytes (None: until the end) from src to dst, waiting for dst to take each read."""
        while n is None or n > 0:
            data = await self._read(src.read(_CHUNK if n is None else min(n, _CHUNK)))
            if not data:
                if n is None:
                    return
                raise asyncio.IncompleteReadError(b"", n)
            dst.write(data)
            await self._drain(dst)
            if n is not None:
                n -= len(data)

    async def _splice(self, a: tuple[asyncio.StreamReader, asyncio.StreamWriter],
                      b: tuple[asyncio.StreamReader, asyncio.StreamWriter]) -> None:
        """Both directions of a tunnel until both ends closed; quiet for idle_timeout_s in both ends it."""
        last = [time.monotonic()]

        async def pump(src: asyncio.StreamReader, dst: asyncio.StreamWriter) -> None:
            while True:
                try:
                    data = await asyncio.wait_for(src.read(_CHUNK), self.idle_timeout_s)
                except TimeoutError:
                    if time.monotonic() - last[0] < self.idle_timeout_s:
                        continue  # the other direction is busy (a socket that only pushes)
                    raise
                if not data:
                    if dst.can_write_eof():
                        dst.write_eof()
                    return
                last[0] = time.monotonic()
                dst.write(data)
                await self._drain(dst)

        pumps = [asyncio.ensure_future(pump(a[0], b[1])), asyncio.ensure_future(pump(b[0], a[1]))]
        try:
            await asyncio.gather(*pumps)
        finally:
            for p in pumps:
                p.cancel()
            await asyncio.gather(*pumps, return_exceptions=True)
