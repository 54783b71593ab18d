"""POST /api/v1/simulate with options.model "dynamic": parts on compliant joints."""

from __future__ import annotations

import copy
import csv
import io
from typing import Any

import numpy as np
from fastapi.testclient import TestClient

PERIOD_S = 6307.119406698447


def _part(i: int, sgn: float, **joint: Any) -> dict[str, Any]:
    j: dict[str, Any] = {"parent": "base", "anchor_m": [0, 0, 6.0 * sgn], "axis": [0, 0, sgn],
                         "stiffness": {"translation_n_m": 0.01,
                                       "rotation_n_m_rad": [1e-3, 1e-3, None]},
                         "damping": {"translation_n_s_m": 0.5,
                                     "rotation_n_m_s_rad": [1.0, 1.0, 0.0]}}
    j.update(joint)
    return {"id": f"arm{i}", "shape": "box", "mass_kg": 10.0, "position_m": [0, 0, 6.5 * sgn],
            "size_m": [1, 1, 1], "joint": j}


PLAN: dict[str, Any] = {
    "name": "two appendages", "orbit": {"altitude_km": 1000.0},
    "initial_attitude": {"angles_deg": [0.0, 5.0, 0.0]},
    "components": [{"id": "base", "shape": "box", "mass_kg": 500.0, "position_m": [0, 0, 0],
                    "size_m": [6, 2, 12]}, _part(1, 1.0), _part(2, -1.0)],
    "steps": [{"name": "extend", "actions": [
        {"kind": "move", "component_id": "arm1", "path_m": [[0, 0, 6.5], [0, 0, 9.5]],
         "speed_m_s": 0.01},
        {"kind": "move", "component_id": "arm2", "path_m": [[0, 0, -6.5], [0, 0, -9.5]],
         "speed_m_s": 0.01}]}],
}


def plan() -> dict[str, Any]:
    return copy.deepcopy(PLAN)


def _post(client: TestClient, doc: dict[str, Any], **options: Any) -> Any:
    return client.post("/api/v1/simulate", json={"plan": doc,
                                                  "options": {"model": "dynamic", **options}})


def test_dynamic_result_has_the_common_and_the_joint_columns(client: TestClient) -> None:
    r = _post(client, plan(), t_end_s=600.0, sample_s=20.0)
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["model"] == "dynamic" and doc["integrator"]["method"] == "LSODA"
    cols = doc["result"]
    n = len(cols["t_s"])
    assert n == 31
    for name in ("roll_deg", "pitch_deg", "yaw_deg", "rate_y_deg_s", "inertia_kg_m2",
                 "principal_axis_offset_deg", "total_momentum_body_kg_m2_s",
                 "torque_gravity_gradient_n_m", "jacobi_kg_m2_s2", "base_offset_m",
                 "joint_arm1_translation_m", "joint_arm1_translation_deflection_m",
                 "joint_arm1_rotation_deg", "joint_arm1_deflection_deg",
                 "joint_arm2_deflection_deg"):
        assert len(cols[name]) == n, name
    s = np.array(cols["joint_arm1_translation_m"], dtype=float)
    assert s[0] == 0.0 and 1.5 < s[-1] < 3.5  # moving out at 1 cm/s for 300 s
    assert abs(cols["pitch_deg"][0] - 5.0) < 1e-9
    # Jacobi: null while the setpoints move (300 s), a number once they stop
    j = cols["jacobi_kg_m2_s2"]
    assert j[5] is None and j[-1] is not None
    csv_r = client.post("/api/v1/simulate?format=csv", json={
        "plan": plan(), "options": {"model": "dynamic", "t_end_s": 200.0, "sample_s": 50.0}})
    rows = list(csv.reader(io.StringIO(csv_r.text)))
    assert "joint_arm2_deflection_deg_y" in rows[0] and len(rows) == 1 + 5


def test_kinematic_and_rigid_models_ignore_the_joints(client: TestClient) -> None:
    a = client.post("/api/v1/simulate", json={
        "plan": plan(), "options": {"model": "kinematic", "t_end_s": 600.0, "sample_s": 60.0}})
    assert a.status_code == 200, a.text
    assert not any(k.startswith("joint_") for k in a.json()["result"])


def test_unsupported_actions_are_refused_naming_the_action(client: TestClient) -> None:
    doc = plan()
    doc["components"].append({"id": "mast", "shape": "rod", "mass_kg": 5.0,
                              "start_m": [3, 0, 0], "end_m": [4, 0, 0]})
    doc["steps"].append({"name": "grow", "actions": [
        {"kind": "extend", "component_id": "mast", "to_length_m": 5.0, "speed_m_s": 0.1}]})
    r = _post(client, doc)
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"] == ["body", "plan", "steps", 1, "actions", 0, "component_id"]
    assert "not supported by the dynamic model" in d["msg"] and "kinematic" in d["msg"]
    doc = plan()  # a jointed box cannot be extended: only rods
    doc["steps"].append({"name": "grow", "actions": [
        {"kind": "extend", "component_id": "arm1", "to_length_m": 5.0, "speed_m_s": 0.1}]})
    d = _post(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "plan", "steps", 1, "actions", 0, "component_id"]
    assert "only a rod can be extended" in d["msg"]
    doc = plan()
    doc["steps"][0]["actions"][0]["path_m"] = [[0, 0, 6.5], [1, 0, 6.5]]
    d = _post(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "plan", "steps", 0, "actions", 0, "path_m", 1]
    assert "joint axis" in d["msg"]


