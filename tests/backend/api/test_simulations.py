"""POST /api/v1/simulate and the job API /api/v1/simulations."""

from __future__ import annotations

import csv
import io
import json
import os
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np
from fastapi.testclient import TestClient

from tests.utils.plans import RIGID, demo
from tests.utils.server import free_block, uvicorn_server

PERIOD_S = 6307.119406698447


def _wait(client: TestClient, job_id: str, timeout_s: float = 120) -> dict[str, Any]:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        body: dict[str, Any] = client.get(f"/api/v1/simulations/{job_id}").json()
        if body["status"] in ("done", "failed", "cancelled"):
            return body
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} did not finish")


def test_synchronous_result_has_equal_length_named_columns(client: TestClient) -> None:
    r = client.post("/api/v1/simulate",
                    json={"plan": demo(), "options": {"t_end_s": 3000.0, "sample_s": 100.0}})
    assert r.status_code == 200, r.text
    doc = r.json()
    cols = doc["result"]
    n = len(cols["t_s"])
    assert n == 31 and cols["t_s"][-1] == 3000.0
    for name in ("roll_deg", "pitch_deg", "yaw_deg", "rate_x_deg_s", "rate_y_deg_s",
                 "rate_z_deg_s", "inertia_kg_m2", "principal_axis_offset_deg",
                 "relative_momentum_kg_m2_s", "torque_gravity_gradient_n_m",
                 "total_momentum_body_kg_m2_s", "jacobi_kg_m2_s2", "base_offset_m"):
        assert len(cols[name]) == n, name
    assert doc["model"] == "kinematic" and doc["integrator"]["method"] == "DOP853"


def test_default_end_is_the_plan_end_plus_two_orbits(client: TestClient) -> None:
    doc = client.post("/api/v1/simulate", json={"plan": demo()}).json()
    assert abs(doc["t_end_s"] - (1150.0 + 2 * PERIOD_S)) < 1e-6


def test_torque_free_rigid_body_conserves_angular_momentum(client: TestClient) -> None:
    r = client.post("/api/v1/simulate", json={
        "plan": RIGID, "options": {"model": "rigid", "torques": [], "t_end_s": 3 * PERIOD_S,
                                   "sample_s": 200.0}})
    cols = r.json()["result"]
    h = np.array(cols["total_momentum_magnitude_kg_m2_s"])
    assert np.max(np.abs(h / h[0] - 1.0)) < 1e-8
    assert "torque_gravity_gradient_n_m" not in cols


def test_gravity_gradient_rigid_body_conserves_the_jacobi_integral(client: TestClient) -> None:
    r = client.post("/api/v1/simulate", json={
        "plan": RIGID, "options": {"model": "rigid", "t_end_s": 5 * PERIOD_S,
                                   "sample_s": 300.0}})
    j = np.array(r.json()["result"]["jacobi_kg_m2_s2"], dtype=float)
    assert np.all(np.isfinite(j))
    assert np.max(np.abs(j / j[0] - 1.0)) < 1e-8


def test_csv_has_a_header_and_one_row_per_sample(client: TestClient) -> None:
    r = client.post("/api/v1/simulate?format=csv",
                    json={"plan": demo(), "options": {"t_end_s": 1000.0, "sample_s": 100.0}})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    rows = list(csv.reader(io.StringIO(r.text)))
    assert rows[0][:4] == ["t_s", "t_orbits", "step_index", "roll_deg"]
    assert "inertia_kg_m2_xz" in rows[0]
    assert len(rows) == 1 + 11


def test_past_the_synchronous_budget_points_to_the_job_api(client: TestClient) -> None:
    r = client.post("/api/v1/simulate",
                    json={"plan": demo(), "options": {"t_end_s": 30 * PERIOD_S}})
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"] == ["body", "options", "t_end_s"]
    assert "/api/v1/simulations" in d["msg"]


def test_bad_options_are_named(client: TestClient) -> None:
    cases = [({"torques": ["warp_drive"]}, "torques"), ({"model": "dynamic"}, "model"),
             ({"sample_s": 0.0}, "sample_s"), ({"t_end_s": 1e9}, "t_end_s"),
             ({"t_end_s": 1000.0, "sample_s": 1e-3}, "sample_s")]
    for options, field in cases:
        r = client.post("/api/v1/simulate", json={"plan": demo(), "options": options})
        assert r.status_code == 422, options
        assert r.json()["detail"][0]["loc"][:3] == ["body", "options", field], r.json()
    # a torque of the environment without an environment in the plan: named at the plan's field
    r = client.post("/api/v1/simulate", json={"plan": demo(),
                                              "options": {"torques": ["solar_pressure"]}})
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["body", "plan", "environment"], r.json()


