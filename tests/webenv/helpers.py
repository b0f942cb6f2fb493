"""Small helpers for reading tree text in tests."""

from __future__ import annotations

import re

LINE = re.compile(r"^\[([^\]]+)\] \[([^\]]+)\] \[(.*?)\](?: \[(.*)\])?$")


def find(tree: str, role: str, name: str) -> str:
    """The id of the first line with this role and a name containing `name`; fails the test if none."""
    for line in tree.splitlines():
        m = LINE.match(line)
        if m and m.group(2) == role and name in m.group(3):
            return m.group(1)
    raise AssertionError(f"no [{role}] line named {name!r} in tree:\n{tree[:3000]}")


def line_of(tree: str, ident: str) -> str:
    for line in tree.splitlines():
        if line.startswith(f"[{ident}] "):
            return line
    raise AssertionError(f"no line with id [{ident}]")


def ids(tree: str) -> list[str]:
    return [m.group(1) for m in (LINE.match(x) for x in tree.splitlines()) if m]