def test_bad_joints_are_named(client: TestClient) -> None:
    doc = plan()
    doc["components"][1]["joint"]["parent"] = "nowhere"
    d = _post(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "plan", "components", 1, "joint", "parent"]
    doc = plan()
    doc["components"][2]["joint"]["parent"] = "arm1"
    doc["components"][1]["joint"]["parent"] = "arm2"
    d = _post(client, doc).json()["detail"][0]
    assert "cycle" in d["msg"] and d["loc"][-2:] == ["joint", "parent"]
    doc = plan()
    doc["components"][1]["joint"]["stiffness"]["rotation_n_m_rad"] = [0.0, 1.0, None]
    r = _post(client, doc)
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"][-4:] == ["joint", "stiffness", "rotation_n_m_rad", 0]
    doc = plan()  # a point mass at its pivot: the hinges move nothing
    doc["components"][1] = {"id": "arm1", "shape": "point", "mass_kg": 1.0,
                            "position_m": [0, 0, 6.0], "joint": doc["components"][1]["joint"]}
    doc["steps"] = []
    d = _post(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "plan", "components", 1, "joint", "stiffness",
                        "rotation_n_m_rad", 0]
    assert "lock it" in d["msg"]


def test_the_dynamic_model_needs_a_joint(client: TestClient) -> None:
    doc = plan()
    for c in doc["components"]:
        c.pop("joint", None)
    doc["steps"] = []
    d = _post(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "options", "model"] and "joint" in d["msg"]


def test_limits_on_bodies_and_joint_stiffness_are_named(client: TestClient) -> None:
    doc = plan()
    doc["steps"] = []
    for i in range(3, 14):
        doc["components"].append(_part(i, 1.0, anchor_m=[float(i), 0, 6.0]))
        doc["components"][-1]["position_m"] = [float(i), 0, 6.5]
    r = _post(client, doc, t_end_s=100.0)
    d = r.json()["detail"][0]
    assert r.status_code == 422 and d["loc"] == ["body", "plan"]
    assert "14 bodies" in d["msg"] and "synchronous budget of 12" in d["msg"]
    doc = plan()
    doc["components"][1]["joint"]["stiffness"]["translation_n_m"] = 1.0e9
    r = _post(client, doc, t_end_s=3 * PERIOD_S)
    d = r.json()["detail"][0]
    assert r.status_code == 422 and d["loc"] == ["body", "plan"]
    assert "joint stiffness implies" in d["msg"] and "above the limit" in d["msg"]
    r = client.post("/api/v1/simulations", json={"plan": doc, "options": {
        "model": "dynamic", "t_end_s": 3 * PERIOD_S}})
    assert r.status_code == 422 and "joint stiffness" in r.json()["detail"][0]["msg"]


def test_both_kernels_are_offered_and_agree(client: TestClient) -> None:
    """options.kernel picks what evaluates the equations of motion; the result says which,
    and the two kernels give the same motion (to the integrator's tolerance)."""
    runs = {}
    for kernel in ("mujoco", "kane"):
        r = _post(client, plan(), t_end_s=600.0, sample_s=60.0, kernel=kernel)
        assert r.status_code == 200, r.text
        assert r.json()["integrator"]["kernel"] == kernel
        runs[kernel] = r.json()["result"]
    for col in ("pitch_deg", "roll_deg", "joint_arm1_deflection_deg"):
        a = np.array(runs["mujoco"][col], dtype=float)
        b = np.array(runs["kane"][col], dtype=float)
        assert np.max(np.abs(a - b)) < 1e-6, col
    rigid = client.post("/api/v1/simulate", json={
        "plan": plan(), "options": {"model": "rigid", "t_end_s": 60.0}}).json()
    assert rigid["integrator"]["kernel"] is None
    r = _post(client, plan(), t_end_s=60.0, kernel="ode45")
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"] == ["body", "options", "kernel"] and "mujoco" in d["msg"]


