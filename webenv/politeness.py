"""Per-host politeness: how many page loads of one host at once, how far apart, how long a host rests
after it said "too many" (429), failed (5xx) or showed a bot check, and how many loads a run may make.

Why per host: a site's operator sees the traffic of one host, not of our run; ten pools that are each
polite can still flood one site together, so the limits are kept per host over the whole run (the Ray
actor in `actors.host_gate` holds one `HostLimiter` for every pool). Why page loads only: the
main-frame document is what costs a site its work (a search, a rendered page) and what a person
clicking makes; the images, scripts and XHRs a page pulls after it are the site's own design, and
gating them would only break pages.

The interface (`HostGate`), four async calls:
    grant = await gate.acquire(host, wait_s)   # before a main-frame document load; may wait up to wait_s
    await gate.release(grant.ticket, status, retry_after)   # when that load ended (status None: it failed)
    await gate.challenge(host, reason)         # an episode on host ended blocked by a bot check
    await gate.rest_left(host)                 # seconds the host still rests (an episode waits before starting)
    await gate.summary()                       # per-host figures for RUN/summary.json

A refused grant says why (`Grant.refused`, text starting "politeness: "); the session aborts the
load and the agent reads the reason as its action's error. Nothing here imports Ray or Playwright.
"""

from __future__ import annotations

import asyncio
import email.utils
import itertools
import time
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Protocol

REFUSED = "politeness: "  # every refusal starts so; callers look for it in observation errors
RETRY_AFTER_MAX_S = 86400.0  # a Retry-After beyond a day is a wrong date, not a request


@dataclass(frozen=True)
class Limits:
    """The figures `PolitenessConfig` (rollwright.config) sets; the defaults are the config's, reasons in
    docs/guides/politeness.md."""

    max_concurrent: int = 2
    min_interval_s: float = 1.0
    backoff_base_s: float = 5.0
    backoff_max_s: float = 300.0
    challenge_backoff_s: float = 60.0
    budget: int = 2000
    hold_max_s: float = 120.0
    """A load never released (its pool died mid-load) gives its slot back after this long."""

    @classmethod
    def of(cls, config: Any) -> Limits:
        """From rollwright.config.PolitenessConfig, or anything with fields of these names (missing ones
        keep their defaults)."""
        return cls(**{f.name: getattr(config, f.name) for f in fields(cls) if hasattr(config, f.name)})


@dataclass(frozen=True)
class Grant:
    """The answer to `acquire`: a ticket to release, or why the load may not happen."""

    ticket: str | None
    refused: str | None = None
    waited_s: float = 0.0


class HostGate(Protocol):
    """What a session needs of a politeness gate (HostLimiter, actors.host_gate.RayHostGate)."""

    async def acquire(self, host: str, wait_s: float) -> Grant: ...

    @staticmethod
    def _refused(h: _Host, t0: float, why: str) -> Grant:
        waited = time.monotonic() - t0
        h.stats.waited_s += waited
        return Grant(None, REFUSED + why, waited)

    async def release(self, ticket: str, status: int | None = None, retry_after: str | None = None) -> None: ...

    async def challenge(self, host: str, reason: str) -> None: ...

    async def rest_left(self, host: str) -> float: ...

    async def summary(self) -> dict[str, Any]: ...


@dataclass
class HostStats:
    """One host's figures over the run (RUN/summary.json's `politeness.hosts`)."""

    loads: int = 0
    waited_s: float = 0.0
    backoffs: int = 0
    backoff_s: float = 0.0
    http_429: int = 0
    http_5xx: int = 0
    refused_budget: int = 0
    refused_wait: int = 0
    challenges: int = 0
    challenge_reasons: dict[str, int] = field(default_factory=dict)


@dataclass
class _Host:
    stats: HostStats = field(default_factory=HostStats)
    inflight: dict[str, float] = field(default_factory=dict)  # ticket -> when its load started
    last_start: float = float("-inf")
    paused_until: float = 0.0
    pause_cause: str = ""
    errors_in_row: int = 0
    challenges_in_row: int = 0
    cond: asyncio.Condition = field(default_factory=asyncio.Condition)


def retry_after_s(value: str | None) -> float | None:
    """Seconds a Retry-After header asks for (delta-seconds or an HTTP date); None if absent or unreadable."""
    if not value:
        return None
    v = value.strip()
    if v.isdigit():
        return float(v)
    try:
        when = email.utils.parsedate_to_datetime(v)
    except (TypeError, ValueError):
        return None
    if when is None:
        return None
    return max(0.0, when.timestamp() - time.time())


