"""Progress without a terminal: plain lines, at most one per interval, and a final line."""

from __future__ import annotations

import io

from rollwright.progress import Progress


def test_lines_mode_prints_rate_csr_and_errors():
    buf = io.StringIO()
    with Progress(total=10, mode="auto", every_s=3600, stream=buf) as p:
        p.update(done=1, inflight=2, steps=5, csr=0.5, errors=0)
        p.update(done=2, inflight=2, steps=9, csr=0.25, errors=1)
    lines = buf.getvalue().splitlines()
    assert p.mode == "lines" and len(lines) == 2  # the first update, then the closing line
    assert "episodes 2/10" in lines[-1] and "CSR 0.25" in lines[-1] and "errors 1" in lines[-1]
    assert "steps 9" in lines[-1]
