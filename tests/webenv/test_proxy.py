"""SafeProxy: every non-public address refused after resolution (names mapped to 127.0.0.1 by the test
resolver stand in for DNS rebinding and internal names), pinned (address, port) pairs served, the URL
policy applied there too, and Chromium's traffic, loopback included, going through it."""

from __future__ import annotations

import asyncio
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from tests.webenv.helpers import find
from webenv import Browser, UrlPolicy, parse_action
from webenv.challenge import detect_challenge
from webenv.proxy import SafeProxy
from webenv.resolve import StaticResolver, SystemResolver

PAGE = """<!doctype html><title>Shop</title><h1>Shop home</h1>
<a href="http://internal.example.com:{oracle}/secret">Internal</a> <a href="/download.bin">Get file</a>
<p id="out">pending</p><iframe src="http://internal.example.com:{oracle}/frame"></iframe>
<script>fetch("http://internal.example.com:{oracle}/api").then(r => "status " + r.status, () => "fetch failed")
  .then(t => document.getElementById("out").textContent = t)</script>"""


class _Site(BaseHTTPRequestHandler):
    """The shop (a page, an echo, a download) or, on its own port, the oracle (records every path)."""

    protocol_version = "HTTP/1.1"

    def log_message(self, *args) -> None:
        pass

    def _send(self, body: bytes, ctype: str = "text/html", extra: dict | None = None) -> None:
        self.send_response(200)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self) -> None:
        self.server.seen.append(self.path)
        if self.path.startswith("/download.bin"):
            self._send(b"\0" * 512, "application/octet-stream", {"Content-Disposition": "attachment; filename=f.bin"})
        else:
            self._send(self.server.page.encode())

    def do_POST(self) -> None:
        self.server.seen.append(self.path)
        self._send(b"echo:" + self.rfile.read(int(self.headers["Content-Length"])), "text/plain")


def _serve(page: str = "") -> ThreadingHTTPServer:
    srv = ThreadingHTTPServer(("127.0.0.1", 0), _Site)
    srv.daemon_threads, srv.seen, srv.page = True, [], page
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    return srv


@pytest.fixture(scope="module")
def sites():
    oracle = _serve("oracle")
    shop = _serve(PAGE.format(oracle=oracle.server_address[1]))
    yield shop, oracle
    for s in (shop, oracle):
        s.shutdown()
        s.server_close()


NAMES = {"shop.example.com": "127.0.0.1", "internal.example.com": "127.0.0.1", "tunnel.example.com": "127.0.0.1",
         "rebind.example.com": ["93.184.216.34", "10.0.0.7"], "meta.example.com": "169.254.169.254",
         "v6.example.com": "::ffff:192.168.0.1"}


@pytest.fixture(scope="module")
async def proxy(sites):
    """No URL policy: what it refuses, the address check alone refused. Only the shop's port is pinned."""
    async with SafeProxy(resolver=StaticResolver(NAMES), allow_addrs=[("127.0.0.1", sites[0].server_address[1])],
                         connect_timeout_s=10.0, idle_timeout_s=30.0) as p:
        yield p


async def ask(proxy: SafeProxy, head: str, body: bytes = b"") -> tuple[int, dict[str, str], bytes]:
    """One raw request to the proxy; the proxy closes after answering."""
    r, w = await asyncio.open_connection("127.0.0.1", proxy.port)
    w.write(head.encode() + b"\r\n\r\n" + body)
    await w.drain()
    data = await asyncio.wait_for(r.read(), 20)
    w.close()
    top, _, rest = data.partition(b"\r\n\r\n")
    lines = top.decode().split("\r\n")
    headers = {k.lower(): v.strip() for k, _, v in (ln.partition(":") for ln in lines[1:])}
    return int(lines[0].split()[1]), headers, rest


def get(url: str) -> str:
    return f"GET {url} HTTP/1.1\r\nHost: x"


