"""What the 3D view draws of a plan at an instant: parts, their state and pose, CG, attitude."""

from __future__ import annotations

import math

import numpy as np
from orbitwright.plan.schema import Plan
from orbitwright.viewer.geometry import AttitudeHistory, Instant, PlanGeometry

from tests.utils.plans import demo


def _geometry(plan: dict[str, object] | None = None, n: int = 11) -> PlanGeometry:
    return PlanGeometry(Plan.model_validate(plan or demo()), n)


def _by_id(parts: list, state: str | None = None) -> dict:  # type: ignore[type-arg]
    return {p.id: p for p in parts if state is None or p.state == state}


def test_structure_at_t0_is_drawn_from_the_plan_components() -> None:
    parts = _by_id(_geometry().parts(Instant(-1, 0.0)))
    assert set(parts) == {"base", "mast", "tip"}
    base, mast, tip = parts["base"], parts["mast"], parts["tip"]
    assert base.kind == "box" and base.size_m == (20.0, 30.0, 10.0)
    assert base.position_m == (0.0, 0.0, 0.0)
    assert np.allclose(np.array(base.axes), np.eye(3))
    assert mast.kind == "rod" and mast.points == ((0.0, 0.0, 5.0), (0.0, 0.0, 10.0))
    assert tip.kind == "point" and tip.position_m == (0.0, 0.0, 10.0)
    assert {p.state for p in parts.values()} == {"fixed"}


def test_moving_parts_are_drawn_where_their_motion_is_with_a_ghost_at_its_end() -> None:
    parts = _geometry().parts(Instant(0, 100.0))  # the mast deploys for 550 s
    moving, ghosts = _by_id(parts, "moving"), _by_id(parts, "ghost")
    assert set(moving) == {"mast", "tip"} and set(ghosts) == {"mast", "tip"}
    # after 100 s at 0.1 m/s: the 5 m mast is 15 m long, the tip has gone 10 m
    assert moving["mast"].points is not None
    assert moving["mast"].points[0] == (0.0, 0.0, 5.0)
    assert abs(moving["mast"].points[1][2] - 20.0) < 1e-9
    assert moving["tip"].position_m is not None
    assert abs(moving["tip"].position_m[2] - 20.0) < 1e-9
    # 5 m + 60 m: the rod deploys from its fixed start to its new length
    assert ghosts["mast"].points is not None
    assert abs(ghosts["mast"].points[1][2] - 65.0) < 1e-9
    assert ghosts["tip"].position_m == (0.0, 0.0, 65.0)
    assert _by_id(parts)["base"].state == "fixed"


def test_at_the_end_of_a_step_its_parts_rest_where_it_leaves_them() -> None:
    parts = _geometry().parts(Instant(0, 550.0))
    assert {p.state for p in parts} == {"fixed"}
    assert _by_id(parts)["tip"].position_m == (0.0, 0.0, 65.0)


def test_parts_attached_by_a_step_are_marked_added_with_their_own_shape() -> None:
    plan = demo()
    plan["steps"].append({"name": "panel", "actions": [{"kind": "add", "component": {
        "id": "array", "shape": "plate", "mass_kg": 50.0, "position_m": [0, 20, 0],
        "size_m": [4.0, 8.0], "normal": "x"}}]})
    geo = _geometry(plan)
    part = _by_id(geo.parts(Instant(2, 0.0)))["array"]
    assert part.state == "added" and part.kind == "panel"
    assert part.size_m[:2] == (4.0, 8.0)
    # the plate's normal (local z) lies along structure x
    assert np.allclose(np.array(part.axes) @ [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])


def test_a_rotated_box_keeps_its_size_and_turns_its_axes() -> None:
    plan = demo()
    plan["steps"].append({"name": "slew", "actions": [{
        "kind": "rotate", "component_id": "base", "axis": "z", "pivot_m": [0, 0, 0],
        "angle_deg": 90.0, "rate_deg_s": 1.0}]})
    base = _by_id(_geometry(plan).parts(Instant(2, 90.0)))["base"]
    assert base.size_m == (20.0, 30.0, 10.0)
    # a quarter turn about z takes the box's x axis onto structure y
    assert np.allclose(np.array(base.axes) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-12)


def test_snapshot_cg_is_the_mass_weighted_mean_of_the_parts() -> None:
    snap = _geometry().snapshot(Instant(-1, 0.0))
    want = (500.0 * 7.5 + 100.0 * 10.0) / 10600.0  # base at 0, rod centre 7.5, tip 10
    assert abs(snap.cg_m[2] - want) < 1e-12
    assert snap.cg_m[0] == 0.0 and snap.cg_m[1] == 0.0
    assert abs(snap.mass_kg - 10600.0) < 1e-9
    # a structure symmetric about its axes has its principal axes on the structure axes
    assert np.allclose(snap.principal_axes, np.eye(3))


def test_instants_are_the_analysis_samples() -> None:
    geo = _geometry(n=11)
    assert len(geo.instants) == 1 + 11 + 11
    assert geo.instants[0] == Instant(-1, 0.0)
    assert geo.instants[11] == Instant(0, 550.0)
    assert geo.instants[12] == Instant(1, 0.0)
    assert geo.nearest_index(Instant(0, 300.0)) == 6  # 55 s apart: 5 × 55 = 275, 6 × 55 = 330
    assert geo.clamp(Instant(7, 1e9)) == Instant(1, 600.0)


def test_attitude_history_interpolates_the_angles() -> None:
    h = AttitudeHistory.from_degrees([0.0, 100.0], [0.0, 0.0], [0.0, 10.0], [0.0, 0.0])
    c = h.dcm_at(50.0)
    # C_BL = R1(φ) R2(θ) R3(ψ): with only pitch, C[0, 2] = -sin θ
    assert abs(-math.asin(c[0, 2]) - math.radians(5.0)) < 1e-12
    assert np.allclose(h.dcm_at(1e6), h.dcm_at(100.0))  # held after the end
