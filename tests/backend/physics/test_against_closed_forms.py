"""Closed forms worth pinning: the SPS2000-like prism (PHYSICS.md §3, §9), planar bodies, a
hollow cube, and the exact pitch bound against a nonlinear integration (PHYSICS.md §4)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from orbitwright.physics.criteria import moir_stable
from orbitwright.physics.mass_properties import (
    PointMass,
    Rod,
    axes_with_normal,
    composite,
    plate,
)
from orbitwright.physics.stability import Mode, Region, assess, pitch_rate_bound_rad_s
from scipy.integrate import solve_ivp

from tests.backend.physics.helpers import OMEGA_1000_KM, PROPERTY

OM = OMEGA_1000_KM


def prism_faces(side: float, length: float, face_mass: float,
                antenna_extra: float = 0.0) -> list:  # type: ignore[type-arg]
    """Equilateral triangular prism of three thin uniform faces (plates side × length), axis
    along y (pitch). The antenna face is the Earth-facing one (normal +z, at z = +d); the
    other two faces meet at the apex, 2d above the centroid (−z); d = side/(2√3)."""
    d = side / (2.0 * math.sqrt(3.0))
    faces = []
    for k in range(3):
        ang = math.radians(90.0 + 120.0 * k)  # outward normals at 90°, 210°, 330° in x-z
        n = np.array([math.cos(ang), 0.0, math.sin(ang)])
        edge = np.cross([0.0, 1.0, 0.0], n)  # across the face, in the section plane
        axes = np.column_stack([edge, [0.0, 1.0, 0.0], n])
        m = face_mass + (antenna_extra if k == 0 else 0.0)
        faces.append(plate(m, d * n, [side, length], axes))
    return faces


@pytest.mark.parametrize(("aspect", "status"), [
    (0.4, "warn"), (0.8, "warn"),  # k > 0: on the Lagrange wedge's pitch edge
    (1.1, "warn"),  # k = −0.095: on the DeBra-Delp sliver's pitch edge (corner at −0.146)
    (1.5, "fail"), (3.0, "fail"),  # k < −0.146: roll-yaw oscillatory, no stable side
])
def test_uniform_prism_along_pitch_has_ix_equal_iz_and_the_length_rule_ratios(
    aspect: float, status: str
) -> None:
    side = 300.0
    length = aspect * side
    c = composite(prism_faces(side, length, 1.0e5))
    j = c.inertia_kg_m2
    assert abs(j[0, 0] - j[2, 2]) <= 1e-12 * j[0, 0]  # Ix = Iz (PHYSICS.md §3)
    # three thin faces: the section's second moment per unit mass about an in-plane axis is
    # s = side²/12 exactly, so k_roll = k_yaw = (s − L²/12)/(s + L²/12)
    s, ll = side**2 / 12.0, length**2 / 12.0
    a = assess(j[None], OM)
    expected = (s - ll) / (s + ll)
    assert a.k_roll[0] == pytest.approx(expected, abs=1e-12)
    assert a.k_yaw[0] == pytest.approx(expected, abs=1e-12)
    assert a.k_pitch[0] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(a.principal_axis_offset_rad[0], 0.0, atol=1e-12)
    # exactly on the pitch boundary: a warning where the other side is stable, else a failure
    # (a long prism, L > side, is roll-yaw unstable: the paper's final-configuration rule)
    assert moir_stable(a).status == status
    if status == "fail":
        assert a.failing_modes[0] & Mode.ROLL_YAW_OSCILLATORY


def test_a_mass_at_the_apex_of_the_prism_makes_ix_exceed_iz_by_mu_times_4d2() -> None:
    side, length, face, extra = 300.0, 200.0, 1.0e5, 2.0e4
    d = side / (2.0 * math.sqrt(3.0))
    bodies = [*prism_faces(side, length, face), PointMass(extra, np.array([0.0, 0.0, -2 * d]))]
    j = composite(bodies).inertia_kg_m2
    mu = 3 * face * extra / (3 * face + extra)
    assert j[0, 0] - j[2, 2] == pytest.approx(mu * 4 * d * d, rel=1e-9)
    iy = 3 * face * side**2 / 6.0 + mu * 4 * d * d  # faces: 2s per unit mass, s = side²/12
    a = assess(j[None], OM)
    assert a.k_pitch[0] == pytest.approx(mu * 4 * d * d / iy, rel=1e-9)
    assert not a.failing_modes[0] & Mode.PITCH


def test_a_heavier_antenna_face_makes_ix_less_than_iz_pitch_unstable() -> None:
    # extra δ on the Earth face: I_x − I_z = μ'd² − δ side²/12 = −(side²/12) δ²/(3m + δ)
    side, length, face, extra = 300.0, 200.0, 1.0e5, 5.0e4
    j = composite(prism_faces(side, length, face, antenna_extra=extra)).inertia_kg_m2
    expected = -(side**2 / 12.0) * extra**2 / (3 * face + extra)
    assert j[0, 0] - j[2, 2] == pytest.approx(expected, rel=1e-9)
    a = assess(j[None], OM)
    assert a.failing_modes[0] & Mode.PITCH
    assert moir_stable(a).status == "fail"


def test_a_hollow_cube_of_six_plates_has_5_m_s2_over_18_and_is_not_stable() -> None:
    m, side = 60.0, 2.0
    faces = [plate(m / 6, sign * side / 2 * n, [side, side], axes_with_normal(sign * n))
             for n in np.eye(3) for sign in (-1.0, 1.0)]
    c = composite(faces)
    np.testing.assert_allclose(c.inertia_kg_m2, 5 * m * side**2 / 18 * np.eye(3), rtol=0,
                               atol=1e-12 * m * side**2)
    a = assess(c.inertia_kg_m2[None], OM)
    # a sphere-like body has every k = 0: on every boundary, not stable (PHYSICS.md §10)
    np.testing.assert_allclose([a.k_roll[0], a.k_pitch[0], a.k_yaw[0]], 0.0, atol=1e-12)
    assert a.region[0] == Region.UNSTABLE


planar_points = st.lists(
    st.tuples(st.floats(min_value=0.1, max_value=10.0), st.floats(min_value=-5.0, max_value=5.0),
              st.floats(min_value=-5.0, max_value=5.0)),
    min_size=3, max_size=8,
)


def planar_body(points: list[tuple[float, float, float]], plane: tuple[int, int]) -> np.ndarray:
    bodies = []
    for m, u, v in points:
        p = np.zeros(3)
        p[plane[0]], p[plane[1]] = u, v
        bodies.append(PointMass(m, p))
    return composite(bodies).inertia_kg_m2


@PROPERTY
@given(points=planar_points)
def test_a_body_flat_in_the_orbit_plane_has_k_roll_and_k_yaw_of_one(
    points: list[tuple[float, float, float]],
) -> None:
    # x-z plane: I_y = I_x + I_z, so (I_y − I_z)/I_x = (I_y − I_x)/I_z = 1; pitch alone decides
    j = planar_body(points, (0, 2))
    w = np.linalg.eigvalsh(j)
    assume(w[0] > 1e-6 * w[2])  # not a line
    a = assess(j[None], OM)
    assert a.k_roll[0] == pytest.approx(1.0, abs=1e-9)
    assert a.k_yaw[0] == pytest.approx(1.0, abs=1e-9)
    assume(abs(a.k_pitch[0]) > 1e-9)
    assert bool(a.failing_modes[0] & Mode.PITCH) == (a.principal_moments_kg_m2[0, 0]
                                                     < a.principal_moments_kg_m2[0, 2])
    # the margin is k_pitch, not a map distance to the corner (1, 1) where the map folds
    # every planar frame (the reason for the margin's definition)
    if a.k_pitch[0] > 0:
        assert a.margin[0] == pytest.approx(a.k_pitch[0], rel=1e-9)
        assert a.region[0] == Region.LAGRANGE


@PROPERTY
@given(points=planar_points)
def test_a_body_flat_in_the_y_z_plane_has_k_yaw_minus_one_and_k_pitch_one(
    points: list[tuple[float, float, float]],
) -> None:
    j = planar_body(points, (1, 2))
    w = np.linalg.eigvalsh(j)
    assume(w[0] > 1e-6 * w[2])
    a = assess(j[None], OM)
    assert a.k_yaw[0] == pytest.approx(-1.0, abs=1e-9)
    assert a.k_pitch[0] == pytest.approx(1.0, abs=1e-9)
    iy, iz = a.principal_moments_kg_m2[0, 1], a.principal_moments_kg_m2[0, 2]
    assert a.k_roll[0] == pytest.approx((iy - iz) / (iy + iz), abs=1e-9)


@PROPERTY
@given(points=planar_points)
def test_a_body_flat_in_the_local_horizontal_plane_is_always_pitch_unstable(
    points: list[tuple[float, float, float]],
) -> None:
    # x-y plane (a flat structure facing the Earth): I_z = I_x + I_y, k_roll = k_pitch = −1
    j = planar_body(points, (0, 1))
    w = np.linalg.eigvalsh(j)
    assume(w[0] > 1e-6 * w[2])
    a = assess(j[None], OM)
    assert a.k_roll[0] == pytest.approx(-1.0, abs=1e-9)
    assert a.k_pitch[0] == pytest.approx(-1.0, abs=1e-9)
    assert a.failing_modes[0] & Mode.PITCH
    assert a.region[0] == Region.UNSTABLE


def test_a_flat_cross_in_the_y_z_plane_can_sit_in_the_debra_delp_sliver() -> None:
    # rods along z (length L, mass m) and y (length l, mass m'), crossing at their centres:
    # k_yaw = −1, k_roll = (mL² − m'l²)/(mL² + m'l²); with mL²/(m'l²) = 0.96/1.04 it is −0.04,
    # inside DeBra-Delp where 1 + 2k_roll > 4√(−k_roll) (0.92 > 0.8)
    m_z, m_y, l_z = 96.0, 104.0, 10.0
    j = composite([Rod(m_z, np.array([0.0, 0.0, -l_z / 2]), np.array([0.0, 0.0, l_z / 2])),
                   Rod(m_y, np.array([0.0, -l_z / 2, 0.0]), np.array([0.0, l_z / 2, 0.0]))]
                  ).inertia_kg_m2
    a = assess(j[None], OM)
    assert a.k_roll[0] == pytest.approx(-0.04, abs=1e-12)
    assert a.k_yaw[0] == pytest.approx(-1.0, abs=1e-12)
    assert a.region[0] == Region.DEBRA_DELP
    assert moir_stable(a).status == "warn"


# -- the exact pitch bound against the nonlinear planar pitch equation -----------------------


def max_pitch_excursion(theta0: float, rate0: float, kp: float, t_end: float) -> float:
    """Integrate θ'' = −(3/2)Ω²k_p sin 2θ (paper eq. 8 corrected, Ω = 1) and return max|θ|,
    stopping once |θ| reaches 90°."""
    def rhs(_t: float, y: np.ndarray) -> list[float]:
        return [y[1], -1.5 * kp * math.sin(2.0 * y[0])]

    def over(_t: float, y: np.ndarray) -> float:
        return abs(y[0]) - math.pi / 2

    over.terminal = True  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, t_end), [theta0, rate0], method="DOP853", rtol=1e-10,
                    atol=1e-12, events=over, max_step=0.5)
    return float(np.max(np.abs(sol.y[0])))


@pytest.mark.parametrize(("theta0_deg", "factor", "bounded"), [
    (40.0, 0.98, True), (40.0, 1.02, False), (0.0, 0.98, True), (0.0, 1.02, False),
    (-60.0, 0.98, True), (-60.0, 1.02, False),
])
def test_exact_pitch_bound_separates_libration_from_tumbling(theta0_deg: float, factor: float,
                                                             bounded: bool) -> None:
    # PHYSICS.md §4: 0.98 of the bound at θ0 = 40° stays bounded, 1.02 tumbles
    kp = 5.0 / 12.0
    theta0 = math.radians(theta0_deg)
    rate0 = factor * float(pitch_rate_bound_rad_s(kp, theta0, 1.0))
    excursion = max_pitch_excursion(theta0, rate0, kp, t_end=60.0)  # ≈ 10 orbits
    assert (excursion < math.pi / 2) == bounded
