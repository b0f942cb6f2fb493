"""An async client for one OpenAI-compatible chat server (vLLM, SGLang, `transformers serve`, hosted APIs).

Why our own thin client rather than the `openai` library: the agent loop
needs exactly one call (`/chat/completions`, non-streaming) with a per-server
concurrency cap, a retry policy we choose (jittered exponential backoff on
429, 5xx and connection errors; never on other 4xx, where a resend cannot
help), and errors mapped onto `policies.errors`. Why aiohttp under it rather
than httpx: measured side by side in bench/client.py, httpx's pure-Python
HTTP stack costs ~1-2.5 ms a request over a raw socket exchange on this
machine, aiohttp's C parser ~0.3 ms; at thousands of agent steps a minute
that is the difference. (aiohttp is already in the tree through ray[default].)

    client = ChatClient("http://127.0.0.1:8000/v1", model="meta-llama/Llama-3.3-70B-Instruct")
    result = await client.chat([{"role": "user", "content": "hi"}], max_tokens=64)
    await client.aclose()

The HTTP session and the semaphore are made on first use, inside the running
event loop, so a ChatClient can be built anywhere (a Ray actor's __init__, a
fixture) and used from the loop that calls it.
"""

from __future__ import annotations

import asyncio
import base64
import json
import random
import re
import time
from typing import Any
from urllib.parse import urlsplit

import aiohttp
from pydantic import BaseModel, Field

from policies.errors import ContextExceeded, PolicyError, RequestRejected, ServerUnavailable

# what vLLM, SGLang, transformers serve and OpenAI say when prompt + answer do not fit
_CONTEXT_MSG = re.compile(
    r"maximum context length|context length|context window|max-model-len|max_model_len|"
    r"takes at most|too many tokens|prompt is too long|exceeds the model",
    re.I,
)


class ChatResult(BaseModel):
    text: str
    prompt_tokens: int
    completion_tokens: int
    latency_ms: float = Field(description="wall time of the whole call: queueing, retries, transfer")
    model: str
    finish_reason: str | None = None
    attempts: int = 1


def image_part(data: bytes) -> dict[str, Any]:
    """An OpenAI `image_url` content part holding `data` (PNG or JPEG bytes) as a data URL."""
    mime = "image/jpeg" if data[:3] == b"\xff\xd8\xff" else "image/png"
    return {"type": "image_url", "image_url": {"url": f"data:{mime};base64,{base64.b64encode(data).decode()}"}}


def with_images(messages: list[dict], images: list[bytes]) -> list[dict]:
    """Attach images as content parts to the last user message (a copy; the input is left alone)."""
    out = [dict(m) for m in messages]
    for m in reversed(out):
        if m.get("role") == "user":
            content = m.get("content", "")
            parts = list(content) if isinstance(content, list) else [{"type": "text", "text": str(content)}]
            m["content"] = parts + [image_part(b) for b in images]
            return out
    return out + [{"role": "user", "content": [image_part(b) for b in images]}]


def _normalise_base(url: str) -> str:
    url = url.rstrip("/")
    return url if urlsplit(url).path not in ("", "/") else url + "/v1"


