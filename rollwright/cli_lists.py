"""Options that take a list: repeated flags and commas mean the same thing.

A user writes `--judge rule --judge oracle` as often as `--judge rule,oracle`,
and a YAML file gives a real list; each command used to split commas its own
way and keep only the last repeat. This module is the one place that turns
any of those forms into one list, so every command reads them alike. It sits
at the floor of the import stack (stdlib only): config, every command module
and the tests may import it.

    split_list(["rule,oracle", "rule"])          -> ["rule", "oracle"]
    split_list(["70e9", "70e9"], unique=False)   -> ["70e9", "70e9"]
"""

from __future__ import annotations

from collections.abc import Iterable


def split_list(values: str | Iterable[str] | None, *, unique: bool = True) -> list[str]:
    """Each value split on commas, stripped, empties dropped; `unique` keeps the first of repeated names.

    Sizes and other counted values pass `unique=False`: `--judge-params 70e9,70e9` is two judges.
    """
    if values is None:
        return []
    if isinstance(values, str):
        values = [values]
    items = [part.strip() for value in values for part in str(value).split(",") if part.strip()]
    return list(dict.fromkeys(items)) if unique else items


def joined(values: str | Iterable[str] | None) -> str | None:
    """The list as one comma-separated string, for functions whose contract is a spec string; None when empty."""
    items = split_list(values)
    return ",".join(items) if items else None