def test_a_perturbation_is_stated_in_the_result_and_bounded_at_its_field(
        client: TestClient) -> None:
    plain = client.post("/api/v1/simulate", json={
        "plan": RIGID, "options": {"model": "rigid", "t_end_s": 600.0}}).json()
    assert plain["perturbation"] is None
    assert plain["initial_angles_deg"] == RIGID["initial_attitude"]["angles_deg"]
    r = client.post("/api/v1/simulate", json={"plan": RIGID, "options": {
        "model": "rigid", "t_end_s": 600.0, "perturbation": {"angle_deg": 0.5, "seed": 4}}})
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["perturbation"] == {"angle_deg": 0.5, "rate_deg_s": 1e-5, "seed": 4}
    offset = np.subtract(doc["initial_angles_deg"], RIGID["initial_attitude"]["angles_deg"])
    assert abs(float(np.linalg.norm(offset)) - 0.5) < 1e-9
    assert abs(doc["result"]["roll_deg"][0] - doc["initial_angles_deg"][0]) < 1e-9
    for bad in ({"angle_deg": 45.0}, {"seed": -1}, {"rate_deg_s": "fast"}):
        r = client.post("/api/v1/simulate", json={"plan": RIGID, "options": {
            "model": "rigid", "perturbation": bad}})
        assert r.status_code == 422, bad
        assert r.json()["detail"][0]["loc"][:4] == ["body", "options", "perturbation",
                                                    next(iter(bad))], r.json()


def test_job_runs_to_done_with_progress_and_csv(client: TestClient) -> None:
    r = client.post("/api/v1/simulations",
                    json={"plan": demo(), "options": {"t_end_s": 4 * PERIOD_S}})
    assert r.status_code == 202
    assert r.headers["location"] == f"/api/v1/simulations/{r.json()['id']}"
    body = _wait(client, r.json()["id"])
    assert body["status"] == "done" and body["progress"] == 1.0
    assert len(body["result"]["result"]["pitch_deg"]) > 100
    csv_r = client.get(f"/api/v1/simulations/{body['id']}/result.csv")
    assert csv_r.status_code == 200 and csv_r.text.startswith("t_s,")


def test_job_can_be_cancelled(client: TestClient) -> None:
    r = client.post("/api/v1/simulations",
                    json={"plan": demo(), "options": {"t_end_s": 400 * PERIOD_S,
                                                      "sample_s": 600.0}})
    job = r.json()["id"]
    assert client.delete(f"/api/v1/simulations/{job}").status_code == 200
    assert _wait(client, job)["status"] == "cancelled"
    assert client.get("/api/v1/simulations/not-a-job").status_code == 404
    assert client.delete("/api/v1/simulations/not-a-job").status_code == 404


def test_a_full_queue_is_a_429_for_that_client_only(client: TestClient) -> None:
    long = {"plan": demo(), "options": {"t_end_s": 400 * PERIOD_S, "sample_s": 600.0}}
    ids = []
    other = TestClient(client.app, client=("192.0.2.7", 40000))  # the same app, another peer
    try:
        for _ in range(40):
            r = client.post("/api/v1/simulations", json=long)
            if r.status_code == 429:
                assert "limit is 8 a client" in r.json()["detail"]
                assert int(r.headers["retry-after"]) > 0
                break
            assert r.status_code == 202
            ids.append(r.json()["id"])
        else:
            raise AssertionError("the queue never filled")
        assert len(ids) == 8
        r = other.post("/api/v1/simulations", json=long)
        assert r.status_code == 202, r.text
        ids.append(r.json()["id"])
    finally:
        for i in ids:
            client.delete(f"/api/v1/simulations/{i}")
    for i in ids:
        assert _wait(client, i)["status"] == "cancelled"


def test_the_result_is_a_file_in_the_data_directory(client: TestClient, data_dir: Path
                                                    ) -> None:
    r = client.post("/api/v1/simulations",
                    json={"plan": demo(), "options": {"t_end_s": PERIOD_S, "sample_s": 300.0}})
    job = r.json()["id"]
    body = _wait(client, job)
    assert body["status"] == "done"
    files = list((data_dir / "results").glob(f"*/{job}.json"))
    assert len(files) == 1
    assert json.loads(files[0].read_bytes()) == body["result"]


def test_progress_comes_from_the_worker_while_it_runs(client: TestClient) -> None:
    r = client.post("/api/v1/simulations",
                    json={"plan": demo(), "options": {"t_end_s": 60 * PERIOD_S,
                                                      "sample_s": 600.0}})
    job = r.json()["id"]
    seen: set[float] = set()
    deadline = time.monotonic() + 300
    while True:
        b = client.get(f"/api/v1/simulations/{job}").json()
        if b["status"] == "done":
            break
        if b["status"] == "running":
            seen.add(b["progress"])
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert any(0.0 < p < 1.0 for p in seen), seen


def test_stability_checks_answer_while_two_long_simulations_run(live_server: str) -> None:
    long = {"plan": demo(), "options": {"t_end_s": 400 * PERIOD_S, "sample_s": 600.0}}
    with httpx.Client(base_url=live_server, timeout=120) as c:
        ids = [c.post("/api/v1/simulations", json=long).json()["id"] for _ in range(2)]
        deadline = time.monotonic() + 600  # a busy machine, a busy cluster
        while any(c.get(f"/api/v1/simulations/{i}").json()["status"] != "running"
                  for i in ids):
            assert time.monotonic() < deadline, "the simulations did not start"
            time.sleep(0.1)
        for _ in range(50):
            r = c.post("/api/v1/stability", json={"inertia_kg_m2": [1.0e8, 1.2e8, 0.5e8],
                                                  "orbit": {"altitude_km": 1000}})
            assert r.status_code == 200
        states = [c.get(f"/api/v1/simulations/{i}").json()["status"] for i in ids]
        assert states == ["running", "running"]
        for i in ids:
            c.delete(f"/api/v1/simulations/{i}")