class ChatClient:
    """One server. `in_flight` counts calls started and not finished (queued included); pools route on it."""

    def __init__(self, base_url: str, model: str, *, max_concurrency: int = 16, timeout_s: float = 60,
                 max_retries: int = 4, api_key: str = "EMPTY", backoff_s: float = 0.5, backoff_cap_s: float = 8.0):
        if max_concurrency < 1:
            raise ValueError("max_concurrency must be >= 1")
        self.base_url = _normalise_base(base_url)
        self.model = model
        self.max_concurrency = max_concurrency
        self.timeout_s = timeout_s
        self.max_retries = max_retries
        self.backoff_s, self.backoff_cap_s = backoff_s, backoff_cap_s
        self._headers = {"Authorization": f"Bearer {api_key}", "Content-Type": "application/json"}
        self._http: aiohttp.ClientSession | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._sem: asyncio.Semaphore | None = None
        self._sem_loop: asyncio.AbstractEventLoop | None = None
        self.in_flight = 0
        self.requests_sent = 0  # HTTP attempts, retries included

    def __repr__(self) -> str:
        return f"ChatClient({self.base_url!r}, model={self.model!r})"

    def _ensure(self) -> tuple[aiohttp.ClientSession, asyncio.Semaphore]:
        loop = asyncio.get_running_loop()
        if self._http is not None and self._loop is not loop:  # reused from another event loop: start afresh
            self._abandon()
        if self._http is None or self._http.closed:
            self._http = aiohttp.ClientSession(
                headers=self._headers,
                timeout=aiohttp.ClientTimeout(total=self.timeout_s, sock_connect=min(10.0, self.timeout_s)),
                connector=aiohttp.TCPConnector(limit=self.max_concurrency, keepalive_timeout=30),
            )
            self._loop = loop
        if self._sem is None or self._sem_loop is not loop:
            self._sem, self._sem_loop = asyncio.Semaphore(self.max_concurrency), loop
        return self._http, self._sem

    def _abandon(self) -> None:
        """Drop a session whose loop is gone or another; its sockets are closed without awaiting."""
        http, self._http = self._http, None
        try:
            http.connector._close()  # the synchronous part of close(); nothing to await on a foreign loop
            http._connector = None
        except Exception:  # a closed loop may refuse; the sockets go with the garbage collector
            pass

    def payload(self, messages: list[dict], *, temperature: float = 0.0, top_p: float = 1.0, max_tokens: int = 512,
                seed: int | None = None, stop: str | list[str] | None = None, images: list[bytes] | None = None,
                extra: dict[str, Any] | None = None) -> dict[str, Any]:
        """The JSON body of one chat request (exposed so tests and the benchmark can inspect it)."""
        body: dict[str, Any] = {
            "model": self.model,
            "messages": with_images(messages, images) if images else messages,
            "temperature": temperature, "top_p": top_p, "max_tokens": max_tokens, "stream": False,
        }
        if seed is not None:
            body["seed"] = seed
        if stop:
            body["stop"] = [stop] if isinstance(stop, str) else list(stop)
        if extra:
            body.update(extra)
        return body

    async def chat(self, messages: list[dict], *, temperature: float = 0.0, top_p: float = 1.0, max_tokens: int = 512,
                   seed: int | None = None, stop: str | list[str] | None = None, images: list[bytes] | None = None,
                   extra: dict[str, Any] | None = None) -> ChatResult:
        """One completion. Raises ContextExceeded, RequestRejected (4xx) or ServerUnavailable (after retries)."""
        body = self.payload(messages, temperature=temperature, top_p=top_p, max_tokens=max_tokens, seed=seed,
                            stop=stop, images=images, extra=extra)
        t0 = time.perf_counter()
        self.in_flight += 1
        try:
            http, sem = self._ensure()
            async with sem:
                data, attempts = await self._post_with_retries(http, body)
        finally:
            self.in_flight -= 1
        return self._result(data, attempts, (time.perf_counter() - t0) * 1000)

    async def _post_with_retries(self, http: aiohttp.ClientSession, body: dict) -> tuple[dict, int]:
        url, data = self.base_url + "/chat/completions", json.dumps(body).encode()
        last, status = "", None
        for attempt in range(self.max_retries + 1):
            retry_after: float | None = None
            self.requests_sent += 1
            try:
                async with http.post(url, data=data) as resp:
                    status, raw, retry_after = resp.status, await resp.read(), _retry_after(resp.headers)
            except (TimeoutError, aiohttp.ClientError) as e:  # refused, reset, timeouts, bad framing
                last, status = f"{type(e).__name__}: {e}".rstrip(": "), None
            else:
                if status < 300:
                    try:
                        return json.loads(raw), attempt + 1
                    except ValueError:
                        raise ServerUnavailable(f"LLM server {self.base_url}: reply is not JSON", status) from None
                last = _detail(raw)
                if status != 429 and status < 500:
                    if _CONTEXT_MSG.search(last):
                        raise ContextExceeded(f"LLM server {self.base_url}: {last}")
                    raise RequestRejected(f"LLM server {self.base_url} rejected the request ({status}): {last}", status)
            if attempt < self.max_retries:
                await asyncio.sleep(self._delay(attempt, retry_after))
        raise ServerUnavailable(
            f"LLM server {self.base_url} unavailable after {self.max_retries + 1} attempts "
            f"(last: {status or 'no response'} {last})".strip(), status)

    def _delay(self, attempt: int, retry_after: float | None) -> float:
        """Exponential backoff with equal jitter (half fixed, half random); a server's Retry-After wins, capped."""
        if retry_after is not None:
            return min(retry_after, self.backoff_cap_s)
        d = min(self.backoff_cap_s, self.backoff_s * (2 ** attempt))
        return d / 2 + random.uniform(0, d / 2)

    def _result(self, data: dict, attempts: int, latency_ms: float) -> ChatResult:
        try:
            choice = data["choices"][0]
            text = (choice.get("message") or {}).get("content") or ""
        except (KeyError, IndexError, TypeError, AttributeError):
            raise PolicyError(f"LLM server {self.base_url}: reply has no choices[0].message: {str(data)[:200]}") from None
        usage = data.get("usage") or {}
        return ChatResult(
            text=text,
            prompt_tokens=int(usage.get("prompt_tokens") or 0),
            completion_tokens=int(usage.get("completion_tokens") or 0),
            latency_ms=latency_ms, model=str(data.get("model") or self.model),
            finish_reason=choice.get("finish_reason"), attempts=attempts,
        )

    async def health(self, timeout_s: float = 2.0) -> bool:
        """True when the server lists its models (every OpenAI-compatible server has /v1/models)."""
        http, _ = self._ensure()
        try:
            async with http.get(self.base_url + "/models", timeout=aiohttp.ClientTimeout(total=timeout_s)) as resp:
                return resp.status == 200
        except (TimeoutError, aiohttp.ClientError):
            return False

    async def aclose(self) -> None:
        if self._http is not None:
            await self._http.close()
            self._http = None

    async def __aenter__(self) -> ChatClient:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()


def _detail(raw: bytes) -> str:
    """The server's error message, from the usual JSON shapes or the raw text."""
    try:
        data = json.loads(raw)
    except ValueError:
        return raw[:300].decode(errors="replace")
    if isinstance(data, dict):
        err = data.get("error", data.get("detail", data.get("message")))
        if isinstance(err, dict):
            err = err.get("message", err)
        if err is not None:
            return str(err)[:300]
    return str(data)[:300]


def _retry_after(headers) -> float | None:
    value = headers.get("Retry-After")
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None
