"""The rule judge's fast paths answer exactly what the plain code they replace answers."""

import random
from urllib.parse import parse_qsl

from judge import rule_cues as C
from judge.dates import _ANY, _valid_matches, find_dates, has_date
from judge.page import query_pairs
from judge.rule_text import _CHIP_WORDS, _UPTO_WORDS
from judge.scan import any_word

LISTS = [C.BOTCHECK_CUES, C.ERROR_CUES, C.RESULTS_CUES, C.LISTING_CUES, _CHIP_WORDS, _UPTO_WORDS,
         ("Error 404", "error", "ÉTÉ", "×", "a?b")]


def _page(rng: random.Random, words: list[str]) -> str:
    filler = ["[12] [StaticText] [", "] [button] [", "Next page", "·", "\n", "ERROR", "Server", "you are", "–", " "]
    return "".join(rng.choice(words + filler * 3) if rng.random() < 0.5 else rng.choice(filler) for _ in range(40))


def test_any_word_matches_a_search_of_the_lowered_bytes():
    rng = random.Random(0)
    pool = [w for ws in LISTS for w in ws]
    for _ in range(1000):
        words = tuple(rng.sample(pool, rng.randint(1, 8))) if rng.random() < 0.5 else rng.choice(LISTS)
        page = _page(rng, [w.upper() if rng.random() < 0.3 else w for w in pool])
        low = page.encode("utf-8", "replace").lower()
        want = any(w.lower().encode("utf-8") in low for w in words)
        assert any_word(page, low, words) is want, (words, page)
        assert any_word(page, None, words, lambda: (low, False)) is want  # noqa: B023 - called before the loop moves on


def _slow_find_dates(text: str, locale: str):
    if not _ANY.search(text):
        return []
    found = []
    for s, e, y, mo, d in _valid_matches(text, locale):
        if not any(s < x[1] and x[0] < e for x in found):
            found.append((s, e, mo, d, y))
    return sorted(found)


def test_date_fast_paths_agree_with_the_full_scan():
    rng = random.Random(1)
    chars = "0123456789-/. janfebmarchapr,st"
    texts = [f"{y}-{m}-{d}" for y in ("2027", "2028", "0000") for m in ("1", "02", "13", "00") for d in ("8", "29", "30", "32")]
    texts += ["".join(rng.choice(chars) for _ in range(rng.randint(1, 24))) for _ in range(2000)]
    for text in texts:
        for loc in ("us", "eu"):
            got = [(m.start, m.end, m.month, m.day, m.year) for m in find_dates(text, loc)]
            assert got == _slow_find_dates(text, loc), text
            assert has_date(text, loc) is bool(got), text


def test_query_pairs_is_parse_qsl():
    rng = random.Random(2)
    alpha = "ab=&+%2x0F;:é ?#"
    for q in ["", "&", "a", "a=", "=b", "a=b=c", "%E2%82%AC=%zz", "a+b=c+d", "x=1&&y=2"] + [
            "".join(rng.choice(alpha) for _ in range(rng.randint(0, 20))) for _ in range(5000)]:
        assert query_pairs(q) == parse_qsl(q), q


def test_buttons_with_matches_the_whole_page_test():
    from judge.page import PageView

    rng = random.Random(3)
    bits = ["\n[7] [button] [", "\n[8] [StaticText] [", "] [BUTTON] [", "Up to $200", "Clear ×", "MAX", "Remove",
            "Kelvin \u212a", "\u212aid", "İ", "under", "·", "] [", "\n", "checked: true]", "Less Than", "kid", "Price"]
    for _ in range(2000):
        tree = "".join(rng.choice(bits) for _ in range(rng.randint(1, 30)))
        for words in (_CHIP_WORDS, _UPTO_WORDS, ("kid", "price"), ("İ",)):
            v = PageView("http://x.test/s?a=1", tree)
            low = v.buttons_lower
            old = [] if not v.has(words) else [b for b in low.split("\n") if any(w in b for w in words)]
            assert v.buttons_with(words) == old, (words, tree)


