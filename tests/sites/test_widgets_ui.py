"""Full UI-driven searches, one per widget kind (DESIGN: "at least one per widget kind"), in real Chromium:
typing a location (and picking a suggestion where the site requires it), picking dates in calendars,
selects or typed fields, setting guests with steppers, popovers or selects, then submitting.

Kinds covered: date calendar2 (staylane, skyscout), calendar (roomhopper, coachrider), selects (marlowe),
typed_eu (trivista), typed_us (harborline), typed_iso (lodgely); guests popover (staylane, harborline,
skyscout), stepper (trivista, lodgely, coachrider), selects (roomhopper, marlowe); location pick (staylane,
harborline, skyscout, coachrider), suggest (roomhopper, wayfarely), text (trivista, marlowe, lodgely).
"""

from __future__ import annotations

import re

import pytest

from tests.sites.driver import Driver

pytestmark = pytest.mark.slow
FEB8, FEB11 = "Monday, February 8, 2027", "Thursday, February 11, 2027"


async def _calendar_day(d: Driver, day: str) -> None:
    for _ in range(4):
        n = d.find("button", day, required=False)
        if n:
            await d.act(f"click [{n.id}]")
            return
        await d.click("button", "Next month")
    raise AssertionError(f"{day} never shown")


async def _pick(d: Driver, field: str, text: str, option: str | re.Pattern) -> None:
    await d.type("combobox", field, text)
    await d.click("option", option)


async def _expect(d: Driver, **facts) -> None:
    st = d.state
    assert st.kind == "results", (st, d.obs.axtree[:1500])
    for k, v in facts.items():
        assert st.facts.get(k) == v, (k, st.facts)


async def test_calendar2_popover_pick_with_child_ages(server, browser):
    d = await Driver.open(server, browser, "staylane")
    try:
        await d.dismiss()
        await _pick(d, "Destination", "Asp", "Aspen, Colorado, United States")
        await d.click("button", "Check-in: Add date")
        assert d.find("dialog", "Choose check-in date")
        await _calendar_day(d, FEB8)
        await _calendar_day(d, FEB11)  # the check-out calendar opens by itself
        await d.click("button", re.compile(r"^2 adults"))
        await d.click("button", "Increase adults")
        await d.click("button", "Increase children")
        await d.type("combobox", "Age of child 1", "7")
        await d.click("button", "Done")
        await d.click("button", "Search stays")
        await _expect(d, location="Aspen", start_date="2027-02-08", end_date="2027-02-11", adults=3, children=1,
                      guests=4)
        assert "age=7" in d.obs.url
    finally:
        await d.close()


async def test_pick_site_refuses_typed_text(server, browser):
    d = await Driver.open(server, browser, "staylane")
    try:
        await d.dismiss()
        await d.type("combobox", "Destination", "Aspen", enter=True)
        assert d.state.kind == "home"
        assert d.find("alert", re.compile("choose a destination from the list"), required=False) or \
            "choose a destination from the list" in d.obs.axtree
    finally:
        await d.close()


async def test_calendar_selects_suggest_alias(server, browser):
    d = await Driver.open(server, browser, "roomhopper")
    try:
        await d.dismiss()
        await d.type("combobox", "Destination", "New York City")  # typed text accepted, alias resolved
        await d.click("button", "Check-in: Add date")
        await _calendar_day(d, FEB8)
        await _calendar_day(d, FEB11)
        await d.type("combobox", "Adults", "3")
        await d.type("combobox", "Rooms", "2")
        await d.click("button", "Search")
        await _expect(d, location="New York", start_date="2027-02-08", end_date="2027-02-11", adults=3, rooms=2)
    finally:
        await d.close()


async def test_typed_eu_stepper_text_opaque_url(server, browser):
    d = await Driver.open(server, browser, "trivista")
    try:
        await d.dismiss()
        await d.type("textbox", "Destination", "Paris")
        await d.type("textbox", "Check-in (DD/MM/YYYY)", "08/02/2027")
        await d.type("textbox", "Check-out (DD/MM/YYYY)", "11/02/2027")
        await d.click("button", "Increase adults")
        await d.click("button", "Compare prices")
        await _expect(d, location="Paris", start_date="2027-02-08", end_date="2027-02-11", adults=3)
        assert "Paris" not in d.obs.url and "2027" not in d.obs.url  # the meta-search's state is opaque
    finally:
        await d.close()


