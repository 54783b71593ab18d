"""Benchmark: ``POST /api/v1/stability`` requests per second against a trivial endpoint.

Target (issue 2): the stability check answers at least 0.5 of the request rate of
``GET /api/health`` on the same server, in the same run (a ratio, so that the noise of the
machine cancels). One uvicorn worker on loopback, one keep-alive client, sequential requests;
the two endpoints are measured in alternating rounds.

Run: ``.venv/bin/python bench/bench_api.py``
"""

from __future__ import annotations

import os
import platform
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx

REPO = Path(__file__).resolve().parents[1]
BODY = {"inertia_kg_m2": [[1.0e8, 0.0, 2.0e6], [0.0, 1.2e8, 0.0], [2.0e6, 0.0, 0.5e8]],
        "orbit": {"altitude_km": 1000.0},
        "initial_attitude": {"angles_deg": [1.0, 5.0, 0.0], "rates_deg_s": [0.0, 0.01, 0.0]}}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def rate(client: httpx.Client, send: object, seconds: float) -> float:
    n = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        r = send(client)  # type: ignore[operator]
        assert r.status_code == 200, r.text
        n += 1
    return n / (time.perf_counter() - t0)


def main() -> None:
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "orbitwright.api:app", "--host", "127.0.0.1",
         "--port", str(port), "--log-level", "warning", "--no-access-log"],
        cwd=REPO, env=dict(os.environ), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        with httpx.Client(base_url=url, timeout=10) as c:
            for _ in range(100):
                try:
                    c.get("/api/health")
                    break
                except httpx.HTTPError:
                    time.sleep(0.1)

            def trivial(cl: httpx.Client) -> httpx.Response:
                return cl.get("/api/health")

            def check(cl: httpx.Client) -> httpx.Response:
                return cl.post("/api/v1/stability", json=BODY)

            rate(c, trivial, 1.0)
            rate(c, check, 1.0)  # warm-up
            base, stab = [], []
            for _ in range(5):
                base.append(rate(c, trivial, 2.0))
                stab.append(rate(c, check, 2.0))
        b, s = sorted(base)[2], sorted(stab)[2]
        print(f"machine: {platform.machine()} python {platform.python_version()}, "
              f"{os.cpu_count()} cores")
        print(f"GET  /api/health        {b:8.0f} req/s (median of 5 rounds)")
        print(f"POST /api/v1/stability  {s:8.0f} req/s (median of 5 rounds)")
        print(f"ratio stability / trivial: {s / b:.2f}   target >= 0.5")
    finally:
        proc.terminate()
        proc.wait(timeout=10)


if __name__ == "__main__":
    main()