@pytest.mark.parametrize("host, why", [
    ("127.0.0.1", "loopback"), ("127.1", "loopback"), ("[::1]", "loopback"), ("[::ffff:127.0.0.1]", "loopback"),
    ("10.1.2.3", "private"), ("172.16.0.1", "private"), ("192.168.1.1", "private"),
    ("169.254.169.254", "link-local"), ("100.64.1.1", "CGNAT"), ("224.0.0.1", "multicast"),
    ("0.0.0.0", "unspecified"), ("240.0.0.1", "reserved"), ("[fe80::1]", "link-local"), ("[fc00::1]", "private"),
    ("[2002:7f00:1::]", "loopback"), ("[64:ff9b::a00:1]", "private"),  # 6to4 and NAT64 forms
    ("rebind.example.com", "10.0.0.7"),  # one public and one private answer: refused
    ("meta.example.com", "link-local"), ("v6.example.com", "private"),
    ("internal.example.com", "loopback"),  # on loopback, on a port not pinned (the oracle's)
])
async def test_non_public_addresses_refused(proxy, sites, host, why):
    oracle = sites[1]
    status, headers, body = await ask(proxy, get(f"http://{host}:{oracle.server_address[1]}/state"))
    assert status == 403 and why in headers["x-rollwright-refused"] and why in body.decode()
    assert proxy.refusals[-1] == (host.strip("[]"), headers["x-rollwright-refused"])
    assert "/state" not in oracle.seen


async def test_connect_to_unpinned_loopback_port_refused(proxy, sites):
    for target in (f"internal.example.com:{sites[1].server_address[1]}", "127.0.0.1:22", "[::1]:443"):
        status, headers, _ = await ask(proxy, f"CONNECT {target} HTTP/1.1\r\nHost: {target}")
        assert status == 403 and "loopback" in headers["x-rollwright-refused"], target


async def test_other_schemes_refused_and_unknown_names_fail(proxy):
    for url in ("ftp://shop.example.com/file", "ws://shop.example.com/socket", "gopher://shop.example.com/"):
        status, headers, _ = await ask(proxy, get(url))
        assert status == 403 and "http and https only" in headers["x-rollwright-refused"], url
    status, _, body = await ask(proxy, "GET /etc HTTP/1.1\r\nHost: shop.example.com")  # not a proxy request
    assert status == 400 and b"not a proxy request" in body
    status, headers, body = await ask(proxy, get("http://unknown.example.com/"))  # not in the table
    assert status == 502 and b"cannot resolve" in body and "x-rollwright-refused" not in headers


async def test_pinned_name_loads_and_forwards_bodies(proxy, sites):
    shop = sites[0]
    port = shop.server_address[1]
    status, headers, body = await ask(proxy, get(f"http://shop.example.com:{port}/?q=1"))
    assert status == 200 and b"Shop home" in body and headers["connection"] == "close"
    assert "/?q=1" in shop.seen
    status, _, body = await ask(proxy, f"POST http://shop.example.com:{port}/echo HTTP/1.1\r\nHost: x\r\n"
                                       f"Content-Length: 5\r\nProxy-Connection: keep-alive", b"hello")
    assert status == 200 and body == b"echo:hello"
    status, _, _ = await ask(proxy, get(f"http://shop.example.com:{port + 1 if port < 65535 else 1}/"))
    assert status == 403  # the pin is one port, not the address


