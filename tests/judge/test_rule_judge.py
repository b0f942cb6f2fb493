"""The rule judge on hand-written pages in the tree format webenv emits."""

from judge.page import PageView
from judge.rule import RuleJudge, page_kind
from rollwright.schema import Constraint
from tests.judge.helpers import step, task

C = Constraint


def _judge(cons, url, tree, site="harborline"):
    v = RuleJudge().judge_sync(task(cons, site=site), step(0, "", url=url, tree=tree))
    return {c.name: c.matching for c in v.constraints}, v


RESULTS = """[1] [heading] [Hotels in New Orleans]
[2] [textbox] [Where to?] [value: New Orleans, LA]
[3] [textbox] [Check-in] [value: Feb 8, 2027]
[4] [textbox] [Check-out] [value: Feb 10, 2027]
[5] [button] [3 guests, 1 room] [expanded: false]
[6] [checkbox] [Pool] [checked: true]
[7] [checkbox] [Pet friendly] [checked: false]
[8] [combobox] [Sort by] [value: Recommended]
[9] [link] [Harbor Inn French Quarter]
[10] [StaticText] [$189 per night]"""


def test_results_page_from_widgets_when_url_is_opaque():
    cons = [C(name="location", value="New Orleans", kind="location"), C(name="start_date", value="2027-02-08", kind="date"),
            C(name="end_date", value="2027-02-10", kind="date"), C(name="guests", value=3, kind="count"),
            C(name="pool", value=True, kind="amenity"), C(name="pet_friendly", value=True, kind="amenity"),
            C(name="made_selection", value=True, kind="selection")]
    got, v = _judge(cons, "http://trivista.test/s?q=Zm9vYmFy", RESULTS)
    assert got == {"location": True, "start_date": True, "end_date": True, "guests": True, "pool": True,
                   "pet_friendly": False, "made_selection": False}
    assert v.csr == 5 / 7


def test_url_state_beats_page_text_and_wrong_values_fail():
    cons = [C(name="location", value="New Orleans", kind="location"), C(name="start_date", value="2027-02-08", kind="date"),
            C(name="guests", value=3, kind="count")]
    url = "http://staylane.test/searchresults.html?ss=Boston&checkin=2027-02-09&group_adults=2&group_children=1"
    got, v = _judge(cons, url, RESULTS)
    assert got == {"location": False, "start_date": False, "guests": True}  # 2 adults + 1 child = 3 guests
    assert v.constraints[0].agent_state == "Boston" and v.constraints[1].agent_state == "2027-02-09"


def test_the_page_decides_which_way_round_slashed_dates_are():
    """No site's locale is known: a format hint, a number only a day can be, or the date in words says it."""
    cons = [C(name="start_date", value="2027-08-01", kind="date")]
    url = "http://x.test/search?arrival=01/08/2027&departure=05/08/2027"
    hint_eu = "[1] [heading] [Stays]\n[2] [textbox] [Arrival (DD/MM/YYYY)] [value: 01/08/2027]"
    hint_us = "[1] [heading] [Stays]\n[2] [textbox] [Arrival (MM/DD/YYYY)] [value: 01/08/2027]"
    worded = "[1] [heading] [Aspen: 4 homes]\n[2] [StaticText] [Sun 1 Aug – Thu 5 Aug · 2 adults]"
    assert _judge(cons, url, hint_eu)[0]["start_date"] is True  # day first: August 1
    assert _judge(cons, url, hint_us)[0]["start_date"] is False  # month first: January 8
    assert _judge(cons, url, worded)[0]["start_date"] is True  # the same dates in words
    assert _judge(cons, url.replace("05/08", "25/08"), "")[0]["start_date"] is True  # 25 can only be a day
    assert _judge(cons, url, "")[0]["start_date"] is False  # no sign at all: month first


def test_home_page_form_values_are_not_a_search():
    cons = [C(name="location", value="New Orleans", kind="location"), C(name="start_date", value="2027-02-08", kind="date")]
    home = "[1] [heading] [Find your stay]\n[2] [textbox] [Where to?] [value: New Orleans]\n" \
           "[3] [textbox] [Check-in] [value: Feb 8, 2027]\n[4] [button] [Search]"
    got, _ = _judge(cons, "http://x.test/", home)
    assert got == {"location": False, "start_date": False}


