"""The verdict table (assess.verdict_table): each row's boundary on both sides, the exact
worst margin, and 'not yet judged' without a simulation."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest
from orbitwright import assess, simulation
from orbitwright.physics import stability
from orbitwright.plan import presets
from orbitwright.plan.schema import Plan

from tests.utils.plans import DEMO, RIGID

DYNAMIC = {"moi_magnitude_change", "product_of_inertia", "moi_speed"}
SHAPE = {"id", "row", "title", "status", "value", "limit", "unit", "worst_step", "worst_t_s",
         "evidence", "why", "cite"}


def table(doc: dict[str, Any], **kw: Any) -> dict[str, dict[str, Any]]:
    return {r["id"]: r for r in assess.verdict_table(Plan.model_validate(doc), **kw)}


def rigid(angles: list[float], rates: list[float], **limits: float) -> dict[str, Any]:
    doc = copy.deepcopy(RIGID)
    doc["initial_attitude"] = {"angles_deg": angles, "rates_deg_s": rates}
    if limits:
        doc["limits"] = limits
    return doc


@pytest.mark.parametrize("name", ["sps2000-c1-c2-c3", "sps2000-c1-c3-c2", "sps2000-c3-c1-c2"])
def test_worst_margin_does_not_depend_on_the_sampling(name: str) -> None:
    plan = presets.load_preset(name)
    values = [assess.verdict_table(plan, samples_per_step=n)[0]["value"] for n in (10, 50, 400)]
    assert max(values) - min(values) < 1e-6, values


def test_every_row_has_the_shape_and_dynamic_rows_are_not_a_pass_without_simulation() -> None:
    rows = assess.verdict_table(Plan.model_validate(DEMO))
    assert [r["row"] for r in rows] == [1, 2, 3, 4, 5, 6, 7, 8, 8, 9, 9]
    for r in rows:
        assert set(r) == SHAPE
    by = {r["id"]: r for r in rows}
    for k in DYNAMIC:
        assert by[k]["status"] in ("not_judged", "warn", "fail"), by[k]
    assert "run the assessment" in by["moi_speed"]["why"]
    assert assess.verdict(rows) in ("not_judged", "fail")


def _pitch_rate_limit_deg_s(angles: list[float]) -> float:
    m = np.array([1.0e8, 1.2e8, 0.5e8])
    kp = (m[0] - m[2]) / m[1]
    from orbitwright.plan import convert
    rate = convert.orbit(Plan.model_validate(RIGID).orbit).rate_rad_s
    return math.degrees(float(stability.pitch_rate_bound_rad_s(kp, math.radians(angles[1]),
                                                               rate)))


def test_initial_rate_pass_warn_fail_across_the_guaranteed_bound_and_the_estimate() -> None:
    # a roll rate with offsets: ratio below 1 passes, above 1 within eq. (12) warns
    lim = table(rigid([0, 0, 0], [0, 0, 0]))["initial_rate"]
    assert lim["status"] == "pass" and lim["value"] == 0.0
    roll = [0.0] * 3

    def at(rate_deg_s: float) -> dict[str, Any]:
        roll[0] = rate_deg_s
        return table(rigid([5.0, -5.0, 5.0], list(roll)))["initial_rate"]

    lo, hi = 0.0, 0.2
    for _ in range(50):  # the rate where the ratio reaches 1
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if at(mid)["value"] < 1.0 else (lo, mid)
    below, above = at(lo * 0.999), at(hi * 1.001)
    assert below["status"] == "pass" and above["status"] in ("warn", "fail")
    assert at(1.0)["status"] == "fail"  # far past the eq. (12) estimate


def test_initial_rate_warns_between_the_bound_and_the_estimate() -> None:
    # offsets (10, -20, 15)° with each rate inside its eq. (12) estimate: issue 13's tumble
    r = table(rigid([10.0, -20.0, 15.0], [0.004, 0.0, 0.0]))["initial_rate"]
    assert r["value"] > 1.0 and r["status"] == "warn", r


def test_planar_pitch_uses_the_exact_separatrix_on_both_sides() -> None:
    lim = _pitch_rate_limit_deg_s([0.0, 30.0, 0.0])
    assert table(rigid([0, 30.0, 0], [0, 0.99 * lim, 0]))["initial_rate"]["status"] == "pass"
    assert table(rigid([0, 30.0, 0], [0, 1.01 * lim, 0]))["initial_rate"]["status"] == "fail"


def test_initial_offset_both_sides_of_the_limit() -> None:
    assert table(rigid([0, 4.9, 0], [0, 0, 0], offset_deg=5.0))["initial_offset"][
        "status"] == "pass"
    assert table(rigid([0, 5.1, 0], [0, 0, 0], offset_deg=5.0))["initial_offset"][
        "status"] == "fail"
    # under 90° but past the lowest saddle's energy: no guarantee from rest
    assert table(rigid([0, 29.0, 0], [0, 0, 0]))["initial_offset"]["status"] == "warn"


def test_an_energy_ratio_limit_tightens_the_bound() -> None:
    doc = rigid([10.0, 0, 0], [0, 0, 0])
    ratio = table(doc)["initial_rate"]["value"]
    assert table(rigid([10.0, 0, 0], [0, 0, 0], energy_ratio=ratio * 1.01))["initial_rate"][
        "status"] == "pass"
    assert table(rigid([10.0, 0, 0], [0, 0, 0], energy_ratio=ratio * 0.99))["initial_rate"][
        "status"] == "warn"


def test_mass_distribution_against_a_margin_limit_both_sides() -> None:
    worst = table(RIGID)["mass_distribution"]["value"]
    assert worst == pytest.approx(min((1.2e8 - 0.5e8) / 1.0e8 * 0 + (1.0e8 - 0.5e8) / 1.2e8,
                                      (1.2e8 - 1.0e8) / 0.5e8))
    assert table(rigid([0, 0, 0], [0, 0, 0], margin=worst - 0.01))["mass_distribution"][
        "status"] == "pass"
    assert table(rigid([0, 0, 0], [0, 0, 0], margin=worst + 0.01))["mass_distribution"][
        "status"] == "fail"


def _retract() -> dict[str, Any]:
    doc = copy.deepcopy(DEMO)
    doc["steps"] = [{"name": "pull the tip in", "actions": [
        {"kind": "move", "component_id": "tip", "path_m": [[0, 0, 10], [0, 0, 2]],
         "speed_m_s": 0.1}]}]
    return doc


def test_negative_delta_i_is_flagged_and_a_growing_one_is_not() -> None:
    shrink = table(_retract())["moi_magnitude_change"]
    assert shrink["status"] == "warn" and shrink["value"] < 0.0 and shrink["worst_step"] == 0
    grow = table(DEMO)["moi_magnitude_change"]
    assert grow["status"] == "not_judged"


def _slew(angle_deg: float, **limits: float) -> dict[str, Any]:
    doc = {"name": "arm slew", "orbit": {"altitude_km": 1000.0},
           "components": [
               {"id": "base", "shape": "inertia", "mass_kg": 1.0e6, "position_m": [0, 0, 0],
                "inertia_kg_m2": [[1.0e8, 0, 0], [0, 1.2e8, 0], [0, 0, 0.5e8]]},
               {"id": "arm", "shape": "point", "mass_kg": 100.0, "position_m": [100, 0, 0]}],
           "steps": [{"name": "slew", "actions": [
               {"kind": "rotate", "component_id": "arm", "axis": "z", "pivot_m": [0, 0, 0],
                "angle_deg": angle_deg, "rate_deg_s": 0.5}]}]}
    if limits:
        doc["limits"] = limits
    return doc


def test_base_rotation_of_a_slew_is_the_closed_form_and_judged_both_sides() -> None:
    row = table(_slew(90.0))["local_momentum"]
    m, r = 100.0, 100.0
    m_rest = 1.0e6
    mr2 = m * r**2 * m_rest / (m_rest + m)  # about the system CG
    expected = 90.0 * mr2 / (0.5e8 + mr2)
    assert row["value"] == pytest.approx(expected, rel=1e-6)
    assert table(_slew(90.0, base_rotation_deg=expected * 1.05))["local_momentum"][
        "status"] == "pass"
    assert table(_slew(90.0, base_rotation_deg=expected * 0.95))["local_momentum"][
        "status"] == "fail"


def test_product_of_inertia_shift_both_sides() -> None:
    doc = copy.deepcopy(RIGID)
    doc["components"][0]["inertia_kg_m2"] = [[1.0e8, 0, 0.05e8], [0, 1.2e8, 0],
                                             [0.05e8, 0, 0.5e8]]
    shift = table(doc)["product_of_inertia"]["value"]
    assert 0.0 < shift
    doc["limits"] = {"principal_axis_shift_deg": shift * 0.9}
    assert table(doc)["product_of_inertia"]["status"] == "fail"
    doc["limits"] = {"principal_axis_shift_deg": shift * 1.1}
    assert table(doc)["product_of_inertia"]["status"] == "not_judged"


def test_energy_dissipation_wants_a_damper() -> None:
    assert table(RIGID)["energy_dissipation"]["status"] == "warn"
    doc = copy.deepcopy(DEMO)
    doc["components"][2]["joint"] = {
        "parent": "base", "anchor_m": [0, 0, 10], "axis": "z",
        "stiffness": {"translation_n_m": None, "rotation_n_m_rad": [1.0, 1.0, 1.0]},
        "damping": {"translation_n_s_m": 0.0, "rotation_n_m_s_rad": [0.5, 0.0, 0.0]}}
    row = table(doc)["energy_dissipation"]
    # a damper on board, but what it does needs the dynamic model's run: never a static pass
    assert row["status"] == "not_judged" and row["value"] == 1.0
    assert "dynamic model" in row["why"] and "POST /api/v1/assess" in row["why"]
    # a damper on a locked coordinate dissipates nothing: it does not count
    doc["components"][2]["joint"]["stiffness"]["rotation_n_m_rad"] = [None, 1.0, 1.0]
    assert assess.damped_joints(Plan.model_validate(doc)) == 0
    assert table(doc)["energy_dissipation"]["status"] == "warn"


def test_forced_resonance_both_sides() -> None:
    # k_pitch = (Ix - Iz)/Iy: 1/3 at Ix = Iz + Iy/3
    def at(kp: float) -> str:
        doc = copy.deepcopy(RIGID)
        iy, iz = 1.2e8, 0.5e8
        doc["components"][0]["inertia_kg_m2"] = [[iz + kp * iy, 0, 0], [0, iy, 0],
                                                 [0, 0, iz]]
        return str(table(doc)["forced_resonance"]["status"])
    assert at(1 / 3 + 0.03) == "warn" and at(1 / 3 + 0.04) == "pass"


def test_a_simulation_judges_the_dynamic_rows() -> None:
    plan = Plan.model_validate(DEMO)
    p = assess.prepared(plan).kinematic
    r = simulation.run(p)
    rows = {x["id"]: x for x in assess.verdict_table(plan, simulated=(p, r))}
    for k in DYNAMIC:
        assert rows[k]["status"] in ("pass", "warn", "fail")
        assert rows[k]["evidence"] in ("simulated", "both")
    peak = float(np.degrees(r.axis_deviation_rad).max())
    assert rows["moi_magnitude_change"]["value"] == pytest.approx(peak)


def test_row_9_is_judged_by_the_assessment_from_table_1() -> None:
    """Without an environment row 9 is not judged; with one /analyze's table leaves it to the
    assessment, and the assessment's value is the largest roll/pitch peak of any disturbance
    over the GG restoring torque at t = 0 and the end of every step (recomputed here from the
    same tables by hand)."""
    from orbitwright import disturbance_steps

    bare = {x["id"]: x for x in assess.verdict_table(Plan.model_validate(DEMO))}
    assert bare["disturbance"]["status"] == "not_judged"
    assert "no environment" in bare["disturbance"]["why"]
    doc = copy.deepcopy(DEMO)
    doc["environment"] = {"epoch_utc": "2025-03-20T09:01:00Z", "eclipse": "cylindrical",
                          "atmosphere": {"model": "none"}}
    plan = Plan.model_validate(doc)
    static = {x["id"]: x for x in assess.verdict_table(plan)}
    assert static["disturbance"]["status"] == "not_judged"
    assert "assessment" in static["disturbance"]["why"]
    p = assess.prepared(plan).kinematic
    row = {x["id"]: x for x in assess.verdict_table(
        plan, simulated=(p, simulation.run(p)))}["disturbance"]
    by_hand = []
    for st in disturbance_steps.step_tables(plan):
        gg = np.abs(st.table.gravity_gradient_n_m[:2])
        by_hand.append(max(float(np.max(np.abs(lv.peak_n_m[:2]) / gg))
                           for lv in st.table.levels.values()))
    assert row["value"] == pytest.approx(max(by_hand), rel=1e-12)
    assert row["evidence"] == "both" and "Self-shadowing" in row["why"]
    assert "solar pressure" in row["why"]  # the run had the disturbances on


def _row_9(doc: dict[str, Any]) -> dict[str, Any]:
    plan = Plan.model_validate(doc)
    p = assess.prepared(plan).kinematic
    return {x["id"]: x for x in assess.verdict_table(
        plan, simulated=(p, simulation.run(p)))}["disturbance"]


def test_row_9_control_required_fails_without_control_and_is_judged_by_simulation_with_it(
        ) -> None:
    """Table 2 row 9, "control torque must be applied when the disturbance exceeds GG": a
    light structure with a large sunlit plate (solar pressure far above GG) fails without a
    control; with one it is judged on the simulation with the disturbances and the control on
    (pass under the excursion limit, fail over it: the same plan with a limit below its
    simulated excursion)."""
    doc = copy.deepcopy(DEMO)
    doc["components"].append({"id": "sail", "shape": "plate", "mass_kg": 50.0,
                              "position_m": [0.0, 0.0, -40.0], "size_m": [60.0, 60.0],
                              "normal": "x"})
    doc["environment"] = {"epoch_utc": "2026-03-20T00:00:00Z", "atmosphere": {"model": "none"}}
    bare = _row_9(doc)
    assert bare["value"] > 1.0 and bare["status"] == "fail" and "states none" in bare["why"]
    doc["environment"]["control"] = {"law": "cross_product", "kp_n_m_rad": 1e3,
                                     "kd_n_m_s_rad": 1e6, "dipole_limit_A_m2": 1e5}
    held = _row_9(doc)
    assert held["value"] == pytest.approx(bare["value"], rel=1e-12)
    assert "control is applied" in held["why"] and "cross_product" in held["why"]
    excursion = float(held["why"].split("at most ")[1].split("°")[0])
    assert excursion < 179.0
    doc["limits"] = {"excursion_deg": 180.0, "excursion_warn_deg": (excursion + 180.0) / 2.0}
    assert _row_9(doc)["status"] == "pass"
    doc["limits"] = {"excursion_deg": excursion * 0.5, "excursion_warn_deg": excursion * 0.25}
    assert _row_9(doc)["status"] == "fail"


JOINT_ROWS = ("moi_magnitude_change", "product_of_inertia", "moi_speed", "energy_dissipation")


def test_a_plan_with_compliant_joints_is_judged_on_the_dynamic_model() -> None:
    """The assessment of a plan with parts on springs and dampers runs the dynamic model too,
    and rows 4-6 and 8 read it: the excursion is the dynamic run's (recomputed here by an
    independent run), not the kinematic one's, which holds the parts rigid."""
    from tests.backend.api.test_simulations_dynamic import plan as jointed

    plan = Plan.model_validate(jointed())
    assert assess.compliant_joints(plan) == 2 and assess.damped_joints(plan) == 2
    runs = assess.prepared(plan)
    assert runs.dynamic is not None and runs.dynamic.model == "dynamic"
    out = assess.assess(runs)
    rows = {x["id"]: x for x in out["verdicts"]}
    p = simulation.prepare(plan, model="dynamic", perturbation=assess.PERTURBATION)
    dyn_peak = float(np.degrees(simulation.run(p).axis_deviation_rad).max())
    kin_peak = out["simulation"]["peak_excursion_deg"]
    assert abs(dyn_peak - kin_peak) > 1e-3  # the joints make a difference the test can see
    # the assessment integrates in segments of an eighth of an orbit: the same run to the
    # integrator's tolerance, 30 000 times closer than the kinematic run
    assert rows["moi_magnitude_change"]["value"] == pytest.approx(dyn_peak, rel=1e-6)
    assert out["dynamic"]["peak_excursion_deg"] == pytest.approx(dyn_peak, rel=1e-6)
    assert rows["energy_dissipation"]["status"] == "pass"
    assert rows["energy_dissipation"]["evidence"] == "both"
    assert "dynamic model" in rows["energy_dissipation"]["why"]
    assert set(out["dynamic"]["rows"]) == set(JOINT_ROWS)
    assert not set(out["simulation"]["rows"]) & set(JOINT_ROWS)
    assert out["unsimulated"] is None


