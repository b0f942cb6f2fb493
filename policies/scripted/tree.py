"""Reading webenv's accessibility-tree text: nodes, their properties, and the page's coarse layout.

The tree is flat text, one element per line in page order,
`[id] [role] [name] [prop: value, ...]`. There is no nesting in it, so
"inside the search form" or "inside this result card" is recovered from
order: a container's members are the lines after it up to the next line
whose role starts a sibling section (`SECTION_ROLES`). That is how a person
skims a page too: a heading or a landmark starts a new part.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_LINE = re.compile(r"^\[([^\]]+)\] \[([^\]]*)\] \[(.*?)\](?: \[(.*)\])?\s*$")
_PROP = re.compile(r"(\w[\w-]*): ((?:[^,\[\]]|\[[^\]]*\])*)")

# Roles that end the part of the page a container opened.
SECTION_ROLES = frozenset({"region", "contentinfo", "complementary", "navigation", "banner", "main", "article",
                           "search", "form"})


@dataclass
class Node:
    id: str
    role: str
    name: str
    props: dict[str, str] = field(default_factory=dict)
    index: int = 0

    @property
    def value(self) -> str:
        return self.props.get("value", "")

    @property
    def checked(self) -> bool:
        return self.props.get("checked", "false") == "true"

    @property
    def pressed(self) -> bool:
        return self.props.get("pressed", "false") == "true" or self.props.get("current", "") not in ("", "false")

    @property
    def expanded(self) -> bool:
        return self.props.get("expanded", "false") == "true"

    @property
    def disabled(self) -> bool:
        return self.props.get("disabled", "false") == "true"

    @property
    def url(self) -> str:
        return self.props.get("url", "")


def parse_props(text: str | None) -> dict[str, str]:
    return {m.group(1): m.group(2).strip() for m in _PROP.finditer(text or "")}


class Tree:
    """The parsed tree of one observation, with the finders the plans use."""

    def __init__(self, axtree: str):
        self.nodes: list[Node] = []
        for line in (axtree or "").splitlines():
            m = _LINE.match(line.strip())
            if m:
                self.nodes.append(Node(m.group(1), m.group(2), m.group(3), parse_props(m.group(4)),
                                       len(self.nodes)))

    def __iter__(self):
        return iter(self.nodes)

    def find(self, role: str | tuple[str, ...], pattern: str | re.Pattern | None = None, *,
             within: list[Node] | None = None, enabled: bool = False) -> Node | None:
        found = self.find_all(role, pattern, within=within, enabled=enabled)
        return found[0] if found else None

    def find_all(self, role: str | tuple[str, ...], pattern: str | re.Pattern | None = None, *,
                 within: list[Node] | None = None, enabled: bool = False) -> list[Node]:
        roles = (role,) if isinstance(role, str) else role
        rx = re.compile(pattern, re.I) if isinstance(pattern, str) else pattern
        return [n for n in (self.nodes if within is None else within)
                if n.role in roles and (rx is None or rx.search(n.name)) and not (enabled and n.disabled)]

    def section(self, start: Node, stop_roles: frozenset[str] = SECTION_ROLES) -> list[Node]:
        """The lines after `start` up to the next one whose role opens a new part of the page."""
        out = []
        for n in self.nodes[start.index + 1:]:
            if n.role in stop_roles:
                break
            out.append(n)
        return out

    def after(self, start: Node, count: int = 4) -> list[Node]:
        return self.nodes[start.index + 1:start.index + 1 + count]

    def text(self, nodes: list[Node] | None = None) -> str:
        return " \n".join(n.name for n in (self.nodes if nodes is None else nodes) if n.name)

    def dialog(self, pattern: str) -> Node | None:
        return self.find("dialog", pattern)


def clean(text: str) -> str:
    """Lower case, single spaces, no punctuation: for comparing a label with a wanted value."""
    return " ".join(re.sub(r"[^\w\s+$.]", " ", str(text).casefold()).split())
