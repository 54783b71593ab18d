"""The bundled SPS2000 presets assessed (POST /api/v1/assess's service, assess.assess): the
flagship passes every row of Table 2 that a plan without compliant joints can pass, with its
environment's torques and its control simulated; the fast variant fails the rows it fails;
the flagship's control is the one the advice finds. One assessment per preset, shared."""

from __future__ import annotations

import copy
import json
from typing import Any

import numpy as np
import pytest
from orbitwright import advice, assess, simulation
from orbitwright.plan import presets, sps2000
from orbitwright.plan.schema import Plan

ROWS_1_TO_9 = ("mass_distribution", "initial_offset", "initial_rate", "moi_magnitude_change",
               "product_of_inertia", "moi_speed", "local_momentum", "disturbance",
               "ktc_warning", "forced_resonance")


def _doc(name: str) -> dict[str, Any]:
    return json.loads(json.dumps(presets.load_preset(name).model_dump(mode="json")))


@pytest.fixture(scope="module")
def flagship() -> tuple[assess.Runs, dict[str, Any]]:
    runs = assess.prepared(Plan.model_validate(_doc(sps2000.RECOMMENDED)))
    return runs, assess.assess(runs)


@pytest.fixture(scope="module")
def fast() -> dict[str, Any]:
    return assess.assess(assess.prepared(Plan.model_validate(_doc(sps2000.COUNTER_EXAMPLE))))


def _rows(out: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {r["id"]: r for r in out["verdicts"]}


def test_the_flagship_passes_every_row_but_the_damper_when_simulated(
        flagship: tuple[assess.Runs, dict[str, Any]]) -> None:
    """Rows 1-9 and the two warnings pass, judged with the simulation where they need one;
    row 8 warns (no damper: the dynamic model cannot drive the deployments yet), so the
    plan's verdict is warn, never fail and never not judged."""
    _, out = flagship
    rows = _rows(out)
    for rid in ROWS_1_TO_9:
        assert rows[rid]["status"] == "pass", (rid, rows[rid]["why"])
    for rid in ("moi_magnitude_change", "product_of_inertia", "disturbance",
                "forced_resonance"):
        assert rows[rid]["evidence"] == "both", rid
    assert rows["moi_speed"]["evidence"] == "simulated"
    assert rows["energy_dissipation"]["status"] == "warn"
    assert "no joint of the plan carries a damper" in rows["energy_dissipation"]["why"]
    assert out["verdict"] == "warn"
    assert rows["disturbance"]["value"] > 1.0  # control required (Table 2 row 9) ...
    assert "control is applied" in rows["disturbance"]["why"]  # ... and shown to hold
    assert out["simulation"]["peak_excursion_deg"] < 60.0


def test_the_flagships_runs_have_its_environment_and_control_on(
        flagship: tuple[assess.Runs, dict[str, Any]]) -> None:
    """The assessment's run applies solar pressure, drag and the plan's control (said in the
    evidence), and its excursion is that of an independent run with those torques, and not
    that of the run with gravity gradient alone."""
    runs, out = flagship
    p = runs.kinematic
    assert p.torques == ("gravity_gradient", "solar_pressure", "aerodynamic")
    assert p.control is not None and p.control.law == "paper_pitch"
    why = _rows(out)["moi_magnitude_change"]["why"]
    assert "solar pressure, drag" in why and "paper_pitch magnetic control" in why
    plan = runs.plan
    c = sps2000.FLAGSHIP_CONTROL
    kw: dict[str, Any] = {"perturbation": assess.PERTURBATION, "t_end_s": p.t_end_s}
    control = simulation.Control(str(c["law"]), float(c["kp_n_m_rad"]),  # type: ignore[arg-type]
                                 float(c["kd_n_m_s_rad"]), float(c["dipole_limit_A_m2"]))
    on = simulation.prepare(plan, torques=("gravity_gradient", "solar_pressure",
                                           "aerodynamic"), control=control, **kw)
    bare = simulation.prepare(plan, **kw)
    peak_on = float(np.degrees(simulation.run(on).axis_deviation_rad).max())
    peak_bare = float(np.degrees(simulation.run(bare).axis_deviation_rad).max())
    assert out["simulation"]["peak_excursion_deg"] == pytest.approx(peak_on, rel=1e-6)
    assert abs(peak_on - peak_bare) > 1e-3


def test_the_fast_variant_fails_the_rows_it_fails(fast: dict[str, Any]) -> None:
    """At the default speeds C1 swings the attitude and the structure tumbles after the
    flights: rows 4 and 5 fail on the simulation, row 6 warns; without an environment row 9
    is not judged."""
    rows = _rows(fast)
    assert fast["verdict"] == "fail"
    assert rows["moi_magnitude_change"]["status"] == "fail"
    assert rows["moi_magnitude_change"]["value"] > 170.0
    assert rows["product_of_inertia"]["status"] == "fail"
    assert rows["moi_speed"]["status"] == "warn"
    assert rows["disturbance"]["status"] == "not_judged"
    for rid in ("mass_distribution", "initial_offset", "initial_rate", "local_momentum"):
        assert rows[rid]["status"] == "pass", rid


def test_the_flagships_control_is_the_one_the_advice_finds() -> None:
    """FLAGSHIP_CONTROL is the advice's answer for the flagship without it (gains to four
    digits, the dipole limit rounded up by at most 5 %): nothing is tuned by hand."""
    doc = _doc(sps2000.RECOMMENDED)
    doc = copy.deepcopy(doc)
    del doc["environment"]["control"]
    runner = advice.Runner(advice.Settings(perturbation=assess.PERTURBATION))
    found = advice.smallest_dipole(runner, doc)
    c = sps2000.FLAGSHIP_CONTROL
    assert found["law"] == c["law"]
    assert found["kp_n_m_rad"] == pytest.approx(c["kp_n_m_rad"], rel=1e-3)
    assert found["kd_n_m_s_rad"] == pytest.approx(c["kd_n_m_s_rad"], rel=1e-3)
    limit = float(c["dipole_limit_A_m2"])
    assert found["dipole_limit_A_m2"] <= limit <= 1.05 * found["dipole_limit_A_m2"]
    assert found["plan"]["environment"]["control"]["dipole_limit_A_m2"] == \
        found["dipole_limit_A_m2"]
