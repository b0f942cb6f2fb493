"""Telling tasks apart: normalised text for exact duplicates, word shingles for near ones.

Why two levels: an LLM asked for "new" tasks often returns an old one with a
word swapped ("two adults" for "2 adults", "from" for "for"); exact matching
misses those, while comparing every pair with a costly measure would not
scale to a programmatic set of 10,000. The generator uses the exact key (and
constraint sets); LLM generation, with tens of tasks per site, adds the
near-duplicate test.
"""

from __future__ import annotations

import re
import unicodedata
from difflib import SequenceMatcher

_NUMBER_WORDS = {"one": "1", "two": "2", "three": "3", "four": "4", "five": "5", "six": "6", "seven": "7",
                 "eight": "8", "nine": "9", "ten": "10", "a couple": "2"}
_STOP = frozenset("a an the for in on at to of and with from please me my i we our us is that this".split())
_ORDINAL = re.compile(r"\b(\d+)(st|nd|rd|th)\b")


def normalise(text: str) -> str:
    """Lower case, accents and punctuation dropped, numbers as digits, spaces collapsed."""
    t = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode().lower()
    t = _ORDINAL.sub(r"\1", t)
    t = re.sub(r"[^a-z0-9$]+", " ", t)
    words = [_NUMBER_WORDS.get(w, w) for w in t.split()]
    return " ".join(words)


def _content(text: str) -> list[str]:
    return [w for w in normalise(text).split() if w not in _STOP]


def shingles(text: str, n: int = 2) -> frozenset[tuple[str, ...]]:
    w = _content(text)
    if len(w) < n:
        return frozenset({tuple(w)})
    return frozenset(tuple(w[i:i + n]) for i in range(len(w) - n + 1))


def salient(text: str) -> frozenset[str]:
    """The words that make a task itself: numbers (dates, counts, prices) and names (places, months)."""
    words = re.findall(r"[A-Za-z\u00C0-\u024F][\w'\u00C0-\u024F-]*", text)
    names = {normalise(w) for w in words[1:] if w[0].isupper() and w not in ("I",)}
    return frozenset({w for w in normalise(text).split() if w.isdigit()} | names)


def similarity(a: str, b: str) -> float:
    """The larger of bigram Jaccard (on content words) and character-sequence ratio."""
    sa, sb = shingles(a), shingles(b)
    jac = len(sa & sb) / max(1, len(sa | sb))
    if jac >= 0.9:
        return jac
    return max(jac, SequenceMatcher(None, " ".join(_content(a)), " ".join(_content(b))).ratio())


def is_near_duplicate(a: str, b: str, threshold: float = 0.75) -> bool:
    """Same text once normalised, or the same names and numbers in much the same words."""
    return normalise(a) == normalise(b) or (salient(a) == salient(b) and similarity(a, b) >= threshold)


class Deduper:
    """Keeps the first of each group of (near-)duplicates among what it has seen."""

    def __init__(self, existing: list[str] = (), near: bool = True, threshold: float = 0.75):
        self.near, self.threshold = near, threshold
        self._keys: set[str] = set()
        self._texts: list[str] = []
        for t in existing:
            self.add(t)

    def seen(self, text: str) -> bool:
        if normalise(text) in self._keys:
            return True
        return self.near and any(is_near_duplicate(text, t, self.threshold) for t in self._texts)

    def add(self, text: str) -> bool:
        """Record `text`; False when it duplicates something already seen."""
        if self.seen(text):
            return False
        self._keys.add(normalise(text))
        if self.near:
            self._texts.append(text)
        return True
