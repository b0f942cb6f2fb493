"""Finding a site: by name or host, among the 20 hand-made sites and any generated variant.

Why apart from the table (`sites.specs`): a name or host may be a generated variant's, and variants are
built from the table's specs, so the lookups that reach variants sit one level above both. Code outside
`sites/` keeps importing `SITES` and `SiteSpec` from here.
"""

from __future__ import annotations

from sites.specs import SITES, SiteSpec
from sites.variants import variant_named

__all__ = [
    "PUBLIC_SUFFIX", "SITES", "SiteSpec", "hosts", "public_host", "site_by_host", "site_by_name", "sites_selling", "start_url",
]

_BY_NAME = {s.name: s for s in SITES}
_BY_HOST = {s.host: s for s in SITES}


def site_by_name(name: str) -> SiteSpec:
    """The spec named `name` (one of the 20, or a variant's name, which says its seed and index: any process
    rebuilds the same variant from it); KeyError with the known names when there is none."""
    spec = _BY_NAME.get(name)
    if spec is None:
        spec = variant_named(name)
    if spec is None:
        raise KeyError(f"no site named {name!r}; known: {', '.join(_BY_NAME)} and variants NAME-SEED-INDEX")
    return spec


PUBLIC_SUFFIX = ".example.com"  # RFC 2606: a public-looking domain that no real site can ever own


def public_host(site: SiteSpec | str) -> str:
    """The name a site also answers to as if it were on the open web (`staylane.example.com`): live mode's
    tests reach the offline web through the same proxy and resolver a real site goes through."""
    spec = site_by_name(site) if isinstance(site, str) else site
    return f"{spec.name}{PUBLIC_SUFFIX}"


def site_by_host(host: str) -> SiteSpec | None:
    """The spec serving `host` (a Host header, with or without its port): its own `.test` name or its
    public-looking alias (`public_host`)."""
    h = host.split(":")[0].lower().rstrip(".")
    spec = _BY_HOST.get(h)
    if spec is None and h.endswith(PUBLIC_SUFFIX):
        try:
            spec = site_by_name(h[: -len(PUBLIC_SUFFIX)])
        except KeyError:
            return None
    if spec is None and h.endswith(".test"):
        spec = variant_named(h[: -len(".test")])
    return spec


def hosts() -> list[str]:
    return [s.host for s in SITES]


def start_url(site: SiteSpec | str, port: int) -> str:
    spec = site_by_name(site) if isinstance(site, str) else site
    return f"http://{spec.host}:{port}/"


def sites_selling(product: str) -> list[SiteSpec]:
    """Sites whose pages sell `product` ("stays", "flights", "bus", "routes")."""
    return [s for s in SITES if product in s.sells]
