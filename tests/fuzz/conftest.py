"""A tally of the calls the fuzz tests made, printed at the end of the run."""

from __future__ import annotations

import time
from collections import Counter
from typing import Any

CALLS: Counter[str] = Counter()
"""Calls made per operation ("POST /api/v1/plans" …) and per status class ("status 4xx")."""
SPAN: list[float] = []
"""Time of the first and of the latest call."""


def count(operation: str, status: int) -> None:
    """Record one call of the schema fuzz test."""
    now = time.perf_counter()
    if not SPAN:
        SPAN.extend([now, now])
    SPAN[1] = now
    CALLS[operation] += 1
    CALLS[f"status {status // 100}xx"] += 1


def pytest_terminal_summary(terminalreporter: Any) -> None:
    if not CALLS:
        return
    ops = {k: v for k, v in CALLS.items() if not k.startswith("status ")}
    statuses = {k: v for k, v in CALLS.items() if k.startswith("status ")}
    terminalreporter.write_line(
        f"fuzz: {sum(ops.values())} generated requests over {len(ops)} operations in "
        f"{SPAN[1] - SPAN[0]:.0f} s; " + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())))