def test_compliant_joints_the_dynamic_model_refuses_are_not_judged_after_the_assessment(
        ) -> None:
    """A part on a joint moved across its joint axis: the dynamic model refuses the plan, so
    rows 4-6 and 8 stay not yet judged, saying why — never judged on the kinematic run, which
    has no joints."""
    from tests.backend.api.test_simulations_dynamic import plan as jointed

    doc = jointed()
    doc["steps"][0]["actions"][0]["path_m"] = [[0, 0, 6.5], [1.0, 0, 6.5]]
    plan = Plan.model_validate(doc)
    runs = assess.prepared(plan)
    assert runs.dynamic is None and runs.unsimulated is not None
    assert "joint axis" in runs.unsimulated
    out = assess.assess(runs)
    rows = {x["id"]: x for x in out["verdicts"]}
    for k in JOINT_ROWS:
        if k == "product_of_inertia" and rows[k]["status"] == "fail":
            continue  # a static fail stays a fail
        assert rows[k]["status"] in ("not_judged", "warn"), k
        assert rows[k]["status"] != "pass"
        assert "refuses" in rows[k]["why"] and runs.unsimulated in rows[k]["why"], k
    assert out["verdict"] in ("not_judged", "fail")
    assert out["dynamic"] is None and out["unsimulated"] == runs.unsimulated