async def test_response_framed_as_the_server_framed_it():
    """A server that ignores `Connection: close` and keeps its socket open: the client still gets the whole
    answer (length or chunks) at once, not at the idle deadline; the request reaches it in origin form."""
    heads, hold = [], asyncio.Event()

    async def keep_open(r: asyncio.StreamReader, w: asyncio.StreamWriter) -> None:
        head = (await r.readuntil(b"\r\n\r\n")).decode()
        heads.append(head)
        if head.startswith("GET /chunks"):
            w.write(b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\nKeep-Alive: timeout=99\r\n\r\n"
                    b"3\r\nabc\r\n2;x=1\r\nde\r\n0\r\n\r\n")
        else:
            w.write(b"HTTP/1.1 100 Continue\r\n\r\nHTTP/1.1 200 OK\r\nContent-Length: 4\r\n\r\nbody")
        await w.drain()
        await hold.wait()
        w.close()

    server = await asyncio.start_server(keep_open, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    async with SafeProxy(resolver=StaticResolver(NAMES), allow_addrs=[("127.0.0.1", port)], idle_timeout_s=60) as p:
        status, _, body = await ask(p, f"GET http://shop.example.com:{port}/len?a=1 HTTP/1.1\r\nHost: evil.test\r\n"
                                       f"Proxy-Connection: keep-alive\r\nConnection: x-hop\r\nX-Hop: 1")
        assert status == 100 and body.endswith(b"\r\n\r\nbody")
        status, headers, body = await ask(p, get(f"http://shop.example.com:{port}/chunks"))
        assert status == 200 and body == b"3\r\nabc\r\n2;x=1\r\nde\r\n0\r\n\r\n" and "keep-alive" not in headers
        hold.set()
    server.close()
    first = heads[0].split("\r\n")
    assert first[0] == "GET /len?a=1 HTTP/1.1" and f"Host: shop.example.com:{port}" in first
    assert "Connection: close" in first and not any(h.lower().startswith(("proxy-", "x-hop")) for h in first)


async def test_connect_tunnel_to_pinned_server_and_connection_bound():
    async def echo(r: asyncio.StreamReader, w: asyncio.StreamWriter) -> None:
        w.write(b"echo " + await r.readexactly(4))
        await w.drain()
        w.close()

    server = await asyncio.start_server(echo, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    async with SafeProxy(resolver=StaticResolver(NAMES), allow_addrs=[f"127.0.0.1:{port}"], max_connections=1) as p:
        r, w = await asyncio.open_connection("127.0.0.1", p.port)
        w.write(f"CONNECT tunnel.example.com:{port} HTTP/1.1\r\nHost: tunnel.example.com:{port}\r\n\r\n".encode())
        assert (await asyncio.wait_for(r.readuntil(b"\r\n\r\n"), 10)).startswith(b"HTTP/1.1 200")
        assert (await ask(p, get("http://shop.example.com/")))[0] == 503  # the tunnel holds the one connection
        w.write(b"ping")
        assert await asyncio.wait_for(r.read(), 10) == b"echo ping"  # the tunnel closes when the server does
        w.close()
    server.close()


async def test_system_resolver_answers_checked_too(sites):
    """Names the table lacks go to the system's resolver; what it answers for `localhost` is refused."""
    async with SafeProxy(resolver=StaticResolver(NAMES, fallback=SystemResolver())) as p:
        status, headers, _ = await ask(p, get(f"http://localhost:{sites[1].server_address[1]}/state"))
        assert status == 403 and "localhost resolves to loopback" in headers["x-rollwright-refused"]
    assert "/state" not in sites[1].seen


async def test_resolves_once_and_connects_to_what_it_checked(sites):
    """DNS rebinding: the second answer (private) would win if the proxy resolved again to connect."""
    port = sites[0].server_address[1]

    class Rebinding(StaticResolver):
        calls = 0

        async def resolve(self, host, p):
            Rebinding.calls += 1
            return await super().resolve("shop.example.com" if Rebinding.calls == 1 else "rebind.example.com", p)

    async with SafeProxy(resolver=Rebinding(NAMES), allow_addrs=[("127.0.0.1", port)]) as p:
        status, _, body = await ask(p, get(f"http://flip.example.com:{port}/"))
        assert status == 200 and b"Shop home" in body and Rebinding.calls == 1
        status, headers, _ = await ask(p, get(f"http://flip.example.com:{port}/"))
        assert status == 403 and "10.0.0.7" in headers["x-rollwright-refused"]


async def test_url_policy_applies_in_the_proxy(sites):
    port = sites[0].server_address[1]
    policy = UrlPolicy(allow_hosts=["*.example.com"], deny_hosts=["internal.example.com"])
    async with SafeProxy(resolver=StaticResolver(NAMES), allow_addrs=[("127.0.0.1", port)], policy=policy,
                         max_refusals=2) as p:
        assert (await ask(p, get(f"http://shop.example.com:{port}/")))[0] == 200
        _, h1, _ = await ask(p, get(f"http://internal.example.com:{port}/"))  # pinned address, denied name
        _, h2, _ = await ask(p, "CONNECT example.org:443 HTTP/1.1\r\nHost: example.org:443")
        _, h3, _ = await ask(p, get("http://127.0.0.1/"))
        assert "deny-list" in h1["x-rollwright-refused"] and "allow-list" in h2["x-rollwright-refused"]
        assert "allow-list" in h3["x-rollwright-refused"]
        assert p.refused_total == 3 and [h for h, _ in p.refusals] == ["example.org", "127.0.0.1"]  # bounded


async def test_idle_client_is_dropped_and_oversized_head_refused():
    async with SafeProxy(resolver=StaticResolver(NAMES), idle_timeout_s=0.2, max_head_bytes=1024) as p:
        r, w = await asyncio.open_connection("127.0.0.1", p.port)
        assert await asyncio.wait_for(r.read(), 10) == b""  # said nothing: closed after the idle deadline
        w.close()
        status, _, _ = await ask(p, get("http://shop.example.com/") + "\r\nX-Pad: " + "a" * 2000)
        assert status == 431


def test_browser_takes_a_proxy_or_a_host_map():
    with pytest.raises(ValueError, match="not both"):
        Browser(proxy="http://127.0.0.1:1", host_map={"a.test": "127.0.0.1"})


@pytest.fixture(scope="module")
async def proxied(proxy):
    async with Browser.launch(proxy=proxy) as b:
        yield b


async def test_chromium_through_the_proxy(proxied, proxy, sites):
    shop, oracle = sites
    oracle_port = oracle.server_address[1]
    s = await proxied.new_session(f"http://shop.example.com:{shop.server_address[1]}/",
                                  policy=UrlPolicy(allow_hosts=["*.example.com"]))
    try:
        await s.active.wait_for_function("document.getElementById('out').textContent !== 'pending'", timeout=10000)
        obs = await s.observe()
        assert "[heading] [Shop home]" in obs.axtree and "[StaticText] [fetch failed]" in obs.axtree
        obs = await s.step(parse_action(f"click [{find(obs.axtree, 'link', 'Get file')}]"))
        assert obs.action_error and "download refused" in obs.action_error  # downloads stay refused
        obs = await s.step(parse_action(f"click [{find(obs.axtree, 'link', 'Internal')}]"))
        assert "refused by the proxy" in obs.axtree and "loopback" in obs.axtree
        # told as a refusal (the agent's action error), not as the site's 403: no bot check is read into it
        assert obs.action_error and "refused by the proxy" in obs.action_error and obs.status is None
        assert detect_challenge(obs) is None
        # the string check still runs in the browser: a literal loopback URL never reaches the proxy
        before = proxy.refused_total
        obs = await s.step(parse_action(f"goto [http://127.0.0.1:{oracle_port}/direct]"))
        assert obs.action_error and "not on the allow-list" in obs.action_error and proxy.refused_total == before
    finally:
        await s.close()
    refused = {h for h, _ in proxy.refusals}
    assert "internal.example.com" in refused
    assert not oracle.seen  # neither the fetch, the frame nor the link reached the oracle


class _Udp(asyncio.DatagramProtocol):
    def __init__(self) -> None:
        self.got: list[bytes] = []

    def datagram_received(self, data: bytes, addr: object) -> None:
        self.got.append(data)


RTC = """port => new Promise(done => {
  const pc = new RTCPeerConnection({iceServers: [{urls: "stun:127.0.0.1:" + port}]}), found = [];
  pc.createDataChannel("x");
  pc.onicecandidate = e => e.candidate ? found.push(e.candidate.candidate) : done(found);
  pc.createOffer().then(o => pc.setLocalDescription(o));
  setTimeout(() => done(found.concat(["still gathering"])), 5000);
})"""


async def test_chromium_sends_loopback_through_the_proxy_and_no_udp(proxied, proxy, sites):
    """With the string check out of the way, 127.0.0.1 still goes to the proxy (`<-loopback>`), which refuses
    it; and a page's WebRTC, which would send STUN to any UDP port on loopback, sends nothing."""
    oracle = sites[1]
    transport, udp = await asyncio.get_running_loop().create_datagram_endpoint(_Udp, local_addr=("127.0.0.1", 0))
    s = await proxied.new_session("about:blank", policy=UrlPolicy(allow_private=True))
    try:
        found = await s.active.evaluate(RTC, transport.get_extra_info("sockname")[1])  # once gathering is done
        assert found == [] and udp.got == []
        obs = await s.step(parse_action(f"goto [http://127.0.0.1:{oracle.server_address[1]}/loop]"))
        assert "refused by the proxy" in obs.axtree
    finally:
        await s.close()
        transport.close()
    assert proxy.refusals[-1][0] == "127.0.0.1" and "/loop" not in oracle.seen