def test_simulation_carries_the_attitude_excursion_verdict(client: TestClient) -> None:
    plan = dict(RIGID, initial_attitude={"angles_deg": [0.0, 20.0, 0.0],
                                         "rates_deg_s": [0.0, 0.0, 0.0]})
    doc = client.post("/api/v1/simulate", json={
        "plan": plan, "options": {"model": "rigid", "t_end_s": PERIOD_S, "sample_s": 60.0}}
    ).json()
    v = doc["verdicts"][0]
    assert v["criterion"] == "attitude_excursion" and v["status"] == "pass"
    # a pitch libration from 20° at rest: the excursion is the 20° amplitude (energy conserved)
    assert abs(v["value"] - 20.0) < 0.05


def test_an_absurd_initial_rate_is_a_422_at_the_field(client: TestClient) -> None:
    doc = {**RIGID, "initial_attitude": {"rates_deg_s": [0.0, 1.0e7, 0.0]}}
    r = client.post("/api/v1/simulate", json={"plan": doc, "options": {"model": "rigid"}})
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"] == ["body", "plan", "initial_attitude", "rates_deg_s"]
    assert "integration steps" in d["msg"]


def test_the_service_alone_starts_its_own_cluster_and_stops_it(data_dir: Path) -> None:
    import psutil

    env = {k: v for k, v in os.environ.items() if k != "ORBITWRIGHT_DASK_SCHEDULER"}
    env.update(ORBITWRIGHT_WORKERS="1", ORBITWRIGHT_VISER_PORT=str(free_block(8)))
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    with uvicorn_server(env, quiet=True) as url:
        w = httpx.get(f"{url}/api/health", timeout=120).json()["workers"]
        assert w["embedded"] is True and w["configured"] == w["alive"] == 1
        assert w["scheduler"].startswith("tcp://127.0.0.1:")
        r = httpx.post(f"{url}/api/v1/simulate", timeout=120, json={
            "plan": demo(), "options": {"t_end_s": 1000.0, "sample_s": 100.0}})
        assert r.status_code == 200 and len(r.json()["result"]["t_s"]) == 11
        spawned = {p.pid for p in psutil.Process().children(recursive=True)} - before
        assert len(spawned) >= 3  # the server, the cluster's nanny and its worker
    left = [p for p in psutil.Process().children(recursive=True)
            if p.pid in spawned and p.status() != psutil.STATUS_ZOMBIE]
    assert not left, "a process of the service's cluster outlived it"


def test_simulate_and_the_job_take_the_plans_control_and_options_control_wins(
        client: TestClient) -> None:
    """Without options.control /simulate and the job route run plan.environment.control (the
    same result as passing it as options.control); options.control, when given, wins."""
    doc = demo()
    doc["environment"] = {"epoch_utc": "2026-03-20T00:00:00Z", "atmosphere": {"model": "none"}}
    plan_control = {"law": "cross_product", "kp_n_m_rad": 1e3, "kd_n_m_s_rad": 1e6,
                    "dipole_limit_A_m2": 1e5, "window_deg": 45.0}
    other = {"law": "paper_pitch", "kp_n_m_rad": 10.0, "kd_n_m_s_rad": 1e4,
             "dipole_limit_A_m2": 100.0, "window_deg": 30.0}
    options = {"t_end_s": 3000.0, "sample_s": 100.0}
    with_plan = dict(doc, environment=dict(doc["environment"], control=plan_control))
    implicit = client.post("/api/v1/simulate", json={"plan": with_plan, "options": options})
    explicit = client.post("/api/v1/simulate", json={"plan": doc, "options": dict(
        options, control=plan_control)})
    assert implicit.status_code == explicit.status_code == 200, implicit.text
    a, b = implicit.json(), explicit.json()
    assert a["control"] == b["control"] == plan_control
    assert a["result"]["control_dipole_a_m2"] == b["result"]["control_dipole_a_m2"]
    assert a["result"]["pitch_deg"] == b["result"]["pitch_deg"]
    wins = client.post("/api/v1/simulate", json={"plan": with_plan, "options": dict(
        options, control=other)})
    assert wins.status_code == 200 and wins.json()["control"] == other
    job = client.post("/api/v1/simulations", json={"plan": with_plan, "options": options})
    assert job.status_code == 202, job.text
    done = _wait(client, job.json()["id"])
    assert done["status"] == "done", done
    result = client.get(f"/api/v1/simulations/{job.json()['id']}/result.csv")
    assert result.status_code == 200
    head = result.text.splitlines()[0].split(",")
    assert "control_dipole_a_m2_x" in head and "torque_control_n_m_x" in head