class HostLimiter:
    """The limits of `Limits`, kept for every host one process (or one Ray actor) sees; asyncio only."""

    def __init__(self, limits: Limits | None = None) -> None:
        self.limits = limits or Limits()
        self._hosts: dict[str, _Host] = {}
        self._tickets: dict[str, str] = {}  # ticket -> host
        self._ids = itertools.count(1)

    def _host(self, host: str) -> _Host:
        h = self._hosts.get(host)
        if h is None:
            h = self._hosts[host] = _Host()
        return h

    def _expire(self, h: _Host, now: float) -> None:
        for ticket, started in list(h.inflight.items()):
            if now - started > self.limits.hold_max_s:
                h.inflight.pop(ticket)
                self._tickets.pop(ticket, None)

    async def acquire(self, host: str, wait_s: float) -> Grant:
        """A slot for one page load of `host`, waiting at most `wait_s` for the concurrency cap, the
        interval and any pause; refused at once when the budget is spent or a pause outlasts the wait."""
        lim, h = self.limits, self._host(host)
        t0 = time.monotonic()
        deadline = t0 + max(0.0, wait_s)
        async with h.cond:
            while True:
                now = time.monotonic()
                self._expire(h, now)
                if h.stats.loads >= lim.budget:
                    h.stats.refused_budget += 1
                    return self._refused(h, t0, f"{host} has had its {lim.budget} page loads for this run "
                                                "(politeness.budget)")
                ready_at = max(h.last_start + lim.min_interval_s, h.paused_until)
                if len(h.inflight) < lim.max_concurrent and now >= ready_at:
                    break
                if ready_at > deadline:  # no waiting within the deadline can help
                    h.stats.refused_wait += 1
                    why = (f"rests {h.paused_until - now:.0f} s more after {h.pause_cause}"
                           if h.paused_until >= ready_at else f"may load once every {lim.min_interval_s:g} s")
                    return self._refused(h, t0, f"{host} {why}; try later or another site")
                if now >= deadline:
                    h.stats.refused_wait += 1
                    return self._refused(h, t0, f"no page load of {host} could start within {wait_s:.1f} s "
                                                f"({len(h.inflight)} in flight, at most {lim.max_concurrent})")
                wake = deadline
                if len(h.inflight) < lim.max_concurrent:
                    wake = min(wake, ready_at)
                elif h.inflight:
                    wake = min(wake, min(h.inflight.values()) + lim.hold_max_s)
                try:
                    await asyncio.wait_for(h.cond.wait(), max(0.0, wake - now))
                except TimeoutError:
                    pass
            ticket = f"{host}#{next(self._ids)}"
            h.inflight[ticket] = now
            h.last_start = now
            h.stats.loads += 1
            h.stats.waited_s += now - t0
            self._tickets[ticket] = host
            return Grant(ticket, None, now - t0)

    @staticmethod
    def _refused(h: _Host, t0: float, why: str) -> Grant:
        waited = time.monotonic() - t0
        h.stats.waited_s += waited
        return Grant(None, REFUSED + why, waited)

    async def release(self, ticket: str, status: int | None = None, retry_after: str | None = None) -> None:
        """The load behind `ticket` ended with HTTP `status` (None: it failed or was cut short). A 429 or
        5xx rests the host: as long as its Retry-After asks, else backoff_base_s doubling per error in a
        row up to backoff_max_s; a success (below 400) ends the run of errors."""
        host = self._tickets.pop(ticket, None)
        if host is None:
            return  # released twice, or expired after hold_max_s
        h = self._hosts[host]
        async with h.cond:
            h.inflight.pop(ticket, None)
            if status is not None:
                self._status(h, status, retry_after)
            h.cond.notify_all()

    def _status(self, h: _Host, status: int, retry_after: str | None) -> None:
        lim = self.limits
        if status == 429 or 500 <= status < 600:
            if status == 429:
                h.stats.http_429 += 1
            else:
                h.stats.http_5xx += 1
            h.errors_in_row += 1
            asked = retry_after_s(retry_after)
            if asked is not None:  # the site said how long: that, in full (loads meanwhile are refused, not held)
                delay = min(asked, RETRY_AFTER_MAX_S)
            else:
                delay = min(lim.backoff_base_s * 2 ** (h.errors_in_row - 1), lim.backoff_max_s)
            self._pause(h, delay, f"HTTP {status}")
        elif status < 400:
            h.errors_in_row = 0

    def _pause(self, h: _Host, delay: float, cause: str) -> None:
        until = time.monotonic() + delay
        if until > h.paused_until:
            h.paused_until, h.pause_cause = until, cause
        h.stats.backoffs += 1
        h.stats.backoff_s += delay

    async def challenge(self, host: str, reason: str) -> None:
        """An episode on `host` was blocked by a bot check: count it and rest the host
        (challenge_backoff_s, doubling per challenge of this host, capped at backoff_max_s)."""
        h, lim = self._host(host), self.limits
        async with h.cond:
            h.stats.challenges += 1
            kind = reason.split(":")[0].strip()[:60] or "challenge"
            h.stats.challenge_reasons[kind] = h.stats.challenge_reasons.get(kind, 0) + 1
            h.challenges_in_row += 1
            if lim.challenge_backoff_s > 0:
                delay = lim.challenge_backoff_s * 2 ** (h.challenges_in_row - 1)
                self._pause(h, min(delay, lim.backoff_max_s), "a bot check")
            h.cond.notify_all()

    async def rest_left(self, host: str) -> float:
        """Seconds `host` still rests after a 429, 5xx or bot check (0 when it may load now, interval aside)."""
        h = self._hosts.get(host)
        return max(0.0, h.paused_until - time.monotonic()) if h else 0.0

    async def summary(self) -> dict[str, Any]:
        """{"limits": ..., "hosts": {host: HostStats as a dict}, "totals": sums over hosts}."""
        hosts = {}
        for name, h in sorted(self._hosts.items()):
            d = asdict(h.stats)
            d["waited_s"], d["backoff_s"] = round(d["waited_s"], 3), round(d["backoff_s"], 3)
            hosts[name] = d
        totals: dict[str, Any] = {k: 0 for k in ("loads", "waited_s", "backoffs", "http_429", "http_5xx",
                                                  "refused_budget", "refused_wait", "challenges")}
        for d in hosts.values():
            for k in totals:
                totals[k] += d[k]
        totals["waited_s"] = round(totals["waited_s"], 3)
        return {"limits": asdict(self.limits), "hosts": hosts, "totals": totals}
