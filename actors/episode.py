"""One Chromium and the episodes it runs, with deadlines and crash recovery; no Ray here.

Why apart from the actor: the same runner serves the BrowserPool actor and the
plain single-process loop the benchmark compares it with, so the only
difference measured is Ray. What it adds around `policies.episode.run_episode`:
  - a deadline on every observe/step and on every policy call (StepTimeout),
    and one on the whole episode (EpisodeTimeout);
  - a browser crash restarts Chromium (once, however many episodes saw it)
    and retries the episode as attempt + 1, up to `max_attempts`, then
    records status `error`;
  - a bot-check page (webenv.challenge: CAPTCHA frames, interstitials, "verify
    you are human", unusual-traffic blocks, empty 403/429 pages) the agent does
    not leave within `blocked_after` observations ends the episode as `blocked`,
    the kind of check on the record, and rests that host (the politeness gate);
  - with `politeness.enabled`, page loads go through a HostGate (the run's
    actor in a pool, an in-process HostLimiter otherwise) and carry the
    identifying user-agent suffix; a start page the gate refuses ends the
    episode at once (status `error`, end_reason `politeness`);
  - every `recycle_after` episodes Chromium is restarted once the episodes in
    flight have drained (measured: a browser grows by tens of MiB per few
    hundred contexts it has held, so without this memory creeps with run size);
  - anything else an episode raises is recorded on its trajectory.
"""

from __future__ import annotations

import asyncio
import time
from typing import Any
from urllib.parse import urlsplit

from actors.errors import EpisodeBlocked, StepTimeout
from actors.specs import EpisodeSpec, EpisodeSummary, PoolSpec
from rollwright.schema import Trajectory, traj_id
from webenv.challenge import detect_challenge

_START_REFUSED = "refused: politeness: "  # how the session reports a start page the gate refused
_PROXY_REFUSED = "refused by the proxy: "  # ... and one our egress proxy refused (a private address)


class GuardedSession:
    """A session whose calls have deadlines and which watches for bot-check pages.

    `blocked` / `block_reason` / `block_host`: the check that ended it and where; `refused`: why the
    politeness gate would not load the start page (nothing else to do in such an episode)."""

    def __init__(self, session: Any, step_timeout: float, blocked_after: int):
        self._s, self._t, self._blocked_after = session, step_timeout, blocked_after
        self.challenge_run = 0
        self.blocked = False
        self.block_reason: str | None = None
        self.block_host: str | None = None
        self.refused: str | None = None
        self.refused_by = ""  # "politeness" or "proxy": what would not load the start page
        self._looks = 0
        self._last: tuple[str, str] | None = None  # the challenge on the last site page seen, and its URL

    @property
    def id(self) -> str:
        return self._s.id

    def __getattr__(self, name: str) -> Any:
        return getattr(self._s, name)

    async def _call(self, what: str, coro: Any) -> Any:
        try:
            obs = await asyncio.wait_for(coro, self._t)
        except TimeoutError:
            raise StepTimeout(f"{what} took longer than {self._t:g}s") from None
        self._looks += 1
        err = getattr(obs, "error", None) or ""
        if self._looks == 1 and _START_REFUSED in err and getattr(obs, "url", "") in ("", "about:blank"):
            self.refused, self.refused_by = err[err.index(_START_REFUSED) + len("refused: "):], "politeness"
            raise EpisodeBlocked(self.refused)
        if self._looks == 1 and _PROXY_REFUSED in err:  # the start page's address is not one agents may reach
            self.refused, self.refused_by = err[err.index("navigation to"):] if "navigation to" in err else err, "proxy"
            raise EpisodeBlocked(self.refused)
        reason = detect_challenge(obs)
        self.challenge_run = self.challenge_run + 1 if reason else 0
        url = getattr(obs, "url", "") or ""
        if url not in ("", "about:blank"):  # going back to a blank tab does not get past the check
            self._last = (reason, url) if reason else None
        if reason and self.challenge_run >= self._blocked_after:
            self._block(f"bot-check page still shown after {self.challenge_run} observations")
            raise EpisodeBlocked(self.block_reason)
        return obs

    def _block(self, why: str) -> None:
        reason, url = self._last or ("bot check", "")
        self.blocked = True
        self.block_host = (urlsplit(url).hostname or "").lower() or None
        self.block_reason = f"{reason} ({why})"

    def ended_on_challenge(self) -> bool:
        """The episode ended (the agent stopped, or its steps ran out) with a bot check the last site page
        it saw (backing off to a blank tab does not get past one): the check, not the agent, ended it, so
        it is `blocked` whatever `blocked_after` says (that count is how long an agent may try to get past
        a check, e.g. one a reload clears)."""
        if self.blocked or self._last is None:
            return False
        self._block("the episode ended on a bot-check page")
        return True

    async def observe(self, *a: Any, **kw: Any) -> Any:
        return await self._call("observe", self._s.observe(*a, **kw))

    async def step(self, *a: Any, **kw: Any) -> Any:
        return await self._call("step", self._s.step(*a, **kw))


