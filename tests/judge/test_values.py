import datetime as dt

import pytest

from judge.dates import find_dates, parse_date
from judge.places import canonical_place
from judge.values import canonical_name, matches, normalize


@pytest.mark.parametrize("text,iso", [
    ("Jan 8, 2027", "2027-01-08"), ("2027-01-08", "2027-01-08"), ("Friday, January 8, 2027", "2027-01-08"),
    ("8th of January 2027", "2027-01-08"), ("01/08/2027", "2027-01-08"), ("20270108", "2027-01-08"),
])
def test_date_formats_read_as_one_day(text, iso):
    (m,) = find_dates(text)
    assert m.iso() == iso


def test_year_less_and_locale_dates():
    assert find_dates("8 January")[0].iso(2027) == "2027-01-08"
    assert find_dates("01/08", "us")[0].iso(2027) == "2027-01-08"
    assert find_dates("01/08", "eu")[0].iso(2027) == "2027-08-01"
    assert parse_date("8 January", dt.date(2026, 12, 13)) == "2027-01-08"
    assert parse_date("8 December", dt.date(2026, 12, 13)) == "2027-12-08"
    assert find_dates("rated 8.6/10 by 312 guests") == []
    assert find_dates("Feb 30, 2027") == []


def test_places_and_aliases():
    assert canonical_place("NOLA") == canonical_place("MSY") == canonical_place("New Orleans, LA") == "New Orleans"
    assert canonical_place("New York City") == "New York"
    assert canonical_place("Atlantis") is None
    assert matches("location", "New Orleans", "Nola") and not matches("location", "New Orleans", "Boston")


def test_values_match_by_kind():
    assert matches("count", 3, "three") and not matches("count", 3, "2 adults")
    assert matches("amenity", True, "True") and not matches("amenity", True, None)
    assert matches("amenity", False, None)
    assert matches("price", 200, "$180") and not matches("price", 200, 250)
    assert matches("rating", 8, 8.6) and matches("rating", 8, "80", "min_rating") and not matches("rating", 8, 7.9)
    assert matches("category", "entire home", "Entire place") and not matches("category", "entire home", "private room")
    assert matches("date", "2027-02-08", "Feb 8") and not matches("date", "2027-02-08", "Feb 9, 2027")


def test_names_and_normalisation():
    assert canonical_name("Start Date") == canonical_name("check-in") == "start_date"
    assert canonical_name("Number of Guests") == "guests"
    assert normalize("count", "two") == 2 and normalize("price", "$1,200") == 1200
    assert normalize("amenity", "yes") is True and normalize("location", "nyc") == "New York"
