"""POST /api/v1/sweeps: grid and Monte Carlo sweeps on the Dask cluster."""

from __future__ import annotations

import csv
import io
import os
import signal
import time
from typing import Any

import numpy as np
from distributed import Client, Future, LocalCluster
from fastapi.testclient import TestClient
from orbitwright.physics import stability
from orbitwright.plan.schema import Plan

from tests.utils.plans import demo

PERIOD_S = 6307.119406698447
SHORT = {"t_end_s": 1500.0, "sample_s": 50.0}


def _wait(client: TestClient, sweep_id: str, timeout_s: float = 300) -> dict[str, Any]:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        body: dict[str, Any] = client.get(f"/api/v1/sweeps/{sweep_id}").json()
        if body["status"] != "running":
            return body
        time.sleep(0.1)
    raise AssertionError(f"sweep {sweep_id} did not finish")


def _table(client: TestClient, sweep_id: str) -> dict[str, Any]:
    r = client.get(f"/api/v1/sweeps/{sweep_id}/table")
    assert r.status_code == 200, r.text
    body: dict[str, Any] = r.json()
    return body


def _speed_sweep(client: TestClient, values: list[float]) -> str:
    r = client.post("/api/v1/sweeps", json={
        "plan": demo(), "options": SHORT, "mode": "grid",
        "parameters": [{"path": "steps.0.actions.0.speed_m_s", "values": values}]})
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"/api/v1/sweeps/{r.json()['id']}"
    sweep_id: str = r.json()["id"]
    return sweep_id


def test_grid_rows_equal_single_simulate_runs_bit_for_bit(client: TestClient) -> None:
    speeds = [0.05, 0.2]
    sid = _speed_sweep(client, speeds)
    assert _wait(client, sid)["status"] == "done"
    table = _table(client, sid)
    assert [r["index"] for r in table["rows"]] == [0, 1]
    for speed, row in zip(speeds, table["rows"], strict=True):
        plan = demo()
        plan["steps"][0]["actions"][0]["speed_m_s"] = speed
        doc = client.post("/api/v1/simulate", json={"plan": plan, "options": SHORT}).json()
        cols = doc["result"]
        dev = np.array(cols["axis_deviation_deg"])
        t = np.array(cols["t_s"])
        assert row["status"] == "done" and row["parameters"] == {
            "steps.0.actions.0.speed_m_s": speed}
        assert row["peak_excursion_deg"] == float(dev.max())
        assert row["time_of_peak_s"] == float(t[int(np.argmax(dev))])
        assert row["final_libration_amplitude_deg"] == float(dev[t >= t[-1] - PERIOD_S].max())
        assert row["tumbled"] is bool(dev.max() >= 90.0)
        margin = stability.assess(np.array(cols["inertia_kg_m2"]), 2 * np.pi / PERIOD_S).margin
        assert row["worst_margin"] == float(margin.min())
    curve = table["aggregate"]["curve"]
    assert curve["x"] == speeds
    assert curve["peak_excursion_deg"] == [r["peak_excursion_deg"] for r in table["rows"]]


def test_linspace_grid_and_csv(client: TestClient) -> None:
    r = client.post("/api/v1/sweeps", json={
        "plan": demo(), "options": SHORT,
        "parameters": [{"path": "components.2.mass_kg", "start": 50.0, "stop": 150.0,
                        "num": 3}]})
    assert r.status_code == 202, r.text
    sid = r.json()["id"]
    assert r.json()["total"] == 3
    _wait(client, sid)
    text = client.get(f"/api/v1/sweeps/{sid}/table.csv").text
    rows = list(csv.DictReader(io.StringIO(text)))
    assert [float(x["components.2.mass_kg"]) for x in rows] == [50.0, 100.0, 150.0]
    assert {x["status"] for x in rows} == {"done"}
    assert set(rows[0]) >= {"index", "peak_excursion_deg", "worst_margin", "tumbled"}


def _monte_carlo(client: TestClient, seed: int | None, runs: int = 6) -> dict[str, Any]:
    body: dict[str, Any] = {
        "plan": demo(), "options": SHORT, "mode": "monte_carlo", "runs": runs,
        "parameters": [
            {"path": "initial_attitude.rates_deg_s", "distribution": "normal",
             "mean": [0.0, 0.0, 0.0], "std": [0.01, 0.02, 0.01]},
            {"path": "initial_attitude.angles_deg.1", "distribution": "uniform",
             "low": -5.0, "high": 5.0}]}
    if seed is not None:
        body["seed"] = seed
    r = client.post("/api/v1/sweeps", json=body)
    assert r.status_code == 202, r.text
    _wait(client, r.json()["id"])
    return _table(client, r.json()["id"])


