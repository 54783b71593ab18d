"""Static construction criteria of the paper's Table 2."""

import math

import numpy as np
import pytest
from orbitwright.physics.criteria import (
    BOUNDARY_BAND,
    EXCURSION_WARN_DEG,
    attitude_excursion,
    initial_offset,
    initial_rate,
    initial_rate_limits_rad_s,
    libration_offset_rad,
    moir_stable,
    on_boundary,
    rate_ratios,
    share_stable,
    verdict_json,
)
from orbitwright.physics.criteria_history import Simulated
from orbitwright.physics.stability import OFFSET_LIMIT_DEG, Assessment, assess
from scipy.spatial.transform import Rotation

from tests.backend.physics.helpers import OMEGA_1000_KM, ratios

OM = OMEGA_1000_KM
D = math.radians
LAGRANGE = np.diag([1.0e8, 1.2e8, 0.5e8])  # k = 0.7, 5/12, 0.4 (PHYSICS.md §8)


def history(*tensors: np.ndarray) -> Assessment:
    return assess(np.array(tensors), OM)


def near_pitch_boundary(delta: float) -> np.ndarray:
    """diag(1 + δ, 1.5, 1): I_x − I_z = δ, so k_pitch = δ/1.5, k_yaw ≈ 0.5: inside the
    Lagrange region for δ > 0, pitch-unstable for δ < 0."""
    return np.diag([1.0 + delta, 1.5, 1.0])


def hand_margin(delta: float) -> float:
    # the condition closest to failing is k_pitch = δ/1.5 on either side (for δ < 0 the
    # DeBra-Delp conditions fail by −k_roll ≈ −0.5, further)
    _, kp, _ = ratios(1.0 + delta, 1.5, 1.0)
    return kp


# -- moir_stable ----------------------------------------------------------------------------


def test_a_history_inside_lagrange_passes_with_its_smallest_margin() -> None:
    # margin min(k_pitch, k_yaw): min(5/12, 0.4) = 0.4, then min(0.5/1.3, 0.6) = 5/13
    v = moir_stable(history(LAGRANGE, np.diag([1.0e8, 1.3e8, 0.5e8])))
    assert v.status == "pass"
    assert v.value == pytest.approx(5.0 / 13.0, rel=1e-12)
    assert v.sample_index == 1


def test_one_unstable_sample_fails_the_history_and_is_pointed_at() -> None:
    divergent = np.diag([1.0e8, 0.6e8, 0.5e8])  # k_r = 0.1, k_y = −0.8: margin −k_r
    v = moir_stable(history(LAGRANGE, LAGRANGE, divergent, LAGRANGE))
    assert v.status == "fail"
    assert v.sample_index == 2
    assert v.value == pytest.approx(-0.1, rel=1e-12)


def test_ix_equal_iz_is_on_the_pitch_boundary_and_warns() -> None:
    v = moir_stable(history(LAGRANGE, near_pitch_boundary(0.0)))
    assert v.status == "warn"
    assert v.sample_index == 1
    assert v.value == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(("delta", "status"), [(1.4e-6, "warn"), (-1.4e-6, "warn"),
                                               (5.7e-6, "pass"), (-5.7e-6, "fail")])
def test_the_boundary_band_separates_warn_from_pass_and_fail(delta: float, status: str) -> None:
    expected = hand_margin(delta)
    # the cases sit on either side of the band: |margin| ≈ 0.93e-6 or 3.8e-6
    assert (abs(expected) <= BOUNDARY_BAND) == (status == "warn")
    v = moir_stable(history(near_pitch_boundary(delta)))
    assert v.status == status
    assert v.value == pytest.approx(expected, rel=1e-6)


def test_a_debra_delp_history_warns_because_dampers_destabilise_it() -> None:
    debra = np.diag([1.8095238, 0.9095238, 1.0]) * 1e7  # reference case 4
    v = moir_stable(history(LAGRANGE, debra, debra))
    assert v.status == "warn"
    assert v.sample_index == 1  # the first DeBra-Delp instant
    assert "damper" in v.explanation


# -- initial_offset -------------------------------------------------------------------------