async def test_month_day_selects(server, browser):
    d = await Driver.open(server, browser, "marlowe")
    try:
        await d.dismiss()
        await d.type("textbox", "Destination", "Chicago")
        await d.type("combobox", "Check-in month", "February 2027")
        await d.type("combobox", "Check-in day", "8")
        await d.type("combobox", "Check-out month", "February 2027")
        await d.type("combobox", "Check-out day", "11")
        await d.type("combobox", "Adults", "1")
        await d.click("button", "Find a hotel")
        await _expect(d, location="Chicago", start_date="2027-02-08", end_date="2027-02-11", adults=1)
    finally:
        await d.close()


async def test_typed_us_popover_pick(server, browser):
    d = await Driver.open(server, browser, "harborline")
    try:
        await d.dismiss()
        await _pick(d, "Destination", "bost", "Boston, Massachusetts, United States")
        await d.type("textbox", "Check-in (MM/DD/YYYY)", "02/08/2027")
        await d.type("textbox", "Check-out (MM/DD/YYYY)", "02/11/2027")
        await d.click("button", re.compile(r"^2 adults"))
        await d.click("button", "Decrease adults")
        await d.click("button", "Done")
        await d.click("button", "Check availability")
        await _expect(d, location="Boston", start_date="2027-02-08", end_date="2027-02-11", adults=1)
        assert "checkInDate=02%2F08%2F2027" in d.obs.url
    finally:
        await d.close()


async def test_typed_iso_stepper_datepath(server, browser):
    d = await Driver.open(server, browser, "lodgely")
    try:
        await d.dismiss()
        await d.type("textbox", "Where", "aspen")
        await d.type("textbox", "Check-in (YYYY-MM-DD)", "2027-02-08")
        await d.type("textbox", "Check-out (YYYY-MM-DD)", "2027-02-11")
        for _ in range(2):
            await d.click("button", "Increase adults")
        await d.click("button", "Search")
        await _expect(d, location="Aspen", start_date="2027-02-08", end_date="2027-02-11", adults=4)
        assert "/stays/aspen/2027-02-08/2027-02-11" in d.obs.url
    finally:
        await d.close()


async def test_flight_airports_calendar2_popover_cabin(server, browser):
    d = await Driver.open(server, browser, "skyscout")
    try:
        await d.dismiss()
        await _pick(d, "From", "new y", re.compile(r"^New York \(NYC\)"))
        await _pick(d, "To", "los", re.compile(r"^Los Angeles \(LAX\)"))
        await d.click("button", "Depart: Add date")
        await _calendar_day(d, FEB8)
        await _calendar_day(d, FEB11)
        await d.click("button", re.compile(r"^1 passengers"))
        await d.click("button", "Increase passengers")
        await d.click("button", "Done")
        await d.type("combobox", "Cabin class", "Business")
        await d.click("button", "Search flights")
        await _expect(d, origin="New York", destination="Los Angeles", departure_date="2027-02-08",
                      return_date="2027-02-11", passengers=2, cabin_class="business", trip_type="round-trip")
        assert "/flights/NYC-LAX/2027-02-08/2027-02-11/2adults/business" in d.obs.url
    finally:
        await d.close()


async def test_one_way_flight_typed_eu(server, browser):
    d = await Driver.open(server, browser, "aerodeal")
    try:
        await d.dismiss()
        await d.click("radio", "One way")
        await _pick(d, "From", "Paris", re.compile(r"^Paris \(PAR\)"))
        await _pick(d, "To", "Rome", re.compile(r"^Rome \(FCO\)"))
        await d.type("textbox", "Depart (DD/MM/YYYY)", "08/02/2027")
        await d.click("button", "Search flights")
        await _expect(d, origin="Paris", destination="Rome", departure_date="2027-02-08", trip_type="one-way",
                      passengers=1)
        assert "return_date" not in d.state.facts
    finally:
        await d.close()


async def test_bus_ids_calendar_stepper(server, browser):
    d = await Driver.open(server, browser, "coachrider")
    try:
        await d.dismiss()
        await _pick(d, "Leaving from", "Bost", "Boston, Massachusetts, United States")
        await _pick(d, "Travelling to", "New Y", "New York, United States")
        await d.click("button", "Travel date: Add date")
        await _calendar_day(d, FEB8)
        await d.click("button", "Increase passengers")
        await d.click("button", "Find journeys")
        await _expect(d, origin="Boston", destination="New York", departure_date="2027-02-08", passengers=2)
        assert "originId=" in d.obs.url and "Boston" not in d.obs.url
    finally:
        await d.close()


async def test_route_finder_suggest(server, browser):
    d = await Driver.open(server, browser, "wayfarely")
    try:
        await d.dismiss()
        await d.type("combobox", "From", "Paris")
        await d.type("combobox", "To", "Amsterdam")
        await d.click("button", "Search routes")
        await _expect(d, origin="Paris", destination="Amsterdam")
        assert d.obs.url.endswith("/map/Paris/Amsterdam")
    finally:
        await d.close()
