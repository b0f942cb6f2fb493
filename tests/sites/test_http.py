"""The app over real HTTP (uvicorn on 127.0.0.1): URL styles round-trip through the oracle, realism
(cookie banner, bot check, faults, 404s), and the oracle's isolation from the sites' port."""

from __future__ import annotations

import json
from datetime import date

import httpx
import pytest

from rollwright.schema import PageState
from sites.catalog import SITES, site_by_name, sites_selling
from sites.oracle import OracleClient, OracleStore
from sites.server import SitesServer
from sites.urls_flights import FLIGHT_STYLES
from sites.urls_stays import STAY_STYLES
from sites.urlstate import FlightState, StayState
from tests.sites.conftest import TODAY
from tests.sites.flows import CHECKIN, CHECKOUT, stay_plan


class Client:
    def __init__(self, srv: SitesServer, sid: str = "http-test"):
        self.srv, self.sid = srv, sid
        self.c = httpx.Client(timeout=10)

    def get(self, site: str, path: str, follow: bool = True, **kw) -> httpx.Response:
        headers = {"Host": f"{site_by_name(site).host}:{self.srv.port}", "X-Rollwright-Session": self.sid,
                   **kw.pop("headers", {})}
        cookies = kw.pop("cookies", None)
        if cookies:
            headers["Cookie"] = "; ".join(f"{k}={v}" for k, v in cookies.items())
        return self.c.get(f"http://127.0.0.1:{self.srv.port}{path}", headers=headers, follow_redirects=follow, **kw)

    @property
    def state(self) -> PageState | None:
        return self.srv.oracle.get(self.sid)


@pytest.fixture()
def client(server):
    c = Client(server)
    yield c
    c.c.close()


def test_every_home_page_with_cookie_banner_once(client):
    for s in SITES:
        r = client.get(s.name, "/")
        assert r.status_code == 200 and client.state.kind == "home" and client.state.site == s.name
        assert 'aria-label="Cookie consent"' in r.text
        assert "<script src=\"/static/widgets.js\"" in r.text and "http" not in r.text.split("<body")[0]
        again = client.get(s.name, "/", cookies={"consent": "accepted"})
        assert 'aria-label="Cookie consent"' not in again.text
    assert client.get("staylane", "/static/widgets.js").status_code == 200


def _stay_state(spec) -> StayState:
    style = STAY_STYLES[spec.stays_url_style or spec.url_style]
    city = "Aspen" if spec.vertical == "vacation_rental" else "New York"
    st = StayState(city, CHECKIN, CHECKOUT, adults=3, amenities=frozenset(spec.filters[:2]), sort="price")
    n = style.names
    if "rental_type" in n and "rental_type" in spec.constraints:
        st = st.with_(rental_type="cabin")
    if "bedrooms" in n or style.style == "managed_us":
        st = st.with_(bedrooms=2)
    if "max_price" in n or style.style in ("ota_query", "managed_us"):
        st = st.with_(max_price=400)
    if ("min_rating" in n or style.style == "ota_query") and "min_rating" in spec.constraints:
        st = st.with_(min_rating=8.0)
    if ("star_rating" in n or style.style == "ota_query") and "star_rating" in spec.constraints:
        st = st.with_(star_rating=3)
    return st


@pytest.mark.parametrize("spec", sites_selling("stays"), ids=lambda s: s.name)
def test_stay_url_style_round_trips_through_the_oracle(client, server, spec):
    style = STAY_STYLES[spec.stays_url_style or spec.url_style]
    st = _stay_state(spec)
    url = style.results(st, server.inventory.city(st.city))
    r = client.get(spec.name, url)
    assert r.status_code == 200, url
    want = {"location": st.city, "start_date": "2027-02-08", "end_date": "2027-02-11", "adults": 3,
            "guests": 3, **st.filters(), "made_selection": False}
    assert client.state.kind == "results" and client.state.facts.items() >= want.items(), (url, client.state)


