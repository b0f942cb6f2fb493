"""Is any of these words on the page? The rule judge's one hot loop, as few passes over the page as it can.

Each pass over a 7 kB tree costs microseconds, and a page is asked about a few dozen words (page-kind cues,
filter words), so the words of a list are planned once: a word with no ASCII letter ('×') is looked for in the
page as it is, where a one-character search is nearly free; words that share a long part ('error 404',
'server error') are looked for only when that part is there. Every plan answers exactly what
`any(w.lower().encode() in page_bytes_lowered for w in words)` answers.

The lowered bytes may be Latin-1 rather than UTF-8 (`page_bytes`): a page whose every character fits one byte is
encoded by a copy, not a conversion, and a substring of the page is a substring of its bytes in either encoding.
The words are then folded the same way (a word Latin-1 cannot spell is on no such page).
"""

from __future__ import annotations

import re

_ENC: dict[str, bytes] = {}
_ENC_LATIN: dict[str, bytes | None] = {}
_Plan = tuple[tuple[str, ...], tuple[tuple[bytes | None, tuple[bytes, ...]], ...]]
_PLANS: dict[tuple[str, ...], _Plan] = {}
_PLANS_LATIN: dict[tuple[str, ...], _Plan] = {}
_CASED_OR_UNSURE = re.compile(rb"[A-Za-z?]")  # '?' stands for what did not encode: left to the bytes
_MIN_GATE = 5  # a shared part shorter than this is on most pages anyway


def folded(w: str) -> bytes:
    """The word as the lowered page bytes hold it."""
    e = _ENC.get(w)
    if e is None:
        e = _ENC[w] = w.lower().encode("utf-8")
    return e


def folded_latin(w: str) -> bytes | None:
    """The word as lowered Latin-1 page bytes hold it; None when Latin-1 cannot spell it."""
    try:
        return _ENC_LATIN[w]
    except KeyError:
        try:
            e = w.lower().encode("latin-1")
        except UnicodeEncodeError:
            e = None
        _ENC_LATIN[w] = e
        return e


def page_bytes(page: str) -> tuple[bytes, bool]:
    """The page's bytes, ASCII-lowered, and whether they are Latin-1 (else UTF-8, unencodable characters as '?')."""
    try:
        return page.encode("latin-1").lower(), True
    except UnicodeEncodeError:
        return page.encode("utf-8", "replace").lower(), False


def _gated(words: list[bytes]) -> tuple[tuple[bytes | None, tuple[bytes, ...]], ...]:
    """Groups of words behind the longest part two or more of them share (None: a word on its own)."""
    left, plan = list(words), []
    while left:
        best: tuple[bytes, list[bytes]] | None = None
        for w in left:
            for i in range(len(w)):
                for j in range(i + _MIN_GATE, len(w) + 1):
                    group = [x for x in left if w[i:j] in x]
                    if len(group) >= 2 and (best is None or (len(group), j - i) > (len(best[1]), len(best[0]))):
                        best = (w[i:j], group)
        if best is None:
            plan += [(None, (w,)) for w in left]
            break
        plan.append((best[0], tuple(best[1])))
        left = [x for x in left if x not in best[1]]
    return tuple(plan)


def _plain(words: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(w for w in words if w.lower() == w and not _CASED_OR_UNSURE.search(w.encode("utf-8")))


def _plan(words: tuple[str, ...], latin: bool = False) -> _Plan:
    got = (_PLANS_LATIN if latin else _PLANS).get(words)
    if got is None:
        plain = _plain(words)
        if latin:
            enc = [folded_latin(w) for w in words if w not in plain]
            got = _PLANS_LATIN[words] = (plain, _gated([e for e in enc if e is not None]))
        else:
            got = _PLANS[words] = (plain, _gated([folded(w) for w in words if w not in plain]))
    return got


def any_word(page: str, lowered: bytes | None, words: tuple[str, ...], lower=None, latin: bool = False) -> bool:
    """Whether any of `words` is in the page, case aside. `lowered` is the page's bytes, lowered, Latin-1 if
    `latin`, else UTF-8; or None: `lower()` then gives (bytes, latin) when a word needs them."""
    plain, groups = _plan(words)
    if plain and any(w in page for w in plain):
        return True
    if not groups:
        return False
    if lowered is None:
        lowered, latin = lower()
    b = lowered
    if latin:
        groups = _plan(words, True)[1]
    for gate, group in groups:
        if gate is None:
            if group[0] in b:
                return True
        elif gate in b and any(w in b for w in group):
            return True
    return False
