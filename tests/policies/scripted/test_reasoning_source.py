"""The reasoning texts are complete and varied; the teacher's source has no per-site knowledge."""

import pathlib
import random
import re

from policies.scripted.moves import Move
from policies.scripted.reasoning import _T, explain
from sites.catalog import SITES

SRC = pathlib.Path(__file__).resolve().parents[3] / "policies" / "scripted"
DETAIL = {"label": "Check-in", "value": "Paris", "option": "Paris, France", "date": "February 8, 2027",
          "name": "Monday, February 8, 2027", "shown": "January 2027", "direction": "forward", "hint": "DD/MM/YYYY",
          "noun": "adults", "have": 2, "want": 3, "dir": "up", "summary": "2 adults", "off": {"adults": 3},
          "tab": "Stays", "filter": "max_price", "count": 10, "misses": [], "facts": {"price": 120.0},
          "title": "The Lumen Hotel", "heading": "Paris: 14 properties found", "page": "home", "kind": "location",
          "autocomplete": True}


def test_every_template_renders_without_leftover_placeholders():
    for why, templates in _T.items():
        for i in range(len(templates) * 4):
            text = explain(Move("click [1]", why, dict(DETAIL)), random.Random(i))
            assert text and "{" not in text and "}" not in text, (why, text)


def test_reasoning_varies_across_episodes_and_names_what_it_acts_on():
    texts = {explain(Move("type [3] [Paris] [0]", "type_place", dict(DETAIL)), random.Random(i)) for i in range(20)}
    assert len(texts) >= 3 and all("Paris" in t for t in texts)


def test_teacher_source_names_no_site_and_reads_no_oracle():
    names = [s.name for s in SITES] + [s.host for s in SITES] + [s.title for s in SITES]
    for path in SRC.glob("*.py"):
        text = path.read_text()
        for n in names:
            assert not re.search(rf"\b{re.escape(n)}\b", text, re.I), (path.name, n)
        assert not re.search(r"^\s*(from|import) (sites|judge)\b", text, re.M), path.name
        assert "oracle" not in text.replace("never the\noracle", ""), path.name
        assert "goto [" not in text, path.name