class GuardedPolicy:
    """A policy whose every decision has a deadline, and which waits out a restarting LLM server.

    A ServerUnavailable (the client's own retries spent) is retried with
    backoff (1, 2, then every 4 s) for up to `server_wait_s`: the LLMServer actor restarts a dead
    server on the same port, and a decision at temperature 0 is safe to ask again."""

    def __init__(self, policy: Any, timeout: float, server_wait_s: float = 180.0):
        self._p, self._t, self._wait = policy, timeout, server_wait_s
        self.name = getattr(policy, "name", type(policy).__name__)
        self.server_retries = 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self._p, name)

    async def act(self, *a: Any, **kw: Any) -> Any:
        deadline, delay = time.monotonic() + self._wait, 1.0
        while True:
            try:
                return await asyncio.wait_for(self._p.act(*a, **kw), self._t)
            except TimeoutError:
                raise StepTimeout(f"policy took longer than {self._t:g}s") from None
            except Exception as e:
                if type(e).__name__ != "ServerUnavailable" or time.monotonic() + delay > deadline:
                    raise
                self.server_retries += 1
                await asyncio.sleep(delay)
                delay = min(delay * 2, 4.0)  # a restarted server is used within seconds; asking costs little


class EpisodeRunner:
    """Owns one Chromium; `run` may be awaited by many episodes at once."""

    def __init__(self, spec: PoolSpec, policy: Any, gate: Any = None):
        self.spec, self.policy = spec, GuardedPolicy(policy, spec.step_timeout_s)
        polite = spec.politeness if spec.politeness is not None and spec.politeness.enabled else None
        if gate is None and polite is not None:
            from webenv.politeness import HostLimiter, Limits

            gate = HostLimiter(Limits.of(polite))  # one process: its own limits (a pool gets the run's actor)
        self.gate = gate
        self.user_agent_suffix = (polite.user_agent() or None) if polite is not None else None
        self.browser: Any = None
        self._cm: Any = None
        self._gen = 0
        self._lock = asyncio.Lock()
        self.crashes = 0
        self._oracle_client: Any = None
        self._active = 0
        self._since_start = 0
        self._idle = asyncio.Condition()
        self.recycled = 0

    async def start(self) -> None:
        from webenv import Browser, Timeouts

        where: dict[str, Any] = {"host_map": dict(self.spec.host_map)}
        if self.spec.live is not None:  # the open web: names resolved and checked by a proxy of ours
            from actors.live import make_proxy

            where = {"proxy": make_proxy(self.spec.live)}
        self._cm = Browser.launch(headless=True, **where,
                                  timeouts=Timeouts(action_s=self.spec.action_timeout_s,
                                                    step_s=max(15.0, 2 * self.spec.action_timeout_s)))
        self.browser = await self._cm.__aenter__()
        self._gen += 1

    async def close(self) -> None:
        if self._cm is not None:
            try:
                await asyncio.wait_for(self._cm.__aexit__(None, None, None), 30)
            except Exception:  # closing a dead browser: nothing left to save
                pass
            self._cm = self.browser = None

    async def _recover(self, gen: int, crash: bool = True) -> None:
        async with self._lock:
            if gen != self._gen:
                return  # another episode already restarted it
            self.crashes += int(crash)
            try:
                await asyncio.wait_for(self.browser.restart(), 120)
                self._gen += 1
            except Exception:
                await self.close()
                await self.start()

    def _url_policy(self) -> Any:
        from webenv import UrlPolicy

        if self.spec.live is not None:
            from actors.live import url_policy

            return url_policy(self.spec.live)
        return UrlPolicy.offline(self.spec.hosts, self.spec.port) if self.spec.hosts else UrlPolicy()

    def _oracle(self) -> Any:
        """The oracle's `state(session_id)`, one client per runner (offline web only)."""
        if not self.spec.oracle_url:
            return None
        if self._oracle_client is None:
            from sites.oracle import OracleClient

            self._oracle_client = OracleClient(self.spec.oracle_url)
        return self._oracle_client.state

    async def _attempt(self, ep: EpisodeSpec, attempt: int) -> Trajectory:
        from policies.episode import new_trajectory, run_episode

        tid = traj_id(ep.task.task_id, self.policy.name, ep.seed, attempt)
        await self._host_rested(ep.task.start_url)
        session = await asyncio.wait_for(
            self.browser.new_session(ep.task.start_url, policy=self._url_policy(),
                                     extra_headers={"X-Rollwright-Session": tid}, gate=self.gate,
                                     user_agent_suffix=self.user_agent_suffix),
            max(self.spec.step_timeout_s, 60.0))  # a fresh context and first load: a deadline of its own
        guarded = GuardedSession(session, self.spec.step_timeout_s, self.spec.blocked_after)
        record = new_trajectory(ep.task, self.policy.name, ep.seed, attempt)  # filled step by step
        try:
            traj = await asyncio.wait_for(
                run_episode(guarded, self.policy, ep.task, max_steps=self.spec.max_steps,
                            screenshots=self.spec.screenshots, seed=ep.seed, attempt=attempt,
                            oracle=self._oracle(), trajectory=record),
                self.spec.episode_timeout_s)
        except TimeoutError:  # the steps taken so far stay on the record
            traj = record.model_copy(update={
                "status": "error", "end_reason": "episode_timeout",
                "error": f"episode took longer than {self.spec.episode_timeout_s:g}s after {len(record.steps)} steps"})
        except EpisodeBlocked as e:  # the steps taken so far stay on the record
            traj = record.model_copy(update={"status": "blocked", "end_reason": "botcheck", "error": str(e)})
        finally:
            try:
                await asyncio.wait_for(session.close(), 10)
            except Exception:  # a crashed browser's session cannot close; the restart cleans it
                pass
        if guarded.refused:  # the gate would not load the start page: nothing was done
            return traj.model_copy(update={"status": "error", "end_reason": guarded.refused_by, "error": guarded.refused})
        if guarded.blocked or (traj.status != "error" and guarded.ended_on_challenge()):
            traj = traj.model_copy(update={"status": "blocked", "end_reason": "botcheck",
                                           "error": guarded.block_reason})
            await self._tell_challenge(guarded)
        return traj

    async def _tell_challenge(self, guarded: GuardedSession) -> None:
        """Count the bot check against its host and rest the host (bookkeeping: a gate that does not
        answer costs the episode nothing)."""
        if self.gate is None or not guarded.block_host:
            return
        try:
            await asyncio.wait_for(self.gate.challenge(guarded.block_host, guarded.block_reason or ""), 10)
        except Exception:
            pass

    async def _host_rested(self, url: str) -> None:
        """Wait out a rest of the start page's host (a 429, 5xx or bot check elsewhere in the run put it
        there) rather than start an episode whose first load would be refused; a rest longer than the
        episode's deadline is not waited for (the refusal ends that episode). A gate that does not
        answer lets the episode start: the session refuses its loads with the reason."""
        host = (urlsplit(url).hostname or "").lower()
        if self.gate is None or not host:
            return
        deadline = time.monotonic() + self.spec.episode_timeout_s
        while True:
            try:
                left = await asyncio.wait_for(self.gate.rest_left(host), 10)
            except Exception:
                return
            if left <= 0 or time.monotonic() + left > deadline:
                return
            await asyncio.sleep(min(left, 5.0))  # and ask again: another bot check may have lengthened it

    def _failed(self, ep: EpisodeSpec, attempt: int, status: str, reason: str, error: str) -> Trajectory:
        return Trajectory(traj_id=traj_id(ep.task.task_id, self.policy.name, ep.seed, attempt), task=ep.task,
                          policy=self.policy.name, seed=ep.seed, attempt=attempt, status=status,
                          end_reason=reason, error=error)

    async def _maybe_recycle(self) -> None:
        n = self.spec.recycle_after
        if not n or self._since_start < n:
            return
        async with self._idle:
            await self._idle.wait_for(lambda: self._active == 0 or self._since_start < n)
            if self._since_start >= n and self.browser is not None:
                self._since_start = 0
                self.recycled += 1
                await self._recover(self._gen, crash=False)

    async def run(self, ep: EpisodeSpec) -> tuple[Trajectory, int]:
        """The episode's final trajectory and how many browser crashes it went through."""
        await self._maybe_recycle()
        self._active += 1
        self._since_start += 1
        try:
            return await self._run(ep)
        finally:
            self._active -= 1
            async with self._idle:
                self._idle.notify_all()

    async def _run(self, ep: EpisodeSpec) -> tuple[Trajectory, int]:
        from webenv import BrowserCrashed

        attempt, crashes = ep.attempt, 0
        while True:
            gen = self._gen
            try:
                if self.browser is None or not self.browser.alive:
                    raise BrowserCrashed("browser not running")
                return await self._attempt(ep, attempt), crashes
            except BrowserCrashed as e:
                crashes += 1
                await self._recover(gen)
                if attempt + 1 - ep.attempt >= self.spec.max_attempts:
                    return self._failed(ep, attempt, "error", "crash", f"browser crashed: {e}"), crashes
                attempt += 1
            except Exception as e:  # the episode boundary: record what was caught
                return self._failed(ep, attempt, "error", type(e).__name__, f"{type(e).__name__}: {e}"), crashes


def summarize(traj: Trajectory, crashes: int, wall_s: float, node: str = "") -> EpisodeSummary:
    return EpisodeSummary(traj_id=traj.traj_id, task_id=traj.task.task_id, site=traj.task.site, seed=traj.seed,
                          attempt=traj.attempt, status=traj.status, end_reason=traj.end_reason,
                          steps=len(traj.steps), crashes=crashes, wall_s=wall_s, error=traj.error, node=node)


async def timed_run(runner: EpisodeRunner, ep: EpisodeSpec) -> tuple[Trajectory, int, float]:
    t0 = time.monotonic()
    traj, crashes = await runner.run(ep)
    return traj, crashes, time.monotonic() - t0
