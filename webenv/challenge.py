"""Is this page a bot check? `detect_challenge(obs)` names the kind of challenge, or None.

Why generic: the live web has thousands of sites and a handful of bot-check vendors, and those vendors
look alike everywhere: a CAPTCHA widget in an iframe from the vendor's host, an interstitial page with a
stock title ("Just a moment...", "Access denied"), stock wording ("verify you are human", "unusual
traffic from your computer network"), or a 403/429 with next to nothing on it. Nothing here knows a
site; every rule reads the observation an agent gets (title, tree text, frame URLs, document status).

False positives cost more than misses (a booking page ended as `blocked` is a lost episode, a missed
check is only a few wasted steps before `blocked_after`), so:
  - a vendor frame counts only when it is a visible widget: reCAPTCHA v3 and invisible hCaptcha run on
    ordinary pages (`size=invisible`), and reCAPTCHA's challenge frame (`bframe`) sits hidden on every page
    with a v2 checkbox until the checkbox asks for it;
  - stock wording counts in the title or the top of the page, not deep in a page's help text, and never a
    bare "captcha" (ordinary footers say "protected by reCAPTCHA"), "security" or "verify your email";
  - interstitial titles count only on a short page, the way the interstitials are.
"""

from __future__ import annotations

import re
from typing import Any
from urllib.parse import urlsplit

# (vendor, host suffix or path fragment of the widget's frame URL)
_FRAME_VENDORS: list[tuple[str, re.Pattern[str]]] = [
    ("reCAPTCHA", re.compile(r"(^|\.)(google\.com|recaptcha\.net|gstatic\.com)/recaptcha/")),
    ("hCaptcha", re.compile(r"(^|\.)hcaptcha\.com/")),
    ("Cloudflare Turnstile", re.compile(r"(^|\.)challenges\.cloudflare\.com/")),
    ("Arkose FunCaptcha", re.compile(r"(^|\.)(arkoselabs\.com|funcaptcha\.com)/")),
    ("GeeTest", re.compile(r"(^|\.)geetest\.com/")),
    ("DataDome", re.compile(r"(^|\.)captcha-delivery\.com/")),
    ("HUMAN (PerimeterX)", re.compile(r"(^|\.)(px-cloud\.net|px-cdn\.net|perimeterx\.net)/|/px-captcha")),
    ("AWS WAF", re.compile(r"(^|\.)awswaf\.com/|captcha\.awswaf")),
    ("Friendly Captcha", re.compile(r"(^|\.)friendlycaptcha\.(com|eu)/")),
    ("MTCaptcha", re.compile(r"(^|\.)mtcaptcha\.com/")),
    ("Yandex SmartCaptcha", re.compile(r"(^|\.)smartcaptcha\.yandexcloud\.net/")),
    ("Tencent Captcha", re.compile(r"(^|\.)(captcha\.qq\.com|turing\.captcha\.qcloud\.com)/")),
]
_PASSIVE = re.compile(r"[?&#]size=invisible|/recaptcha/(api2|enterprise)/bframe|[?&#]frame=challenge", re.I)

# the titles vendors give their widget frames (the tree shows an iframe as `[id] Iframe <title>`)
_WIDGET_TITLE = re.compile(
    r"\bIframe\b[^\n]*(hcaptcha security challenge|cloudflare security challenge|recaptcha challenge expires|"
    r"verification challenge|datadome captcha|geetest|arkose|funcaptcha|captcha challenge)", re.I)

# wording that only a human check uses: counted in the title or the top of the page
_HUMAN_CHECK = re.compile(
    r"\b(verify|confirm|prove|check(ing)?) (that )?you('re| are) (a )?(human|not a (ro)?bot)\b|"
    r"\bare you (a )?(human|robot)\b|\brobot or human\b|\bi('m| am) not a robot\b|"
    r"\bpress (&|and) hold\b|\b(slide|drag) (the slider )?to (verify|complete the puzzle)\b|"
    r"\bhuman verification\b|\bcomplete the security check\b|\bbot[- ]check\b", re.I)
