"""Fixtures: one per real thing (the app in-process, a live server on a free port)."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from fastapi.testclient import TestClient
from orbitwright.api import create_app

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session", autouse=True)
def data_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A throwaway data directory for the whole session (the plan store of `make run` is
    ./data and must never see test plans)."""
    path = tmp_path_factory.mktemp("data")
    old = os.environ.get("ORBITWRIGHT_DATA_DIR")
    os.environ["ORBITWRIGHT_DATA_DIR"] = str(path)
    yield path
    if old is None:
        del os.environ["ORBITWRIGHT_DATA_DIR"]
    else:
        os.environ["ORBITWRIGHT_DATA_DIR"] = old


@pytest.fixture(scope="session")
def client() -> Iterator[TestClient]:
    """The real application, called in-process through httpx."""
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="session")
def live_server() -> Iterator[str]:
    """A real uvicorn server on a free loopback port; yields its base URL."""
    port = free_port()
    env = dict(os.environ)
    proc = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "orbitwright.api:app", "--host", "127.0.0.1",
         "--port", str(port), "--log-level", "warning"],
        env=env, cwd=REPO,
    )
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 30
    while True:
        try:
            if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                break
        except httpx.HTTPError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            raise RuntimeError("the server did not start")
        time.sleep(0.1)
    yield url
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
