from tasks.dedup import Deduper, is_near_duplicate, normalise

A = "Find a hotel in Paris for March 5 - 7, 2027 for 2 adults with a pool"


def test_normalise_folds_case_accents_ordinals_and_number_words():
    assert normalise("Find  a Hôtel in MONTRÉAL, on March 5th for TWO adults!") == \
        "find a hotel in montreal on march 5 for 2 adults"


def test_near_duplicates_are_caught_but_different_places_or_dates_are_not():
    assert is_near_duplicate(A, "Find me a hotel in Paris from March 5-7, 2027 for two adults with a pool")
    assert is_near_duplicate(A, "Could you look up hotels in Paris for March 5 - 7, 2027, 2 adults, pool")
    assert not is_near_duplicate(A, A.replace("Paris", "Rome"))
    assert not is_near_duplicate(A, A.replace("March 5", "March 6"))
    assert not is_near_duplicate(A, "Book a cabin in Aspen for April 2 - 9, 2027 for 6 guests, pet friendly")


def test_deduper_keeps_the_first_of_each_group():
    d = Deduper(["Search flights from Boston to Miami on February 3, 2027."])
    assert not d.add("search flights from boston to miami on february 3, 2027")
    assert d.add("Search flights from Boston to Denver on February 3, 2027.")
    assert not d.add("Search for flights from Boston to Denver on February 3, 2027")
    exact = Deduper(near=False)
    assert exact.add(A) and exact.add(A.replace("Find", "Locate")) and not exact.add(A.upper())