def pitched_tensor(alpha_deg: float) -> np.ndarray:
    """The Lagrange tensor with its principal axes turned (actively) by α about y."""
    r = Rotation.from_rotvec([0.0, D(alpha_deg), 0.0]).as_matrix()
    return r @ LAGRANGE @ r.T


def test_offset_of_an_aligned_body_is_its_attitude() -> None:
    a = history(LAGRANGE)
    v = initial_offset(a, np.array([D(10.0), D(-80.0), D(30.0)]))
    assert v.status == "pass"
    assert v.value == pytest.approx(80.0, rel=1e-12)
    assert v.limit == 90.0


def test_a_roll_beyond_90_degrees_fails() -> None:
    v = initial_offset(history(LAGRANGE), np.array([D(95.0), 0.0, 0.0]))
    assert v.status == "fail"
    assert v.value == pytest.approx(95.0, rel=1e-12)


def test_a_pitch_beyond_90_degrees_fails_as_roll_and_yaw_of_180() -> None:
    v = initial_offset(history(LAGRANGE), np.array([0.0, D(100.0), 0.0]))
    assert v.status == "fail"
    assert v.value == pytest.approx(180.0, rel=1e-9)


def test_principal_axes_turned_by_alpha_add_alpha_to_the_pitch_offset() -> None:
    # principal axes turned by +α about y, body pitched by θ: the principal frame is at
    # pitch θ + α from LVLH (C_PL = Vᵀ C_BL = R2(α) R2(θ))
    a = history(pitched_tensor(30.0))
    np.testing.assert_allclose(libration_offset_rad(a, np.array([0.0, D(-70.0), 0.0])),
                               [0.0, D(-40.0), 0.0], atol=1e-12)
    assert initial_offset(a, np.array([0.0, D(-70.0), 0.0])).status == "pass"
    assert initial_offset(a, np.array([0.0, D(70.0), 0.0])).status == "fail"  # 100°
    # pitched back by α the principal axes line up with LVLH: no offset
    np.testing.assert_allclose(libration_offset_rad(a, np.array([0.0, D(-30.0), 0.0])),
                               [0.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_the_initial_offset_limit_is_90_degrees_exactly_on_every_axis(axis: int,
                                                                       sign: float) -> None:
    """Paper §II.B: under 90° passes, 90° and beyond fails (a pitch past 90° reads as roll
    and yaw of 180°, so pitch is tested below 90° and at 90° + ε)."""
    assert OFFSET_LIMIT_DEG == 90.0
    a = history(LAGRANGE)
    for deg, status in [(89.999, "pass"), (90.001, "fail")]:
        angles = np.zeros(3)
        angles[axis] = sign * D(deg)
        v = initial_offset(a, angles)
        assert v.status == status, (axis, sign, deg)
        assert v.limit == 90.0
        expected = 180.0 if (axis, status) == (1, "fail") else deg
        assert v.value == pytest.approx(expected, rel=1e-9)


# -- initial_rate ---------------------------------------------------------------------------


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_each_initial_rate_limit_is_exact_at_its_boundary(axis: int) -> None:
    """At 1 − 1e-9 of its limit a rate passes, at the limit and 1 + 1e-9 it fails; the limits
    are eqs. (11)-(12) (pitch with cos θ₀ at θ₀ = 20°)."""
    a = history(LAGRANGE)
    angles = np.array([0.0, D(20.0), 0.0])
    hand = OM * np.array([math.sqrt(4 * 0.7), math.sqrt(3 * 5.0 / 12.0) * math.cos(D(20.0)),
                          math.sqrt(0.4)])
    lim = initial_rate_limits_rad_s(a, angles, OM)
    np.testing.assert_allclose(lim, hand, rtol=1e-12)
    for factor, status in [(1.0 - 1e-9, "pass"), (1.0, "fail"), (1.0 + 1e-9, "fail")]:
        rates = np.zeros(3)
        rates[axis] = factor * lim[axis]
        assert initial_rate(a, angles, rates, OM).status == status, (axis, factor)
        np.testing.assert_allclose(rate_ratios(rates, lim)[axis], factor, rtol=1e-15)


def test_rate_ratios_are_zero_without_rate_and_infinite_against_a_zero_limit() -> None:
    got = rate_ratios(np.array([0.0, -2.0, 1.0]), np.array([0.0, 4.0, 0.0]))
    assert got[0] == 0.0 and got[1] == 0.5 and math.isinf(got[2])


def test_pitch_rate_limit_uses_the_exact_bound_with_the_initial_pitch() -> None:
    a = history(LAGRANGE)
    theta0 = D(60.0)
    bound = OM * math.sqrt(3 * 5.0 / 12.0) * 0.5  # Ω√(3k_p)|cos 60°|
    ok = initial_rate(a, np.array([0.0, theta0, 0.0]), np.array([0.0, 0.98 * bound, 0.0]), OM)
    bad = initial_rate(a, np.array([0.0, theta0, 0.0]), np.array([0.0, 1.02 * bound, 0.0]), OM)
    assert ok.status == "pass" and bad.status == "fail"
    assert ok.limit == pytest.approx(math.degrees(bound), rel=1e-12)
    assert bad.value == pytest.approx(math.degrees(1.02 * bound), rel=1e-12)
    # the same rate is within eq. (11) at θ0 = 0: the cos θ0 factor decides
    assert initial_rate(a, np.zeros(3), np.array([0.0, 1.02 * bound, 0.0]), OM).status == "pass"


@pytest.mark.parametrize(("axis", "limit"), [(0, OM * math.sqrt(4 * 0.7)),
                                             (2, OM * math.sqrt(0.4))])
def test_roll_and_yaw_limits_are_the_paper_eq_12_estimates(axis: int, limit: float) -> None:
    a = history(LAGRANGE)
    rates = np.zeros(3)
    rates[axis] = 1.01 * limit
    v = initial_rate(a, np.zeros(3), rates, OM)
    assert v.status == "fail"
    assert v.limit == pytest.approx(math.degrees(limit), rel=1e-12)
    rates[axis] = -0.99 * limit  # the sign of the rate does not matter
    assert initial_rate(a, np.zeros(3), rates, OM).status == "pass"


def test_the_axis_closest_to_its_limit_is_reported() -> None:
    a = history(LAGRANGE)
    lim = np.array([math.sqrt(2.8), math.sqrt(1.25), math.sqrt(0.4)]) * OM
    v = initial_rate(a, np.zeros(3), np.array([0.5, 0.2, 0.9]) * lim, OM)
    assert v.status == "pass"
    assert v.value == pytest.approx(math.degrees(0.9 * lim[2]), rel=1e-12)


def test_no_initial_rate_passes() -> None:
    assert initial_rate(history(LAGRANGE), np.zeros(3), np.zeros(3), OM).status == "pass"


def test_any_rate_about_an_axis_without_restoring_torque_fails() -> None:
    a = history(np.diag([1.0e8, 0.6e8, 0.5e8]))  # k_yaw < 0: no yaw restoring torque
    assert initial_rate(a, np.zeros(3), np.array([0.0, 0.0, 1e-9]), OM).status == "fail"


# -- share_stable ---------------------------------------------------------------------------


def test_a_linear_margin_crossing_gives_the_exact_crossing_share() -> None:
    # margin 1 − 0.4 t on step 0 over 0…10 s leaves the stable side (margin > BOUNDARY_BAND)
    # at t = (1 − band)/0.4 s: share (1 − band)/4, i.e. 0.25 less 2.5e-7
    t = np.concatenate([[0.0], np.linspace(0.0, 10.0, 5)])
    step = np.array([-1, 0, 0, 0, 0, 0])
    margin = np.concatenate([[1.0], 1.0 - 0.4 * t[1:]])
    overall, per_step = share_stable(t, step, margin)
    expected = (1.0 - BOUNDARY_BAND) / 0.4 / 10.0
    assert overall == pytest.approx(expected, rel=1e-12)
    assert per_step == {0: pytest.approx(expected, rel=1e-12)}


def test_share_is_weighted_by_step_duration_and_rising_crossings_count() -> None:
    # step 0: 0…4 s margin −1 → +3 (stable after t = 1 + band): 3 − band s of 4
    # step 1: zero duration, stable   step 2: 4…10 s unstable throughout
    t = np.array([0.0, 0.0, 4.0, 4.0, 4.0, 10.0])
    step = np.array([-1, 0, 0, 1, 2, 2])
    margin = np.array([-1.0, -1.0, 3.0, 0.5, -0.2, -0.1])
    overall, per_step = share_stable(t, step, margin)
    assert per_step[0] == pytest.approx((3.0 - BOUNDARY_BAND) / 4.0, rel=1e-12)
    assert per_step[1] == 1.0
    assert per_step[2] == 0.0
    assert overall == pytest.approx((3.0 - BOUNDARY_BAND) / 10.0, rel=1e-12)


def test_an_instant_on_a_boundary_does_not_count_as_stable() -> None:
    t = np.array([0.0, 0.0, 5.0, 5.0, 8.0])
    step = np.array([-1, 0, 0, 1, 1])
    margin = np.array([0.0, 0.0, 0.0, 0.5 * BOUNDARY_BAND, 0.5 * BOUNDARY_BAND])
    overall, per_step = share_stable(t, step, margin)
    assert overall == 0.0
    assert per_step == {0: 0.0, 1: 0.0}


def test_attitude_excursion_warns_from_60_degrees_exactly() -> None:
    assert EXCURSION_WARN_DEG == 60.0
    assert attitude_excursion(np.radians([0.0, 60.0 - 1e-9])).status == "pass"
    assert attitude_excursion(np.radians([0.0, 60.0 + 1e-9])).status == "warn"


def test_on_boundary_is_the_closed_band_about_zero() -> None:
    eps = 1e-3 * BOUNDARY_BAND
    got = on_boundary(np.array([-BOUNDARY_BAND - eps, -BOUNDARY_BAND, 0.0, BOUNDARY_BAND,
                                BOUNDARY_BAND + eps]))
    np.testing.assert_array_equal(got, [False, True, True, True, False])
    assert BOUNDARY_BAND == 1e-6


def test_attitude_excursion_passes_warns_and_fails_at_the_stated_angles() -> None:
    calm = attitude_excursion(np.radians([0.0, 10.0, 30.0, 5.0]))
    assert calm.status == "pass" and abs(calm.value - 30.0) < 1e-12 and calm.sample_index == 2
    near = attitude_excursion(np.radians([0.0, EXCURSION_WARN_DEG + 1.0]))
    assert near.status == "warn"
    tumble = attitude_excursion(np.radians([0.0, 45.0, 90.0, 170.0, 10.0]))
    assert tumble.status == "fail" and tumble.sample_index == 3 and tumble.limit == 90.0


def test_instant_status_applies_the_moir_rule_to_every_instant() -> None:
    from orbitwright.physics.criteria import BOUNDARY_BAND, instant_status
    from orbitwright.physics.stability import assess

    inertia = np.array([
        np.diag([1.0e8, 1.2e8, 0.5e8]),  # Lagrange, margin 0.4: pass
        np.diag([1.0e8, 0.6e8, 0.5e8]),  # roll-yaw divergent: fail
        np.diag([2.0, 2.0, 1.0]),  # k_yaw exactly 0, on a boundary: warn
        np.diag([1.8095238, 0.9095238, 1.0]),  # DeBra-Delp: warn (a damper destabilises it)
    ])
    a = assess(inertia, 1e-3)
    assert abs(a.margin[2]) <= BOUNDARY_BAND
    assert instant_status(a) == ["pass", "fail", "warn", "warn"]


def test_verdict_json_reports_the_step_and_time_of_the_verdicts_sample() -> None:
    v = moir_stable(history(LAGRANGE, LAGRANGE, np.diag([1.0e8, 0.6e8, 0.5e8])))
    got = verdict_json(v, np.array([0.0, 5.0, 12.5]), np.array([-1, 0, 1]))
    assert got == {"criterion": "moir_stable", "title": v.title, "status": "fail",
                   "value": v.value, "limit": 0.0, "unit": "inertia ratio", "step_index": 1,
                   "t_s": 12.5, "explanation": v.explanation}
    assert type(got["step_index"]) is int and type(got["t_s"]) is float


def _simulated(peak_deg: float) -> Simulated:
    t = np.linspace(0.0, 300.0, 7)
    dev = np.radians(np.array([0.0, 1.0, peak_deg, 2.0, 1.0, 0.5, 0.0]))
    return Simulated(t, np.array([-1, 0, 0, 1, 1, 1, 1]), dev, dev, "a test run")


def test_disturbance_row_control_required_above_gg_and_judged_by_the_simulation() -> None:
    """Row 9: below GG the simulated excursion decides; above GG a plan without control
    fails whatever the simulation shows, and a plan with one is judged on its simulation
    (pass, warn, fail across the excursion limits)."""
    from orbitwright.physics import criteria as cr

    lim = cr.Limits()
    steps, t = np.array([-1, 0, 1]), np.array([0.0, 100.0, 250.0])
    dipole = np.array([1.0, 2.0, 3.0])
    below = cr.disturbance_row(steps, t, np.array([0.5, 0.999, 0.2]), dipole, "scope.", lim,
                               _simulated(10.0), controlled=False)
    assert below.status == "pass" and below.value == 0.999 and below.limit == 1.0
    assert below.worst_step == 0 and below.worst_t_s == 100.0 and below.row == 9
    assert below.why.endswith("scope.") and below.evidence == "both"
    pumped = cr.disturbance_row(steps, t, np.array([0.5, 0.999, 0.2]), dipole, "scope.", lim,
                                _simulated(95.0), controlled=False)
    assert pumped.status == "fail"
    above = np.array([0.5, 0.2, 1.001])
    bare = cr.disturbance_row(steps, t, above, dipole, "scope.", lim, _simulated(10.0),
                              controlled=False)
    assert bare.status == "fail" and bare.worst_step == 1 and bare.worst_t_s == 250.0
    assert "control torque is required" in bare.why and "3 A·m²" in bare.why
    assert "states none" in bare.why
    for peak, status in ((59.9, "pass"), (60.01, "warn"), (89.9, "warn"), (90.01, "fail")):
        row = cr.disturbance_row(steps, t, above, dipole, "scope.", lim, _simulated(peak),
                                 controlled=True)
        assert row.status == status, (peak, row.why)
        assert "control is applied" in row.why and "a test run" in row.why
    assert cr.disturbance(None).status == "not_judged"


def test_resonance_build_up_is_the_first_peak_of_the_forced_beat() -> None:
    """resonance_build_up_s against the undamped pitch oscillator forced at the orbit rate,
    integrated from rest (scipy): its largest |θ| over two build-up times falls within a
    quarter orbit of the build-up time, where it is about twice eq. (26)'s steady amplitude."""
    from orbitwright.physics.criteria import resonance_build_up_s
    from scipy.integrate import solve_ivp

    for k in (0.21, 0.30, 0.32):
        wn = OM * math.sqrt(3.0 * k)
        build = resonance_build_up_s(k, OM)
        sol = solve_ivp(lambda _t, y, wn=wn: [y[1], -wn * wn * y[0] + math.sin(OM * _t)],
                        (0.0, 2.0 * build), [0.0, 0.0], rtol=1e-10, atol=1e-14,
                        dense_output=True, max_step=2.0 * math.pi / OM / 50.0)
        ts = np.linspace(0.0, 2.0 * build, 20001)
        theta = np.abs(sol.sol(ts)[0])
        period = 2.0 * math.pi / OM
        assert abs(ts[int(np.argmax(theta))] - build) < 0.25 * period + 0.02 * build
        steady = 1.0 / abs(wn * wn - OM * OM)
        assert theta.max() == pytest.approx(2.0 * steady * (OM / wn + 1.0) / 2.0, rel=0.05)
    assert resonance_build_up_s(1.0 / 3.0, OM) == math.inf
    assert resonance_build_up_s(-0.1, OM) == math.inf