def test_monte_carlo_with_a_seed_is_reproducible_and_reports_its_interval(
        client: TestClient) -> None:
    a, b = _monte_carlo(client, 1234), _monte_carlo(client, 1234)
    assert a["rows"] == b["rows"] and a["seed"] == b["seed"] == 1234
    other = _monte_carlo(client, None)
    assert other["seed"] is not None and other["rows"] != a["rows"]
    again = _monte_carlo(client, other["seed"])  # the reported seed repeats the sweep
    assert again["rows"] == other["rows"]
    ex = a["aggregate"]["exceedance"]
    assert ex["runs"] == 6 and ex["method"] == "wilson"
    k = ex["exceeded"]
    assert ex["probability"] == k / 6 and 0.0 <= ex["ci95"][0] <= k / 6 <= ex["ci95"][1] <= 1
    assert sum(a["aggregate"]["histogram"]["peak_excursion_counts"]) == 6
    rates = [r["parameters"]["initial_attitude.rates_deg_s"] for r in a["rows"]]
    assert all(len(v) == 3 for v in rates) and len({tuple(v) for v in rates}) == 6


def test_the_order_of_step_groups_is_a_parameter(client: TestClient) -> None:
    plan = demo()
    r = client.post("/api/v1/sweeps", json={
        "plan": plan, "options": SHORT,
        "parameters": [{"order": {"deploy": ["deploy mast"], "settle": ["settle"]}}]})
    assert r.status_code == 202, r.text
    _wait(client, r.json()["id"])
    rows = _table(client, r.json()["id"])["rows"]
    assert [x["parameters"]["order"] for x in rows] == [["deploy", "settle"],
                                                        ["settle", "deploy"]]
    swapped = dict(plan, steps=[plan["steps"][1], plan["steps"][0]])
    doc = client.post("/api/v1/simulate", json={"plan": swapped, "options": SHORT}).json()
    assert rows[1]["peak_excursion_deg"] == doc["verdicts"][0]["value"]
    run = client.get(f"/api/v1/sweeps/{r.json()['id']}/runs/1").json()
    assert [st["name"] for st in run["plan"]["steps"]] == ["settle", "deploy mast"]


def test_a_run_gives_its_plan_and_options_to_simulate_it_alone(client: TestClient) -> None:
    r = client.post("/api/v1/sweeps", json={
        "plan": demo(), "options": SHORT,
        "parameters": [{"path": "components.2.mass_kg", "values": [50.0, 150.0]}]})
    sid = r.json()["id"]
    run = client.get(f"/api/v1/sweeps/{sid}/runs/1")  # answered while the sweep runs, too
    assert run.status_code == 200, run.text
    body = run.json()
    want = demo()
    want["components"][2]["mass_kg"] = 150.0
    assert body["index"] == 1 and body["parameters"] == {"components.2.mass_kg": 150.0}
    assert body["plan"] == Plan.model_validate(want).model_dump(mode="json")
    assert body["options"] == {"model": "kinematic", "torques": ["gravity_gradient"],
                               "kernel": "mujoco", "perturbation": None, "control": None,
                               **SHORT}
    _wait(client, sid)
    row = _table(client, sid)["rows"][1]
    doc = client.post("/api/v1/simulate", json={"plan": body["plan"],
                                                "options": body["options"]}).json()
    assert row["peak_excursion_deg"] == doc["verdicts"][0]["value"]
    missing = client.get(f"/api/v1/sweeps/{sid}/runs/2")
    assert missing.status_code == 404 and "it has 2" in missing.json()["detail"]
    assert client.get("/api/v1/sweeps/nope/runs/0").status_code == 404
    assert client.get(f"/api/v1/sweeps/{sid}/runs/-1").status_code == 422


def test_bad_sweeps_are_422_at_the_field(client: TestClient) -> None:
    cases: list[tuple[dict[str, Any], list[Any]]] = [
        ({"parameters": [{"path": "steps.0.actions.0.speed_mps", "values": [0.1]}]},
         ["body", "parameters", 0, "path"]),
        ({"parameters": [{"path": "steps.9.actions.0.speed_m_s", "values": [0.1]}]},
         ["body", "parameters", 0, "path"]),
        ({"parameters": [{"path": "steps.0.actions.0.speed_m_s", "values": [0.1, -1.0]}]},
         ["body", "parameters", 0, "values", 1]),
        ({"parameters": [{"path": "name", "values": [1.0]}]}, ["body", "parameters", 0, "path"]),
        ({"mode": "monte_carlo", "parameters": [{"path": "components.0.mass_kg",
                                                 "distribution": "normal", "mean": 1.0}]},
         ["body", "runs"]),
        ({"mode": "monte_carlo", "runs": 3, "parameters": [
            {"path": "components.0.mass_kg", "distribution": "normal", "mean": 1.0}]},
         ["body", "parameters", 0, "std"]),
        ({"parameters": [{"path": "components.0.mass_kg", "start": 1.0, "stop": 2.0,
                          "num": 20_000}]}, ["body", "parameters"]),
        ({"parameters": [{"order": {"a": ["deploy mast"], "b": ["nope"]}}]},
         ["body", "parameters", 0, "order", "b"]),
    ]
    for extra, loc in cases:
        body = {"plan": demo(), "options": SHORT, **extra}
        r = client.post("/api/v1/sweeps", json=body)
        assert r.status_code == 422, (extra, r.text)
        d = r.json()["detail"][0]
        assert d["loc"] == loc, (extra, d)
        assert d["msg"], extra
    assert client.get("/api/v1/sweeps/not-a-sweep").status_code == 404
    assert client.delete("/api/v1/sweeps/not-a-sweep").status_code == 404


