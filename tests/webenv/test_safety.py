"""URL policy enforced inside the browser: pages cannot navigate or fetch where goto may not."""

from __future__ import annotations

import pytest

from tests.webenv.helpers import find
from webenv import UrlPolicy, UrlRefused, parse_action


async def test_page_navigating_itself_to_refused_url_stays_put(open_session, pages):
    pages.seen.clear()
    s = await open_session("refused.html")
    obs = await s.observe()
    assert obs.url.endswith("/refused.html")  # the redirect to 10.1.2.3 was stopped
    assert obs.error and "http://10.1.2.3/admin refused" in obs.error
    assert "/pixel.png" not in pages.seen  # a subresource on 127.0.0.1 (not an allowed host) never left
    obs = await s.step(parse_action(f"click [{find(obs.axtree, 'button', 'Metadata')}]"))
    assert obs.url.endswith("/refused.html")
    assert obs.action_error and "169.254.169.254" in obs.action_error and "refused" in obs.action_error


async def test_start_url_refused(browser, pages):
    with pytest.raises(UrlRefused, match="not on the allow-list"):
        await browser.new_session("http://example.com/", policy=UrlPolicy.offline(["*.test"]))
    with pytest.raises(UrlRefused, match="private, loopback"):
        await browser.new_session(pages.url("form.html", host="127.0.0.1"), policy=UrlPolicy())


async def test_downloads_are_refused(open_session, pages):
    s = await open_session("tabs.html")
    t = (await s.observe()).axtree
    obs = await s.step(parse_action(f"click [{find(t, 'link', 'Get file')}]"))
    assert obs.action_error and "download refused" in obs.action_error
    assert obs.url.endswith("/tabs.html")


async def test_cross_origin_host_outside_allow_list_is_blocked(open_session):
    s = await open_session("frames.html", policy=UrlPolicy.offline(["site-a.test"]))
    tree = (await s.observe()).axtree
    assert tree.count("[button] [Inner button]") == 1  # only the same-origin frame loaded


async def test_websocket_to_refused_address_is_closed(open_session, pages):
    pages.seen.clear()
    s = await open_session("socket.html")
    await s.active.wait_for_function("document.getElementById('ws').textContent !== 'connecting'", timeout=5000)
    assert "[StaticText] [socket closed]" in (await s.observe()).axtree
    assert "/socket" not in pages.seen  # the connection never reached the server