def test_listing_page_and_words_for_numbers():
    cons = [C(name="made_selection", value=True, kind="selection"), C(name="guests", value=3, kind="count"),
            C(name="max_price", value=200, kind="price")]
    tree = "[1] [heading] [Harbor Inn French Quarter]\n[2] [StaticText] [Your stay: three guests, Feb 8 - Feb 10]\n" \
           "[3] [StaticText] [$189 per night]\n[4] [button] [Reserve]"
    got, _ = _judge(cons, "http://x.test/hotel/harbor-inn-12", tree)
    assert got == {"made_selection": True, "guests": True, "max_price": True}


def test_chips_flights_path_and_categories():
    cons = [C(name="origin", value="New York", kind="origin"), C(name="destination", value="Los Angeles", kind="destination"),
            C(name="departure_date", value="2027-02-01", kind="date"), C(name="return_date", value="2027-02-05", kind="date"),
            C(name="cabin_class", value="business", kind="category"), C(name="stops", value="nonstop", kind="category")]
    tree = "[1] [heading] [Flights]\n[2] [button] [Nonstop ×]\n[3] [StaticText] [12 flights found]"
    url = "http://skyscout.test/flights/NYC-LAX/2027-02-01/2027-02-05/business?fs=stops%3D0"
    got, _ = _judge(cons, url, tree, site="skyscout")
    assert got["origin"] and got["destination"] and got["departure_date"] and got["return_date"]
    assert got["cabin_class"]
    swapped = url.replace("NYC-LAX", "LAX-NYC")
    got2, _ = _judge(cons, swapped, tree, site="skyscout")
    assert not got2["origin"] and not got2["destination"]


def test_page_kinds():
    assert page_kind(PageView("http://x.test/", "[1] [heading] [Welcome]")) == "home"
    assert page_kind(PageView("http://x.test/search?q=a", "[1] [combobox] [Sort by]")) == "results"
    assert page_kind(PageView("http://x.test/hotel/inn-7", "[1] [button] [Reserve]")) == "listing"
    assert page_kind(PageView("http://x.test/x", "[1] [heading] [Verify you are human]")) == "botcheck"


def _b64(d: dict) -> str:
    import base64
    import json

    return base64.urlsafe_b64encode(json.dumps(d).encode()).decode().rstrip("=")


def test_an_opaque_url_state_is_not_decoded_the_page_is_read():
    """A site's private state (here base64 JSON saying Paris, pool, Feb 8-11) is no evidence: only what the
    page shows counts, and a page that shows nothing sets nothing."""
    cons = [C(name="location", value="Paris", kind="location"), C(name="start_date", value="2027-02-08", kind="date"),
            C(name="end_date", value="2027-02-11", kind="date"), C(name="adults", value=2, kind="count"),
            C(name="pool", value=True, kind="amenity"), C(name="breakfast", value=True, kind="amenity")]
    state = _b64({"a": 2, "c": "Paris", "f": ["pool"], "i": "2027-02-08", "o": "2027-02-11", "mp": 0})
    url = f"http://x.test/results?s={state}"
    bare, _ = _judge(cons, url, "[1] [heading] [12 properties found]")
    assert bare == {"location": False, "start_date": False, "end_date": False, "adults": False, "pool": False,
                    "breakfast": False}
    page = ("[1] [heading] [Paris: 12 properties found]\n[2] [StaticText] [Mon, Feb 8 – Thu, Feb 11 · 2 adults · 1 room]\n"
            "[3] [link] [Pool] [pressed: true, url: /results?s=x]\n[4] [link] [Breakfast] [pressed: false, url: /results?s=y]")
    got, _ = _judge(cons, url, page)
    assert got == {"location": True, "start_date": True, "end_date": True, "adults": True, "pool": True,
                   "breakfast": False}


