"""Pages written from Jinja2 templates with autoescape on, under a strict Content-Security-Policy.

Why this shape: every string a page shows (page text, task text, model output,
even judge names) may be hostile. Autoescape makes all of it text; the CSP
(`default-src 'none'`) means that even markup slipping through could load or
run nothing; the only script is our own static file (`script-src 'self'`,
viewer page only), and the data it reads is JSON in a non-executable
`<script type="application/json">` block whose `<`, `>` and `&` are escaped,
so no value can close the block.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from functools import lru_cache
from typing import Any

from markupsafe import Markup

CSP = "default-src 'none'; img-src 'self'; style-src 'self'; base-uri 'none'; form-action 'none'"
CSP_SCRIPT = CSP + "; script-src 'self'"
STATIC = os.path.join(os.path.dirname(__file__), "static")

_SAFE_NAME = re.compile(r"^[A-Za-z0-9_-]{1,64}$")


@lru_cache(maxsize=1)
def env() -> Any:
    import jinja2

    e = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(os.path.dirname(__file__), "templates")),
                           autoescape=True, trim_blocks=True, lstrip_blocks=True, undefined=jinja2.StrictUndefined)
    e.filters["pct"] = _pct
    return e


def _pct(x: float | None) -> str:
    from report.tables import pct

    return pct(x)


def render(template: str, **ctx: Any) -> str:
    ctx.setdefault("script", False)
    return env().get_template(template).render(csp=CSP_SCRIPT if ctx["script"] else CSP, **ctx)


def write(path: str, text: str | bytes) -> None:
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "wb") as f:
        f.write(text.encode() if isinstance(text, str) else text)


def inert_json(obj: Any) -> Markup:
    """JSON for a `<script type="application/json">` block: no character in it can end the block."""
    s = json.dumps(obj, separators=(",", ":"), ensure_ascii=False)
    s = s.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")
    s = s.replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")
    return Markup(s)


def file_name(traj_id: str) -> str:
    """A trajectory's file name: its id when that is a plain token, else a hash (no path can be smuggled in)."""
    return traj_id if _SAFE_NAME.match(traj_id) else "h" + hashlib.sha256(traj_id.encode()).hexdigest()[:32]


def copy_static(out_dir: str) -> None:
    for name in os.listdir(STATIC):
        with open(os.path.join(STATIC, name), "rb") as f:
            write(os.path.join(out_dir, name), f.read())
