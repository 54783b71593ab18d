"""The API on PostgreSQL (DATABASE_URL): the same routes and the same answers as on SQLite."""

from __future__ import annotations

from pathlib import Path

from fastapi.testclient import TestClient
from orbitwright.api import create_app
from orbitwright.core.config import Settings

from tests.utils.plans import demo


def test_plans_api_on_postgresql(postgres_url: str, tmp_path: Path) -> None:
    url = postgres_url.replace("postgresql+psycopg://", "postgresql://")  # as users write it
    app = create_app(Settings(data_dir=tmp_path, database_url=url))
    c = TestClient(app, raise_server_exceptions=False)
    try:
        h = c.get("/api/health").json()["database"]
        assert (h["status"], h["backend"], h["schema_revision"]) == ("ok", "postgresql", "0001")
        r = c.post("/api/v1/plans", json={"plan": demo()})
        assert r.status_code == 201
        pid = r.json()["id"]
        assert c.put(f"/api/v1/plans/{pid}", json={"plan": demo(), "version": 1}).status_code \
            == 200
        stale = c.put(f"/api/v1/plans/{pid}", json={"plan": demo(), "version": 1})
        assert stale.status_code == 409 and stale.json()["detail"]["current_version"] == 2
        assert c.get(f"/api/v1/plans/{pid}").json()["plan"] == r.json()["plan"]
        assert c.get(f"/api/v1/plans/{pid}/revisions").json()["count"] == 2
        assert not list(tmp_path.iterdir()), "no SQLite file beside a PostgreSQL store"
    finally:
        app.state.store.close()