def test_query_keys_are_read_by_their_words_not_a_table():
    """Keys no site of ours uses: the words in them (adult, kid, room, budget, guestrating) say what they hold,
    dates are the earlier and the later date whatever their keys, places any value that is a known place."""
    cons = [C(name="location", value="Lisbon", kind="location"), C(name="start_date", value="2027-03-02", kind="date"),
            C(name="end_date", value="2027-03-06", kind="date"), C(name="adults", value=3, kind="count"),
            C(name="children", value=1, kind="count"), C(name="rooms", value=2, kind="count"),
            C(name="max_price", value=180, kind="price"), C(name="min_rating", value=8, kind="rating")]
    url = ("http://x.test/find?zone=Lisboa&b=2027-03-06&a=2027-03-02&numberOfAdults=3&kidsCount=1&roomQty=2"
           "&nightlyBudget=180&minGuestRating=8.5&sortOrder=price_low")
    got, _ = _judge(cons, url, "[1] [heading] [Lisbon: 9 stays]")
    assert all(got.values()), got
    wrong = url.replace("numberOfAdults=3", "numberOfAdults=4").replace("zone=Lisboa", "zone=Porto")
    got2, _ = _judge(cons, wrong, "[1] [heading] [Lisbon: 9 stays]")
    assert not got2["adults"] and not got2["location"] and got2["start_date"]


def test_link_style_filters_read_from_where_their_links_go():
    base = "/flights/NYC-LAX/2027-02-08?sort=price"
    tree = (f"[1] [heading] [New York to Los Angeles: 6 options]\n"
            f"[2] [link] [Globalink] [url: {base}]\n"                      # applied: its link removes it
            f"[3] [link] [Polaris Air] [url: {base}&air=GL,PX]\n"
            f"[4] [link] [Any number of stops] [url: {base}&air=GL]\n"
            f"[5] [link] [Nonstop only] [url: {base}&air=GL&stops=0]\n"   # single choice: the current URL itself
            f"[6] [link] [1 stop or fewer] [url: {base}&air=GL&stops=1]")
    cons = [C(name="airline", value="Globalink", kind="category"), C(name="airline", value="Polaris Air", kind="category"),
            C(name="stops", value="nonstop", kind="category"), C(name="stops", value="1 stop", kind="category")]
    v = RuleJudge().judge_sync(task(cons, site="skyscout"), step(0, "", url=f"http://skyscout.test{base}&air=GL&stops=0",
                                                                 tree=tree))
    assert [c.matching for c in v.constraints] == [True, False, True, False]


def test_a_link_that_states_its_state_is_taken_at_its_word():
    """Chips carry aria-pressed (shown as `pressed:`): an offered chip whose URL is cut short (as long
    URLs are in the tree) is not an applied filter, and a pressed one is, wherever its URL goes."""
    base = "/Flights-Search?leg1=from%3ASFO%2Cto%3ACHS&passengers=adults%3A4&mode=search"
    tree = (f"[1] [heading] [San Francisco to Charleston: 6 flights]\n"
            f"[2] [link] [Up to $150] [pressed: false, url: {base}&maxPr\u2026]\n"
            f"[3] [link] [Nonstop] [pressed: true, url: {base}&stops=0]\n"
            f"[4] [link] [Up to $300 selected: true,] [url: {base}&maxPrice=300]")  # state words in a name
    cons = [C(name="max_price", value=150, kind="price"), C(name="stops", value="nonstop", kind="category"),
            C(name="max_price", value=300, kind="price")]
    v = RuleJudge().judge_sync(task(cons, site="farepilot"), step(0, "", url=f"http://farepilot.test{base}",
                                                                  tree=tree))
    assert [c.matching for c in v.constraints] == [False, True, False]


def test_review_page_reads_item_attributes_from_its_listing_page():
    listing = step(0, "click [9]", url="http://x.test/hotel/the-lumen-101013.html?checkin=2027-02-08",
                   tree="[1] [heading] [The Lumen]\n[2] [StaticText] [Pool: yes]\n[3] [StaticText] [Pet friendly: no]\n"
                        "[4] [StaticText] [4-star hotel]\n[9] [link] [Book this room] [url: /book/101013]")
    review = step(1, "stop []", url="http://x.test/book/101013?checkin=2027-02-08",
                  tree="[1] [heading] [Review and book]\n[2] [StaticText] [The Lumen]\n[3] [StaticText] [Monday, February 8, 2027]")
    cons = [C(name="pool", value=True, kind="amenity"), C(name="pet_friendly", value=True, kind="amenity"),
            C(name="star_rating", value=4, kind="rating"), C(name="start_date", value="2027-02-08", kind="date"),
            C(name="made_selection", value=True, kind="selection")]
    tk = task(cons)
    alone = RuleJudge().judge_sync(tk, review)
    assert [c.matching for c in alone.constraints] == [False, False, False, True, True]
    seen = RuleJudge().judge_sync(tk, review, [listing])
    assert [c.matching for c in seen.constraints] == [True, False, True, True, True]


