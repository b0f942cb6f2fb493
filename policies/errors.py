"""What can go wrong between an agent and its LLM, as one small tree.

    PolicyError                 anything the policies package raises on purpose
    ├── ParseError              a reply holds no action of the grammar (recorded on the step, never fatal)
    ├── ContextExceeded         the server says prompt + answer exceed the model's context (HTTP 400)
    ├── RequestRejected(status) any other 4xx: a bad request is not retried, resending it cannot help
    ├── ServerUnavailable(status)  429 / 5xx / connection errors / timeouts, still failing after the retries
    └── SpecError               a teacher/server spec string or launch request that cannot be used

`status` is the last HTTP status seen, or None when no response came back
(connection refused, reset, timeout). The episode loop catches PolicyError
and records it on the trajectory; nothing here is swallowed silently.
"""

from __future__ import annotations


class PolicyError(Exception):
    """Base of every error this package raises on purpose."""


class ParseError(PolicyError):
    """The reply has no usable action; the message says what was missing."""


class ContextExceeded(PolicyError):
    """The prompt (plus max_tokens) is longer than the server's model accepts."""


class RequestRejected(PolicyError):
    """A 4xx other than 429: the request itself is wrong (model name, fields)."""

    def __init__(self, message: str, status: int):
        super().__init__(message)
        self.status = status


class ServerUnavailable(PolicyError):
    """The server did not answer usefully after all retries."""

    def __init__(self, message: str, status: int | None = None):
        super().__init__(message)
        self.status = status


class SpecError(PolicyError, ValueError):
    """A server or teacher spec that cannot be parsed or launched."""
