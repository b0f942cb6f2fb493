"""Which Chromium a browser launches: the headless shell for headless browsers when one is there, else
$ROLLWRIGHT_CHROMIUM; a path set in either variable that is not an executable is an error, not a fallback."""

from __future__ import annotations

import os
import stat

import pytest

from webenv import find_chromium


def _exe(path) -> str:
    path.write_text("#!/bin/sh\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def test_headless_takes_the_shell_and_a_window_takes_chromium(tmp_path, monkeypatch):
    shell, full = _exe(tmp_path / "shell"), _exe(tmp_path / "chromium")
    monkeypatch.setenv("ROLLWRIGHT_HEADLESS_SHELL", shell)
    monkeypatch.setenv("ROLLWRIGHT_CHROMIUM", full)
    assert find_chromium(headless=True) == shell
    assert find_chromium() == full  # headed: the shell has no window to show
    monkeypatch.setenv("ROLLWRIGHT_HEADLESS_SHELL", "")  # turned off: the one Chromium for both
    assert find_chromium(headless=True) == full


def test_a_shell_path_that_is_no_executable_is_refused(tmp_path, monkeypatch):
    monkeypatch.setenv("ROLLWRIGHT_HEADLESS_SHELL", str(tmp_path / "no-such-shell"))
    with pytest.raises(FileNotFoundError, match="ROLLWRIGHT_HEADLESS_SHELL"):
        find_chromium(headless=True)


def test_without_the_variable_the_debian_shell_is_taken_when_installed(monkeypatch):
    from webenv.browser import HEADLESS_SHELL

    monkeypatch.delenv("ROLLWRIGHT_HEADLESS_SHELL", raising=False)
    got = find_chromium(headless=True)
    assert (got == HEADLESS_SHELL) == os.access(HEADLESS_SHELL, os.X_OK)
