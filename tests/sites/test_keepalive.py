"""The oracle's reader keeps its connections: many reads, one connection each at a time; a connection the
server dropped while idle is replaced without the read failing; chunked and sized bodies both read."""

from __future__ import annotations

import asyncio

import pytest

from sites.keepalive import HttpError, KeepAliveGet
from sites.oracle import OracleClient


class _Server:
    """HTTP/1.1 on loopback that counts connections; `drop_after` closes each one after that many answers
    without telling (as a keep-alive timeout does)."""

    def __init__(self, drop_after: int = 0, chunked: bool = False) -> None:
        self.connections, self.requests, self.drop_after, self.chunked = 0, [], drop_after, chunked

    async def handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        self.connections += 1
        answered = 0
        try:
            while True:
                head = (await reader.readuntil(b"\r\n\r\n")).decode()
                self.requests.append(head)
                body = head.split(" ")[1].encode()
                if self.chunked:
                    writer.write(b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n"
                                 + b"%x\r\n%s\r\n0\r\n\r\n" % (len(body), body))
                else:
                    writer.write(b"HTTP/1.1 200 OK\r\nContent-Length: %d\r\n\r\n%s" % (len(body), body))
                await writer.drain()
                answered += 1
                if self.drop_after and answered >= self.drop_after:
                    break
        except asyncio.IncompleteReadError:
            pass
        writer.close()

    async def __aenter__(self) -> str:
        self.srv = await asyncio.start_server(self.handle, "127.0.0.1", 0)
        return f"http://127.0.0.1:{self.srv.sockets[0].getsockname()[1]}"

    async def __aexit__(self, *exc: object) -> None:
        self.srv.close()


async def test_reads_reuse_connections_and_send_the_fixed_headers():
    srv = _Server()
    async with srv as url:
        c = KeepAliveGet(url, {"X-Key": "k1"})
        assert [await c.get(f"/a/{i}") for i in range(20)] == [(200, f"/a/{i}".encode()) for i in range(20)]
        assert srv.connections == 1 and all("X-Key: k1" in r for r in srv.requests)
        got = await asyncio.gather(*(c.get(f"/b/{i}") for i in range(4)))  # at once: a connection each
        assert got == [(200, f"/b/{i}".encode()) for i in range(4)] and srv.connections <= 5
        await c.aclose()


@pytest.mark.parametrize("chunked", [False, True])
async def test_a_connection_dropped_while_idle_is_replaced(chunked):
    srv = _Server(drop_after=1, chunked=chunked)
    async with srv as url:
        c = KeepAliveGet(url)
        for i in range(5):
            await asyncio.sleep(0.01)  # the server's close has arrived on the kept connection
            assert await c.get(f"/p{i}") == (200, f"/p{i}".encode())
        assert srv.connections == 5
        await c.aclose()


async def test_an_unreachable_server_is_an_error():
    probe = await asyncio.start_server(lambda r, w: None, "127.0.0.1", 0)
    port = probe.sockets[0].getsockname()[1]
    probe.close()
    await probe.wait_closed()
    with pytest.raises(HttpError, match="cannot connect"):
        await KeepAliveGet(f"http://127.0.0.1:{port}").get("/x")


async def test_the_oracle_client_reads_states_and_unknown_sessions(server):
    import httpx

    sid = "keepalive-reader"
    httpx.get(f"http://127.0.0.1:{server.port}/", headers={"Host": "staylane.test", "X-Rollwright-Session": sid})
    oc = OracleClient(server.oracle_url)
    try:
        states = [await oc.state(sid) for _ in range(3)]
        assert all(s is not None and s.site == "staylane" for s in states)
        assert await oc.state("no-such-session") is None
    finally:
        await oc.aclose()