def test_a_rejected_search_sets_nothing_whatever_its_url_says():
    url = "http://x.test/go/stays?location=Savannah&checkin=2027-02-21&adults=2"
    tree = "[1] [heading] [Harbour-side comfort]\n[2] [alert] []\n[3] [StaticText] [Please choose a destination]\n" \
           "[4] [search] [Search stays]\n[5] [combobox] [Destination] [value: Savannah]"
    cons = [C(name="location", value="Savannah", kind="location"), C(name="start_date", value="2027-02-21", kind="date"),
            C(name="pool", value=False, kind="amenity")]
    got, _ = _judge(cons, url, tree)
    assert got == {"location": False, "start_date": False, "pool": True}


def test_general_rules_for_pages_of_sites_it_never_saw():
    """Amenity lists joined any way ('KITCHEN-WIFI', 'kitchen.parking'), a count shown as a label and a value or
    as a chosen option ('2+ bedrooms'), a capacity that is not the party, a trip type left unsaid, a search under
    a booking path, and a typed bound that the URL holds under a key with no known word."""
    cons = [C(name="kitchen", value=True, kind="amenity"), C(name="parking", value=True, kind="amenity"),
            C(name="hot_tub", value=True, kind="amenity")]
    got, _ = _judge(cons, "http://x.test/find?l=Aspen&a=2027-02-08&b=2027-02-11&with=kitchen.parking-hot_tub", "")
    assert got == {"kitchen": True, "parking": True, "hot_tub": True}
    got, _ = _judge(cons, "http://x.test/find?l=Aspen&a=2027-02-08&b=2027-02-11&f=KITCHEN-WIFI", "")
    assert got == {"kitchen": True, "parking": False, "hot_tub": False}

    review = ("[1] [heading] [Review your trip]\n[2] [StaticText] [Depart]\n[3] [StaticText] [Sunday, April 18, 2027]\n"
              "[4] [StaticText] [Passengers]\n[5] [StaticText] [2]\n[6] [textbox] [First name]")
    cons = [C(name="passengers", value=2, kind="count"), C(name="trip_type", value="one-way", kind="category"),
            C(name="made_selection", value=True, kind="selection")]
    got, _ = _judge(cons, "http://x.test/booking/18439?trip=FRA%2FBRU%2F2027-04-18&n=2", review)
    assert got == {"passengers": True, "trip_type": True, "made_selection": True}
    both = review.replace("[6]", "[7] [StaticText] [Return]\n[8] [StaticText] [Friday, April 23, 2027]\n[6]")
    assert _judge(cons, "http://x.test/booking/18439?n=2", both)[0]["trip_type"] is False

    listing = ("[1] [heading] [Hidden House]\n[2] [StaticText] [A 2-bedroom home for up to 6 guests.]\n"
               "[3] [StaticText] [Friday, April 2, 2027 to Monday, April 5, 2027 · 2 adults]\n[4] [link] [Reserve]")
    cons = [C(name="guests", value=2, kind="count")]
    assert _judge(cons, "http://x.test/listing/hidden-house-142505?ad=2", listing)[0]["guests"] is True

    results = ("[1] [heading] [Aspen: 12 homes]\n[2] [radio] [2+ bedrooms] [checked: true]\n"
               "[3] [textbox] [Budget per night ($)] [value: 175]\n[4] [article] [Lodge]\n[5] [link] [Lodge]\n"
               "[6] [article] [Cabin]\n[7] [link] [Cabin]")
    cons = [C(name="bedrooms", value=2, kind="count"), C(name="max_price", value=175, kind="price"),
            C(name="made_selection", value=False, kind="selection")]
    url = "http://x.test/book/search?where=Aspen&d1=2027-02-08&d2=2027-02-11&bdr=2&upto=175"
    assert _judge(cons, url, results)[0] == {"bedrooms": True, "max_price": True, "made_selection": True}
    typed_only = url.replace("&upto=175", "")  # typed into the box, never sent
    assert _judge(cons, typed_only, results)[0]["max_price"] is False