@pytest.mark.parametrize("style", sorted(FLIGHT_STYLES), ids=str)
def test_flight_url_style_round_trips(client, style):
    spec = next(s for s in SITES if s.url_style == style)
    for st in (FlightState("NYC", "LAX", CHECKIN, CHECKOUT, 2, "business", stops=1, airlines=frozenset({"PX"}),
                           window="morning", max_price=3000, sort="duration"),
               FlightState("PAR", "FCO", CHECKIN, None, 1, "economy")):
        r = client.get(spec.name, FLIGHT_STYLES[style].results(st))
        assert r.status_code == 200
        f = client.state.facts
        assert f["origin"] == client.srv.inventory.city(st.origin).name
        assert f["trip_type"] == st.trip_type and f["cabin_class"] == st.cabin and f["passengers"] == st.adults
        assert ("return_date" in f) == (st.ret is not None)
        if st.airlines:
            assert f["airline"] == "Polaris Air" and f["stops"] == "1 stop" and f["max_price"] == 3000


def test_opaque_and_id_urls_hide_names(client, server):
    plan = stay_plan(site_by_name("trivista"), server.inventory)
    r = client.get("trivista", plan["url"])
    assert plan["city"].replace(" ", "+") not in str(r.url) and client.state.facts["location"] == plan["city"]
    r = client.get("jetcompare", "/go/flights?origin=Paris&dest=Rome&trip=one-way&depart=2027-02-08&adults=1")
    assert "Paris" not in str(r.url) and "PAR" not in str(r.url) and client.state.facts["destination"] == "Rome"


def test_form_errors_stay_on_the_home_page(client):
    r = client.get("staylane", "/go/stays?location=Aspen&checkin=2027-02-08&checkout=2027-02-11")
    assert client.state.kind == "home" and "choose a destination from the list" in r.text
    r = client.get("roomhopper", "/go/stays?location=Atlantis&checkin=2027-02-08&checkout=2027-02-11")
    assert "could not find" in r.text and client.state.kind == "home"
    r = client.get("trivista", "/go/stays?location=Paris&checkin=2027-02-11&checkout=02/08/2027")
    assert client.state.kind == "home" and 'role="alert"' in r.text
    r = client.get("marlowe", "/go/stays?location=Paris&checkin_month=2027-02&checkin_day=30&checkout=2027-03-02")
    assert "does not exist" in r.text


def test_404_pages_on_bad_links(client):
    for site, path in [("staylane", "/no/such/page"), ("staylane", "/hotel/nothing-999.html?checkin=2027-02-08"),
                       ("trivista", "/results?s=%%%garbage"), ("nestaway", "/rooms/101001?checkin=2027-02-08"
                                                                          "&checkout=2027-02-10&adults=2"),
                       ("skyscout", "/flight-details/999999999?path=NYC-LAX/2027-02-08/1adults")]:
        r = client.get(site, path)
        assert r.status_code == 404 and client.state.kind == "error", (site, path)
        assert "Go to the home page" in r.text
    r = httpx.get(f"http://127.0.0.1:{client.srv.port}/", headers={"Host": "unknown.test"})
    assert r.status_code == 404


def test_faults_on_demand(client, server):
    server.inject_fault("kestrel", "error", 2)
    assert [client.get("kestrel", "/").status_code for _ in range(3)] == [500, 500, 200]
    r = httpx.post(f"{server.oracle_url}/admin/faults", json={"site": "kestrel", "kind": "hang", "count": 1})
    assert r.status_code == 200
    with pytest.raises(httpx.ReadTimeout):
        client.get("kestrel", "/", timeout=0.5)
    assert client.get("kestrel", "/").status_code == 200 and client.get("staylane", "/").status_code == 200
    bad = httpx.post(f"{server.oracle_url}/admin/faults", json={"site": "kestrel", "kind": "explode"})
    assert bad.status_code == 400