def test_the_plans_magnetic_control_is_simulated_by_the_assessment() -> None:
    """environment.control is run in the assessment: its excursion is that of a run with the
    control (recomputed independently), and differs from the uncontrolled one."""
    doc = copy.deepcopy(DEMO)
    doc["environment"] = {"epoch_utc": "2026-03-20T00:00:00Z", "atmosphere": {"model": "none"}}
    free = assess.prepared(Plan.model_validate(doc))
    doc["environment"]["control"] = {"law": "cross_product", "kp_n_m_rad": 1e3,
                                     "kd_n_m_s_rad": 1e6, "dipole_limit_A_m2": 1e5}
    plan = Plan.model_validate(doc)
    runs = assess.prepared(plan)
    assert runs.kinematic.control is not None and free.kinematic.control is None
    out = assess.assess(runs)
    c = doc["environment"]["control"]
    torques = ("gravity_gradient", "solar_pressure")  # DEMO's plate; no air, no dipole
    assert runs.kinematic.torques == torques
    p = simulation.prepare(plan, perturbation=assess.PERTURBATION, torques=torques,
                           t_end_s=runs.kinematic.t_end_s, control={
        "law": c["law"], "kp_n_m_rad": c["kp_n_m_rad"], "kd_n_m_s_rad": c["kd_n_m_s_rad"],
        "dipole_limit_A_m2": c["dipole_limit_A_m2"]})
    peak = float(np.degrees(simulation.run(p).axis_deviation_rad).max())
    free_peak = float(np.degrees(simulation.run(free.kinematic).axis_deviation_rad).max())
    assert out["simulation"]["peak_excursion_deg"] == pytest.approx(peak, rel=1e-6)
    assert abs(peak - free_peak) > 1e-3 * peak