def test_a_rod_on_a_joint_extends_in_the_dynamic_model(client: TestClient) -> None:
    """A mast on a compliant hinge deploys from 2 m to 20 m at 0.1 m/s (180 s): the run
    answers, the inertia grows by the rod's m L²/12 change, and the Jacobi integral is null
    while it moves."""
    doc = plan()
    doc["components"].append({
        "id": "mast", "shape": "rod", "mass_kg": 30.0, "start_m": [2, 0, 6], "end_m": [2, 0, 8],
        "joint": {"parent": "base", "anchor_m": [2, 0, 6], "axis": [0, 0, 1],
                  "stiffness": {"translation_n_m": None, "rotation_n_m_rad": [5.0, 5.0, None]},
                  "damping": {"translation_n_s_m": 0.0, "rotation_n_m_s_rad": [2.0, 2.0, 0.0]}}})
    doc["steps"] = [{"name": "deploy", "actions": [
        {"kind": "extend", "component_id": "mast", "to_length_m": 20.0, "speed_m_s": 0.1}]}]
    for kernel in ("mujoco", "kane"):
        r = _post(client, doc, t_end_s=240.0, sample_s=30.0, kernel=kernel)
        assert r.status_code == 200, r.text
        cols = r.json()["result"]
        i_yy = np.array(cols["inertia_kg_m2"], dtype=float)[:, 1, 1]
        assert i_yy[-1] - i_yy[0] > 30.0 * (20.0**2 - 2.0**2) / 12.0
        j = cols["jacobi_kg_m2_s2"]
        assert j[3] is None and j[-1] is not None  # moving until 180 s, then defined


# -- POST /api/v1/simulations/check: the same validation, no run -----------------------------


def _check(client: TestClient, doc: dict[str, Any], query: str = "", **options: Any) -> Any:
    return client.post(f"/api/v1/simulations/check{query}",
                       json={"plan": doc, "options": {"model": "dynamic", **options}})


def test_check_accepts_a_good_dynamic_plan_without_running_it(
        client: TestClient, monkeypatch: Any) -> None:
    from orbitwright import simulation

    def _no_run(*_: Any, **__: Any) -> None:
        raise AssertionError("the check must not run the simulation")

    monkeypatch.setattr(simulation, "run", _no_run)
    r = _check(client, plan(), t_end_s=600.0, sample_s=20.0)
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["ok"] is True and doc["model"] == "dynamic"
    assert doc["t_end_s"] == 600.0 and doc["sample_s"] == 20.0 and doc["samples"] == 32
    assert doc["bodies"] == 3 and doc["components"] == 3
    assert doc["joint_steps"] >= 1 and doc["rate_steps"] >= 1
    assert abs(doc["orbit_period_s"] - PERIOD_S) < 1e-6
    # the defaults are filled in: end of the plan (300 s of moves) plus two orbits
    d = _check(client, plan()).json()
    assert abs(d["t_end_s"] - (300.0 + 2 * PERIOD_S)) < 1e-6
    k = client.post("/api/v1/simulations/check", json={
        "plan": plan(), "options": {"model": "kinematic", "t_end_s": 60.0}})
    assert k.status_code == 200 and k.json()["joint_steps"] is None
    assert k.json()["bodies"] == 1


def test_check_refuses_as_simulate_does_naming_the_field(client: TestClient) -> None:
    doc = plan()
    doc["components"][1]["joint"]["parent"] = "nowhere"
    r = _check(client, doc)
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"] == ["body", "plan", "components", 1, "joint", "parent"]
    assert d == _post(client, doc).json()["detail"][0]
    doc = plan()  # a point mass at its pivot: the hinges move no mass
    doc["components"][1] = {"id": "arm1", "shape": "point", "mass_kg": 1.0,
                            "position_m": [0, 0, 6.0], "joint": doc["components"][1]["joint"]}
    doc["steps"] = []
    d = _check(client, doc).json()["detail"][0]
    assert d["loc"][:5] == ["body", "plan", "components", 1, "joint"] and "lock it" in d["msg"]
    doc = plan()  # a move off the joint axis
    doc["steps"][0]["actions"][0]["path_m"] = [[0, 0, 6.5], [1, 0, 6.5]]
    d = _check(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "plan", "steps", 0, "actions", 0, "path_m", 1]
    doc = plan()  # a plain schema error is located too
    doc["components"][1]["mass_kg"] = -1.0
    r = _check(client, doc)
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"][:5] == ["body", "plan", "components", 1, "box"]


def test_check_validates_the_options_and_the_limits(client: TestClient) -> None:
    r = _check(client, plan(), kernel="ode45")
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "options", "kernel"]
    r = _check(client, plan(), torques=["drag"])
    d = r.json()["detail"][0]
    assert r.status_code == 422 and d["loc"] == ["body", "options", "torques"]
    r = _check(client, plan(), t_end_s=-1.0)
    assert r.status_code == 422 and r.json()["detail"][0]["loc"][:3] == ["body", "options",
                                                                        "t_end_s"]
    doc = plan()
    for c in doc["components"]:
        c.pop("joint", None)
    doc["steps"] = []
    d = _check(client, doc).json()["detail"][0]
    assert d["loc"] == ["body", "options", "model"]
    # past the synchronous budget but within a job's limits: accepted unless asked for the
    # synchronous budget
    r = _check(client, plan(), t_end_s=30 * PERIOD_S, sample_s=PERIOD_S)
    assert r.status_code == 200, r.text
    r = _check(client, plan(), "?synchronous=true", t_end_s=30 * PERIOD_S, sample_s=PERIOD_S)
    d = r.json()["detail"][0]
    assert r.status_code == 422 and d["loc"] == ["body", "options", "t_end_s"]
    assert "synchronous budget" in d["msg"]