def test_bot_check_and_slow_pages(tmp_path):
    with SitesServer(today=TODAY, bot_rate=1.0, slow_rate=1.0, slow_s=0.05) as srv:
        c = Client(srv, "bot")
        r = c.get("skyscout", "/flights/NYC-LAX/2027-02-08/1adults?sort=price_a", follow=False)
        assert r.status_code == 302 and r.headers["location"].startswith("/security/check?out=")
        r = c.get("skyscout", r.headers["location"])
        assert c.state.kind == "botcheck" and "Verify you are human" in r.text
        r = c.get("skyscout", "/security/verify?out=%2Fflights%2FNYC-LAX%2F2027-02-08%2F1adults", follow=False)
        assert r.status_code == 303 and r.cookies.get("human_ok") == "1"
        r = c.get("skyscout", r.headers["location"], cookies={"human_ok": "1"})
        assert r.status_code == 200 and c.state.kind == "results"
        evil = c.get("skyscout", "/security/verify?out=http://evil.example/", follow=False)
        assert evil.headers["location"] == "/"


async def test_oracle_is_on_its_own_port_only(client, server):
    client.get("coachrider", "/")
    oc = OracleClient(server.oracle_url)
    try:
        st = await oc.state(client.sid)
        assert st == server.oracle.get(client.sid) and st.site == "coachrider"
        assert await oc.state("never-seen") is None
    finally:
        await oc.aclose()
    leak = client.get("coachrider", f"/state/{client.sid}")
    assert leak.status_code == 404 and "made_selection" not in leak.text
    assert server.port != server.oracle_port
    page = client.get("coachrider", "/")
    assert client.sid not in page.text and "X-Rollwright" not in page.text
    no_header = httpx.get(f"http://127.0.0.1:{server.port}/", headers={"Host": "kestrelinns.test"})
    assert no_header.status_code == 200 and server.oracle.get(client.sid).site == "coachrider"


def test_oracle_store_is_bounded():
    s = OracleStore(max_sessions=2)
    for i in range(3):
        s.put(str(i), PageState(site="x", kind="home"))
    assert s.get("0") is None and s.get("2").site == "x" and len(s) == 2


def test_cli_list_and_bad_input():
    from typer.testing import CliRunner

    from rollwright.cli import app

    r = CliRunner().invoke(app, ["sites", "list", "--json"])
    rows = json.loads(r.stdout)
    assert r.exit_code == 0 and len(rows) == 20 and rows[0]["start_url"] == "http://staylane.test:8700/"
    r = CliRunner().invoke(app, ["sites", "serve", "--bot-rate", "2"])
    assert r.exit_code != 0 and "between 0 and 1" in r.output


def test_today_is_settable(tmp_path):
    with SitesServer(today=date(2027, 6, 1)) as srv:
        c = Client(srv, "t")
        r = c.get("staylane", "/go/stays?location_place=101&checkin=2027-02-08&checkout=2027-02-11")
        assert c.state.kind == "home" and "past" in r.text
        assert 'data-today="2027-06-01"' in r.text


def test_pagination_and_sort_links(client, server):
    spec = site_by_name("staylane")
    inv = server.inventory
    items = inv.search_stays("staylane", "Paris", CHECKIN, CHECKOUT, 2, sort="price")
    assert len(items) > spec.page_size
    st = StayState("Paris", CHECKIN, CHECKOUT, adults=2, sort="price")
    style = STAY_STYLES["ota_query"]
    p1 = client.get("staylane", style.results(st, inv.city("Paris")))
    assert "Next page" in p1.text and items[0].name in p1.text
    p2 = client.get("staylane", style.results(st.with_(page=2), inv.city("Paris")))
    assert items[spec.page_size].name in p2.text and items[0].name not in p2.text
    assert client.state.facts["location"] == "Paris" and client.state.kind == "results"


def test_a_taken_port_is_one_clear_error(server):
    from sites.errors import ServerStartError

    with pytest.raises(ServerStartError, match=f"cannot listen on 127.0.0.1:{server.port}"):
        SitesServer(port=server.port, today=TODAY).start()
