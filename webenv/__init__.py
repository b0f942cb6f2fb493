"""The browser environment: one Chromium per process, one fresh context per episode, the accessibility-tree observation, the action grammar and its execution, and URL safety."""

from webenv.actions import (
    Action,
    ActionParseError,
    Click,
    CloseTab,
    GoBack,
    GoForward,
    Goto,
    Hover,
    NewTab,
    Stop,
    TabFocus,
    Type,
    parse_action,
)

__all__ = [
    "Action",
    "ActionParseError",
    "Click",
    "CloseTab",
    "GoBack",
    "GoForward",
    "Goto",
    "Hover",
    "NewTab",
    "Stop",
    "TabFocus",
    "Type",
    "parse_action",
]