def test_one_article_counts_as_str_count_does():
    from judge.rule_text import _one_article

    rng = random.Random(4)
    bits = ["] [article] [", "article] [", "] [", "x", "\n"]
    for _ in range(5000):
        tree = "".join(rng.choice(bits) for _ in range(rng.randint(0, 8)))
        assert _one_article(tree) is (tree.count("] [article] [") == 1), tree


def test_any_word_on_latin1_bytes_answers_as_on_utf8():
    from judge.scan import page_bytes

    rng = random.Random(5)
    pool = [w for ws in LISTS for w in ws] + ["café", "→ next", "Éte", "naïve"]
    for _ in range(1000):
        words = tuple(rng.sample(pool, rng.randint(1, 8)))
        page = _page(rng, [w.upper() if rng.random() < 0.3 else w for w in pool] + ["é", "À", "→", "★", "ÿ"])
        low, latin = page_bytes(page)
        want = any(w.lower().encode("utf-8") in page.encode("utf-8", "replace").lower() for w in words)
        assert latin is all(ord(c) < 256 for c in page)
        assert any_word(page, low, words, latin=latin) is want, (words, page)
        assert any_word(page, None, words, lambda: (low, latin)) is want  # noqa: B023 - called before the loop moves on


def test_split_url_is_urlsplit():
    from urllib.parse import urlsplit

    from judge.page import split_url

    rng = random.Random(6)
    alpha = "ab/?#&=:.%2 \t[]é-"
    heads = ["http://", "https://", "HTTP://", "ftp://", "", "http:", "https://x.test", " http://"]
    for _ in range(5000):
        url = rng.choice(heads) + "".join(rng.choice(alpha) for _ in range(rng.randint(0, 24)))
        try:
            u = urlsplit(url)
        except ValueError:
            continue  # a bad bracketed host: urlsplit's own road raises it too
        assert split_url(url) == (u.path, u.query, u.fragment), url


def test_page_scans_answer_as_the_plain_searches():
    from judge.page import Line, PageView

    rng = random.Random(7)
    names = ["Pool", "selected", "ed: true", "value: 12", "pressed: truechecked: true", "3", ""]
    props = ["", " [checked: true]", " [pressed: true]", " [selected]", " [checked: false]", " [value: 250]",
             " [value: 3, focused: true]", " [expanded: true]", " [selected: false]"]
    for _ in range(3000):
        lines = [f"[{i}] [{rng.choice(['checkbox', 'button', 'option', 'textbox'])}] [{rng.choice(names)}]"
                 f"{rng.choice(props)}" for i in range(rng.randint(0, 8))]
        tree = "\n".join(lines)
        v = PageView("http://x.test/s?a=1", tree)
        want = [Line(ln) for ln in lines if any(m in ln for m in ("checked: true", "pressed: true", "selected"))]
        assert [ln.raw for ln in v.on_lines] == [ln.raw for ln in want if ln.on], tree
        for x in ("1", "12", "3", "250", "x"):
            assert v.has_value_text(x) is (f"value: {x}" in tree), (x, tree)


def test_short_dates_ask_the_order_only_when_the_plain_scan_does():
    from judge.dates import _find, find_dates, has_date, whole_iso

    rng = random.Random(8)
    chars = "0123456789-/. janfebmarch,st"
    for _ in range(3000):
        text = "".join(rng.choice(chars) for _ in range(rng.randint(1, 40)))
        asked, plain_asked = [], []
        got = find_dates(text, lambda: asked.append(1) or "eu")  # noqa: B023
        want = _find(text, lambda: plain_asked.append(1) or "eu")  # noqa: B023
        assert got == want and bool(asked) == bool(plain_asked), text
        assert find_dates(text, "us") == _find(text, "us"), text
        if whole_iso(text):
            assert has_date("/p " + text + " x", "us"), text
