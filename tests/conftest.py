"""Fixtures: one per real thing (the app in-process, a live server on a free port)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from orbitwright.api import create_app

from tests.utils.server import uvicorn_server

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


@pytest.fixture(scope="session")
def live_server() -> Iterator[str]:
    """A real uvicorn server on a free loopback port; yields its base URL."""
    with uvicorn_server() as url:
        yield url
