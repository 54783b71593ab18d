"""The service as a whole: health, OpenAPI docs, error hygiene, a real server on a port."""

from __future__ import annotations

import httpx
from fastapi.testclient import TestClient


def test_health(client: TestClient) -> None:
    r = client.get("/api/health")
    assert r.status_code == 200
    assert r.json()["status"] == "ok"


def test_openapi_docs_list_every_v1_route(client: TestClient) -> None:
    assert client.get("/docs").status_code == 200
    paths = client.get("/openapi.json").json()["paths"]
    for p in ("/api/v1/stability", "/api/v1/stability-map", "/api/v1/mass-properties",
              "/api/v1/analyze", "/api/v1/presets", "/api/v1/presets/{name}"):
        assert p in paths, p


def test_malformed_json_is_a_422_not_a_500(client: TestClient) -> None:
    r = client.post("/api/v1/stability", content=b"{not json",
                    headers={"content-type": "application/json"})
    assert r.status_code == 422
    assert "Traceback" not in r.text


def test_unknown_route_is_404(client: TestClient) -> None:
    assert client.get("/api/v1/nothing").status_code == 404


def test_live_server_answers_a_stability_check(live_server: str) -> None:
    r = httpx.post(f"{live_server}/api/v1/stability",
                   json={"inertia_kg_m2": [1.0e8, 1.2e8, 0.5e8], "orbit": {"altitude_km": 1000}})
    assert r.status_code == 200
    assert r.json()["region"] == "lagrange"
