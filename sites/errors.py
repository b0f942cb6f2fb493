"""Errors of the offline web.

    SitesError                 base
    ├── ServerStartError       a port is taken or uvicorn failed to come up
    └── InventoryError         the inventory file is missing or of another version

Bad search input is not an error of the package: pages answer it with a
message on the form (sites.urlstate.BadState) or a 404 page.
"""

from __future__ import annotations


class SitesError(Exception):
    """Base of the offline web's errors."""


class ServerStartError(SitesError):
    """The sites or oracle server could not listen or start."""


class InventoryError(SitesError):
    """The inventory file is missing, damaged, or built by another version."""