_UNUSUAL_TRAFFIC = re.compile(
    r"\bunusual traffic\b|\bautomated (queries|requests|access)\b|\baccess to this page has been denied\b|"
    r"\bwhy have i been blocked\b|\byou('ve| have) been blocked\b|\bincapsula incident\b|"
    r"\brequest unsuccessful\b|\btoo many requests\b|\brate limit(ed)?\b", re.I)
_BROWSER_CHECK = re.compile(
    r"\bchecking (your browser|if the site connection is secure)\b|\bverifying (you are human|your browser)\b|"
    r"\benable javascript and cookies to continue\b|\bddos protection by\b", re.I)
# stock interstitial titles: counted on a short page only
_INTERSTITIAL_TITLE = re.compile(
    r"^\s*(just a moment|attention required|access denied|pardon our interruption|one more step|"
    r"security check|robot check|you have been blocked|forbidden|request rejected|blocked)\b", re.I)

TOP_CHARS = 3000  # the top of the tree searched for stock wording
SHORT_PAGE_LINES = 25  # interstitials are this short or shorter (a few lines; a site's own pages are longer)
EMPTY_PAGE_CHARS = 400  # a 403/429 with less text than this is a block, not an error page with a site around it


def _vendor_frame(url: str) -> str | None:
    try:
        u = urlsplit(url)
    except ValueError:
        return None
    where = f"{(u.hostname or '').lower()}{u.path}"
    for vendor, pattern in _FRAME_VENDORS:
        if pattern.search(where):
            return None if _PASSIVE.search(url) else vendor
    return None


def detect_challenge(obs: Any) -> str | None:
    """The kind of bot check `obs` shows, as a short reason ("captcha: hCaptcha frame", "interstitial: 'Just a
    moment...'", "human check: 'verify you are human'", "unusual traffic: ...", "HTTP 429 with an empty page"),
    or None for an ordinary page. `obs`: a webenv Observation (title, axtree, frames, status)."""
    title = (getattr(obs, "title", "") or "").strip()
    tree = getattr(obs, "axtree", "") or ""
    for url in getattr(obs, "frames", None) or []:
        vendor = _vendor_frame(url)
        if vendor:
            return f"captcha: {vendor} frame"
    top = f"{title}\n{tree[:TOP_CHARS]}"
    m = _WIDGET_TITLE.search(tree) if _may_name_a_frame(tree) else None
    if m:
        return f"captcha: a frame titled '{m.group(1)}'"
    for kind, pattern in (("human check", _HUMAN_CHECK), ("browser check", _BROWSER_CHECK),
                          ("unusual traffic", _UNUSUAL_TRAFFIC)):
        m = pattern.search(top)
        if m and (kind != "unusual traffic" or _short(tree) or pattern.search(title)):
            return f"{kind}: '{m.group(0)}'"
    if title and _INTERSTITIAL_TITLE.search(title) and _short(tree):
        return f"interstitial: '{title[:80]}'"
    status = getattr(obs, "status", None)
    if status in (403, 429) and len(_text_only(tree)) < EMPTY_PAGE_CHARS:
        return f"HTTP {status} with an empty page"
    return None


def _may_name_a_frame(tree: str) -> bool:
    """Whether `_WIDGET_TITLE` can match: the word "iframe" in any case. A substring test first, since the
    case-blind pattern over a results page's whole tree cost 1.3 ms per observation; the two characters
    that match "i" case-blind but do not lower to it (dotless i, dotted capital I) send the tree to the
    pattern itself."""
    return "iframe" in tree.lower() or "\u0131" in tree or "\u0130" in tree


def _short(tree: str) -> bool:
    return tree.count("\n") + 1 <= SHORT_PAGE_LINES


_IDS = re.compile(r"\[[\d.]+\]")


def _text_only(tree: str) -> str:
    return _IDS.sub("", tree).strip()
