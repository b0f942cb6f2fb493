"""Route chat requests over several servers: new trajectories to the least-loaded, later steps sticky.

Why sticky: every step of one trajectory repeats a long shared prefix (system
prompt, demonstrations, task, history). vLLM's prefix cache keeps it only on
the server that saw it, so sending a trajectory's later steps to the same
server skips recomputing it. Why least-outstanding-requests for a new key:
episodes differ wildly in length, so round-robin piles work on one server.

A server that fails with ServerUnavailable is benched for `cooldown_s`; its
keys move to the next least-loaded healthy server (stickiness is a cache hint,
never a correctness need). The key map is bounded (LRU, `max_keys`) and
`release(key)` drops a finished trajectory, so memory stays flat.
"""

from __future__ import annotations

import hashlib
import time
from collections import OrderedDict
from typing import Any

from policies.client import ChatClient, ChatResult
from policies.errors import ServerUnavailable


class ServerPool:
    def __init__(self, clients: list[ChatClient], *, cooldown_s: float = 10.0, max_keys: int = 100_000):
        if not clients:
            raise ValueError("ServerPool needs at least one client")
        self.clients = list(clients)
        self.cooldown_s, self.max_keys = cooldown_s, max_keys
        self._sticky: OrderedDict[str, int] = OrderedDict()
        self._keys_on = [0] * len(self.clients)  # sticky keys per server: tie-break for new keys
        self._benched_until = [0.0] * len(self.clients)
        self._next = 0  # rotates ties so equal servers share new keys

    @property
    def model(self) -> str:
        return self.clients[0].model

    def server_for(self, key: str) -> int:
        """The index of the server `key` sticks to, choosing (and remembering) one for a new key."""
        i = self._sticky.get(key)
        if i is not None and not self._benched(i):
            self._sticky.move_to_end(key)
            return i
        if i is not None:
            self._unstick(key)
        i = self._least_loaded()
        self._sticky[key] = i
        self._keys_on[i] += 1
        while len(self._sticky) > self.max_keys:
            old, j = self._sticky.popitem(last=False)
            self._keys_on[j] -= 1
        return i

    def release(self, key: str) -> None:
        """Forget a finished trajectory's server."""
        if key in self._sticky:
            self._unstick(key)

    async def chat(self, key: str, messages: list[dict], **sampling: Any) -> ChatResult:
        """Send to `key`'s server; on ServerUnavailable bench it and try each other healthy server once."""
        tried: set[int] = set()
        while True:
            i = self.server_for(key)
            tried.add(i)
            try:
                return await self.clients[i].chat(messages, **sampling)
            except ServerUnavailable:
                self._benched_until[i] = time.monotonic() + self.cooldown_s
                if all(j in tried or self._benched(j) for j in range(len(self.clients))):
                    raise

    async def aclose(self) -> None:
        for c in self.clients:
            await c.aclose()

    async def __aenter__(self) -> ServerPool:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()

    def _benched(self, i: int) -> bool:
        return self._benched_until[i] > time.monotonic()

    def _unstick(self, key: str) -> None:
        self._keys_on[self._sticky.pop(key)] -= 1

    def _least_loaded(self) -> int:
        n = len(self.clients)
        healthy = [i for i in range(n) if not self._benched(i)] or list(range(n))
        order = sorted(healthy, key=lambda i: (self.clients[i].in_flight, self._keys_on[i], (i - self._next) % n))
        self._next = (order[0] + 1) % n
        return order[0]


class RoutedClient:
    """A ServerPool behind the one-client interface (`chat(messages, ...)`), for callers with no trajectory key.

    Why: a judge asks about every step of a trajectory with the same opening (its rules, the task, the
    constraints) and only the page after it changes. Keying each request by that opening (the system
    message and the first `opening` paragraphs of the first user message: for the llm/vlm judges the
    task and its constraints) sends one trajectory's questions to one server, whose prefix cache then
    holds the opening, and other tasks to the least-loaded server, as ServerPool does for the teacher.
    """

    def __init__(self, pool: ServerPool, opening: int = 2):
        self.pool, self.opening = pool, opening

    @property
    def model(self) -> str:
        return self.pool.model

    def key(self, messages: list[dict]) -> str:
        def text(m: dict) -> str:
            c = m.get("content", "")
            return c if isinstance(c, str) else " ".join(p.get("text", "") for p in c if isinstance(p, dict))

        system = "".join(text(m) for m in messages if m.get("role") == "system")
        user = next((text(m) for m in messages if m.get("role") == "user"), "")
        head = "\n\n".join(user.split("\n\n")[: self.opening])
        return hashlib.sha1(f"{system}\0{head}".encode()).hexdigest()

    async def chat(self, messages: list[dict], **sampling: Any) -> ChatResult:
        return await self.pool.chat(self.key(messages), messages, **sampling)

    async def aclose(self) -> None:
        await self.pool.aclose()
