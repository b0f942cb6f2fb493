"""Progress of a long run: a live bar on a terminal, plain periodic lines otherwise.

Why both: a person at a terminal wants one updating line (episodes done and in
flight, steps/s, mean CSR so far, errors); a log file or a Ray job's output
wants a line every few seconds that reads well after the fact.

    with Progress(total=120, mode="auto") as p:
        p.update(done=3, inflight=4, steps=51, csr=0.62, errors=0)
"""

from __future__ import annotations

import sys
import time
from typing import Any, Literal, TextIO

Mode = Literal["auto", "bar", "lines", "off"]


class Progress:
    def __init__(self, total: int, mode: Mode = "auto", label: str = "episodes", every_s: float = 10.0,
                 stream: TextIO | None = None):
        self.total, self.label, self.every_s = total, label, every_s
        self.stream = stream or sys.stderr
        if mode == "auto":
            mode = "bar" if self.stream.isatty() else "lines"
        self.mode = mode
        self.t0 = time.monotonic()
        # None, not 0.0: time.monotonic() counts from boot, so on a machine up for less than
        # `every_s` a zero start would hold back the first line.
        self.last_line: float | None = None
        self.state: dict[str, Any] = dict(done=0, inflight=0, steps=0, csr=None, errors=0, committed=0)
        self._live: Any = None
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> Progress:
        if self.mode == "bar":
            from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn
            from rich.progress import Progress as RichProgress

            self._bar = RichProgress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                                     TextColumn("{task.fields[info]}"), TimeElapsedColumn(),
                                     transient=False, refresh_per_second=4)
            self._bar.__enter__()
            self._task = self._bar.add_task(self.label, total=self.total, info="")
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._bar is not None:
            self._render()
            self._bar.__exit__(*exc)
            self._bar = None
        elif self.mode == "lines":
            self._line(force=True)

    def rate(self) -> float:
        dt = time.monotonic() - self.t0
        return self.state["steps"] / dt if dt > 0 else 0.0

    def info(self) -> str:
        s = self.state
        csr = "-" if s["csr"] is None else f"{s['csr']:.2f}"
        return (f"in flight {s['inflight']}  steps {s['steps']} ({self.rate():.1f}/s)  CSR {csr}  "
                f"errors {s['errors']}  committed {s['committed']}")

    def update(self, **values: Any) -> None:
        self.state.update(values)
        if self._bar is not None:
            self._render()
        elif self.mode == "lines":
            self._line()

    def _render(self) -> None:
        self._bar.update(self._task, completed=self.state["done"], info=self.info())

    def _line(self, force: bool = False) -> None:
        now = time.monotonic()
        if not force and self.last_line is not None and now - self.last_line < self.every_s:
            return
        self.last_line = now
        print(f"[{now - self.t0:7.1f}s] {self.label} {self.state['done']}/{self.total}  {self.info()}",
              file=self.stream, flush=True)
