"""TEST DOUBLE for a capable LLM: a real OpenAI-compatible HTTP server on 127.0.0.1
that answers from a script instead of a model.

Why a double: a model that writes useful agent or judge replies cannot run on
this CPU-only machine. Everything up to the reply (HTTP, the client, retries,
parsing) is real; only the text of the answer is scripted. Tests that need a
real model use `transformers serve` on a tiny random model instead.

    with ScriptedLLM(lambda req: "reasoning ... ```click [3]```") as llm:
        client = ChatClient(llm.url, model="scripted")
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Callable
from typing import Any

import uvicorn
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse
from starlette.routing import Route

Reply = str | Callable[[dict[str, Any]], "str | tuple[int, Any]"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ScriptedLLM:
    """`reply` is a fixed text, a list consumed in order, or a function of the request body.
    A function may return (status, body) to answer with an HTTP error."""

    def __init__(self, reply: Reply | list[str], model: str = "scripted"):
        self.reply, self.model, self.requests = reply, model, []
        self._queue = list(reply) if isinstance(reply, list) else None
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/v1"
        app = Starlette(routes=[
            Route("/v1/chat/completions", self._chat, methods=["POST"]),
            Route("/v1/models", self._models),
            Route("/health", lambda r: JSONResponse({"ok": True})),
        ])
        self._server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="error"))
        self._thread = threading.Thread(target=self._server.run, daemon=True)

    async def _models(self, request: Request) -> JSONResponse:
        return JSONResponse({"object": "list", "data": [{"id": self.model, "object": "model"}]})

    async def _chat(self, request: Request) -> JSONResponse:
        body = await request.json()
        self.requests.append(body)
        if self._queue is not None:
            out: Any = self._queue.pop(0) if self._queue else "```stop []```"
        elif callable(self.reply):
            out = self.reply(body)
        else:
            out = self.reply
        if isinstance(out, tuple):
            status, payload = out
            return JSONResponse(payload, status_code=status)
        prompt_tokens = sum(len(json.dumps(m.get("content", "")).split()) for m in body.get("messages", []))
        return JSONResponse({
            "id": f"cmpl-{len(self.requests)}", "object": "chat.completion", "created": int(time.time()),
            "model": body.get("model", self.model),
            "choices": [{"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": out}}],
            "usage": {"prompt_tokens": prompt_tokens, "completion_tokens": len(out.split()),
                      "total_tokens": prompt_tokens + len(out.split())},
        })

    def __enter__(self) -> ScriptedLLM:
        self._thread.start()
        deadline = time.time() + 10
        while not self._server.started:
            if time.time() > deadline:
                raise RuntimeError("scripted LLM server did not start")
            time.sleep(0.02)
        return self

    def __exit__(self, *exc: object) -> None:
        self._server.should_exit = True
        self._thread.join(timeout=5)
