"""Errors of the browser environment.

    WebEnvError                 base of everything webenv raises
    ├── BrowserCrashed          the renderer of a session or the whole browser died;
    │                           the episode cannot go on, the caller retries it
    │                           (after `Browser.restart()` when `browser.alive` is False)
    ├── UrlRefused              a session's start URL is refused by its UrlPolicy
    │                           (the caller records the task as blocked)
    └── ActionError             an agent's mistake (unknown id, element not editable,
                                refused URL, ...). Never escapes `Session.step`:
                                it comes back as `Observation.action_error`.

Page-level trouble that is not the agent's fault and not fatal (a page that
hangs past the observe deadline) is reported as `Observation.error`, never raised.
"""

from __future__ import annotations


class WebEnvError(Exception):
    """Base of the webenv error tree."""


class BrowserCrashed(WebEnvError):
    """The page's renderer or the browser process is gone; retry the episode."""


class UrlRefused(WebEnvError):
    """A URL the session's policy refuses (message: the URL and the reason)."""


class ActionError(WebEnvError):
    """An action the agent asked for cannot be done; reported on the next observation."""