def _executing(c: Client) -> int:
    """Tasks a worker thread is executing, on every worker (cancelled ones included)."""
    counts = c.run(lambda dask_worker: len(dask_worker.state.executing))
    return int(sum(counts.values()))


def _wait_until(what: str, cond: Any, timeout_s: float = 120) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        assert time.monotonic() < deadline, what
        time.sleep(0.05)


def _speed_range(client: TestClient, orbits: float, sample_s: float, num: int) -> str:
    """A grid of ``num`` mast speeds, each run ``orbits`` long; the sweep's id."""
    r = client.post("/api/v1/sweeps", json={
        "plan": demo(), "options": {"t_end_s": orbits * PERIOD_S, "sample_s": sample_s},
        "parameters": [{"path": "steps.0.actions.0.speed_m_s", "start": 0.05, "stop": 0.2,
                        "num": num}]})
    assert r.status_code == 202, r.text
    sweep_id: str = r.json()["id"]
    return sweep_id


def test_cancel_leaves_no_task_running(client: TestClient, dask_cluster: LocalCluster) -> None:
    sid = _speed_range(client, 40, 600.0, 40)
    with Client(dask_cluster) as c:
        _wait_until("the sweep did not start", lambda: _executing(c) > 0)
        body = client.delete(f"/api/v1/sweeps/{sid}").json()
        assert body["status"] == "cancelled"
        # (the cluster is idle within a fraction of a second; the bound here is generous)
        _wait_until("tasks still run after the cancel", lambda: _executing(c) == 0
                    and not any(c.processing().values()))
    after = client.get(f"/api/v1/sweeps/{sid}").json()
    assert after["status"] == "cancelled" and after["finished_runs"] < 40


def test_killing_a_worker_loses_no_run_reported_done(client: TestClient,
                                                     dask_cluster: LocalCluster) -> None:
    sid = _speed_range(client, 6, 300.0, 12)
    with Client(dask_cluster) as c:
        _wait_until("no run finished", lambda: client.get(
            f"/api/v1/sweeps/{sid}").json()["finished_runs"] >= 1)
        done_before = client.get(f"/api/v1/sweeps/{sid}").json()["rows"]
        busy = [w for w, keys in c.processing().items() if keys]
        assert busy, "no worker holds a run of the sweep"
        pid = c.run(os.getpid, workers=busy[:1])[busy[0]]
        os.kill(pid, signal.SIGKILL)
    final = _wait(client, sid)
    assert final["status"] == "done"
    rows = {x["index"]: x for x in _table(client, sid)["rows"]}
    assert len(rows) == 12
    for x in done_before:  # what was reported done stays, unchanged
        assert rows[x["index"]] == x
    # the runs of the killed worker were retried; one lost again (a restarting worker can
    # be lost too on a busy machine) is failed with the reason, never silently dropped
    for x in rows.values():
        assert x["status"] == "done" or "lost" in x["error"], x
    assert sum(x["status"] == "done" for x in rows.values()) >= 12 - 2
    _wait_until("the killed worker was not replaced",
                lambda: len(dask_cluster.scheduler_info["workers"]) == 2)


def test_a_run_the_cluster_cancels_is_failed_with_the_reason_and_the_plan_is_held(
        client: TestClient, dask_cluster: LocalCluster) -> None:
    """Not a cancel of the sweep: the run's row is *failed*, never silently left out (a
    released scattered plan had every run of a sweep cancelled on a loaded machine: an empty
    table with status *done*); the scattered plan is held while runs wait and let go after."""
    sid = _speed_range(client, 6, 300.0, 12)  # the last waits for eleven before it
    manager = client.app.state.sweeps  # type: ignore[attr-defined]
    sw = manager.get(sid)
    assert sw.document and all(f.status == "finished" for f in sw.document.values())
    with Client(dask_cluster) as c:
        c.cancel([Future(f"sweep-{sid}-11", client=c)], force=True)
    final = _wait(client, sid)
    assert final["status"] == "done" and sw.document is None
    rows = {x["index"]: x for x in _table(client, sid)["rows"]}
    assert len(rows) == 12
    assert rows[11]["status"] == "failed", rows[11]
    assert "did not run it to the end" in rows[11]["error"]


def test_partial_results_are_polled_by_offset(client: TestClient) -> None:
    sid = _speed_sweep(client, [0.05, 0.1, 0.15, 0.2])
    seen: list[dict[str, Any]] = []
    offset = 0
    deadline = time.monotonic() + 300
    while True:
        body = client.get(f"/api/v1/sweeps/{sid}", params={"offset": offset}).json()
        assert body["offset"] == offset
        seen += body["rows"]
        offset = body["next_offset"]
        if body["status"] != "running" and offset == body["finished_runs"]:
            break
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert sorted(x["index"] for x in seen) == [0, 1, 2, 3]
    assert body["progress"] == 1.0 and body["total"] == 4
