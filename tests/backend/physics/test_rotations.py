"""DCMs, 3-2-1 Euler angles, quaternions and axis-angle rotations (PHYSICS.md §1)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from orbitwright.physics.rotations import (
    dcm_from_euler321,
    dcm_from_quaternion,
    euler321_from_dcm,
    quaternion_from_dcm,
    rotation_matrix,
    skew,
)
from scipy.spatial.transform import Rotation

from tests.backend.physics.helpers import PROPERTY, frame_rotation, rotations, vectors

DEG = math.pi / 180.0
roll_yaw_angles = st.floats(min_value=-179.0 * DEG, max_value=179.0 * DEG)
pitch_angles = st.floats(min_value=-89.0 * DEG, max_value=89.0 * DEG)


# -- 3-2-1 direction cosine matrix ----------------------------------------------------------


@pytest.mark.parametrize(
    ("roll", "pitch", "yaw"),
    [(0.1, -0.4, 2.0), (-1.2, 0.7, -0.3), (3.0, 1.5, -3.1), (0.0, 0.0, 0.0)],
)
def test_dcm_321_is_R1_roll_times_R2_pitch_times_R3_yaw(roll: float, pitch: float,
                                                        yaw: float) -> None:
    expected = frame_rotation(1, roll) @ frame_rotation(2, pitch) @ frame_rotation(3, yaw)
    got = dcm_from_euler321([roll, pitch, yaw])
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15)


def test_dcm_321_of_a_pure_pitch_is_the_textbook_frame_rotation_about_y() -> None:
    t = 0.3
    c, s = math.cos(t), math.sin(t)
    expected = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    np.testing.assert_allclose(dcm_from_euler321([0.0, t, 0.0]), expected, atol=1e-16)


@PROPERTY
@given(roll=roll_yaw_angles, pitch=pitch_angles, yaw=roll_yaw_angles)
def test_dcm_321_agrees_with_scipy_intrinsic_zyx(roll: float, pitch: float, yaw: float) -> None:
    # scipy: intrinsic z-y'-x'' active rotation R; the frame DCM C_BA is its transpose.
    active = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    np.testing.assert_allclose(dcm_from_euler321([roll, pitch, yaw]), active.T, atol=1e-14)


def test_dcm_321_accepts_a_batch_of_angles() -> None:
    angles = np.array([[0.1, 0.2, 0.3], [-0.5, 0.4, 1.0]])
    got = dcm_from_euler321(angles)
    assert got.shape == (2, 3, 3)
    for k in range(2):
        r, p, y = angles[k]
        expected = frame_rotation(1, r) @ frame_rotation(2, p) @ frame_rotation(3, y)
        np.testing.assert_allclose(got[k], expected, atol=1e-15)


@PROPERTY
@given(roll=roll_yaw_angles, pitch=pitch_angles, yaw=roll_yaw_angles)
def test_euler_321_round_trip_through_the_dcm(roll: float, pitch: float, yaw: float) -> None:
    back = euler321_from_dcm(dcm_from_euler321([roll, pitch, yaw]))
    # pitch within ±89°: no gimbal lock, the angles come back to 1e-12 rad
    np.testing.assert_allclose(back, [roll, pitch, yaw], rtol=0, atol=1e-12)


def test_euler_321_of_a_pitch_beyond_90_degrees_is_folded_back_with_roll_and_yaw_180() -> None:
    # the same attitude as pitch 100°: pitch 80°, roll 180°, yaw 180°
    r, p, y = euler321_from_dcm(dcm_from_euler321([0.0, 100.0 * DEG, 0.0]))
    assert p == pytest.approx(80.0 * DEG, abs=1e-12)
    assert abs(r) == pytest.approx(math.pi, abs=1e-12)
    assert abs(y) == pytest.approx(math.pi, abs=1e-12)


# -- quaternions ----------------------------------------------------------------------------


@PROPERTY
@given(r=rotations())
def test_quaternion_from_dcm_round_trips_to_the_same_dcm(r: np.ndarray) -> None:
    c = r.T
    q = quaternion_from_dcm(c)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-14)
    assert q[0] >= 0.0
    np.testing.assert_allclose(dcm_from_quaternion(q), c, atol=1e-13)


@PROPERTY
@given(q=st.tuples(*[st.floats(min_value=-1.0, max_value=1.0)] * 4))
def test_dcm_from_quaternion_is_orthonormal_and_inverts_back_to_plus_or_minus_q(
    q: tuple[float, float, float, float],
) -> None:
    qq = np.array(q)
    assume(np.linalg.norm(qq) > 1e-3)
    qq = qq / np.linalg.norm(qq)
    c = dcm_from_quaternion(qq)
    np.testing.assert_allclose(c @ c.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(c) == pytest.approx(1.0, abs=1e-13)
    back = quaternion_from_dcm(c)
    sign = 1.0 if qq[0] >= 0 else -1.0
    if abs(qq[0]) < 1e-12:  # q and −q both have q0 = 0: either is right
        sign = float(np.sign(back @ qq))
    np.testing.assert_allclose(back, sign * qq, atol=1e-12)


@PROPERTY
@given(q=st.tuples(*[st.floats(min_value=-1.0, max_value=1.0)] * 4))
def test_dcm_from_quaternion_is_the_transpose_of_scipys_active_rotation(
    q: tuple[float, float, float, float],
) -> None:
    qq = np.array(q)
    assume(np.linalg.norm(qq) > 1e-3)
    qq = qq / np.linalg.norm(qq)
    # scipy is scalar-last and active; the attitude matrix A(q) of Markley is the frame DCM
    active = Rotation.from_quat([qq[1], qq[2], qq[3], qq[0]]).as_matrix()
    np.testing.assert_allclose(dcm_from_quaternion(qq), active.T, atol=1e-14)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_quaternion_from_dcm_handles_half_turns_about_each_axis(axis: int) -> None:
    # trace = -1: the q0 branch is useless, the largest-diagonal branch must be used
    c = frame_rotation(axis + 1, math.pi)
    q = quaternion_from_dcm(c)
    expected = np.zeros(4)
    expected[axis + 1] = 1.0
    np.testing.assert_allclose(np.abs(q), expected, atol=1e-15)
    np.testing.assert_allclose(dcm_from_quaternion(q), c, atol=1e-15)


def test_quaternion_from_dcm_accepts_a_batch() -> None:
    cs = np.stack([frame_rotation(1, 0.3), frame_rotation(2, 2.9), frame_rotation(3, -1.0)])
    q = quaternion_from_dcm(cs)
    assert q.shape == (3, 4)
    np.testing.assert_allclose(dcm_from_quaternion(q), cs, atol=1e-14)


def test_quaternion_of_a_small_frame_rotation_about_z_is_cos_half_and_sin_half() -> None:
    # C = R3(a) is the frame turned by +a about z: q = [cos a/2, 0, 0, sin a/2]
    a = 0.4
    q = quaternion_from_dcm(frame_rotation(3, a))
    np.testing.assert_allclose(q, [math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)], atol=1e-15)


# -- axis-angle -----------------------------------------------------------------------------


def test_rotation_matrix_turns_x_onto_y_by_a_quarter_turn_about_z() -> None:
    r = rotation_matrix([0.0, 0.0, 2.0], math.pi / 2)  # axis need not be unit
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(r @ [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], atol=1e-15)


@PROPERTY
@given(axis=vectors(), angle=st.floats(min_value=-7.0, max_value=7.0), v=vectors())
def test_rotation_matrix_turns_vectors_by_rodrigues_formula(axis: np.ndarray, angle: float,
                                                            v: np.ndarray) -> None:
    assume(np.linalg.norm(axis) > 1e-3)
    a = axis / np.linalg.norm(axis)
    # Rodrigues' rotation formula for the vector, written out
    expected = (v * math.cos(angle) + np.cross(a, v) * math.sin(angle)
                + a * (a @ v) * (1.0 - math.cos(angle)))
    np.testing.assert_allclose(rotation_matrix(axis, angle) @ v, expected, rtol=0,
                               atol=1e-12 * (1.0 + np.linalg.norm(v)))


@PROPERTY
@given(axis=vectors(), angle=st.floats(min_value=-7.0, max_value=7.0))
def test_rotation_matrix_matches_scipy_from_rotvec(axis: np.ndarray, angle: float) -> None:
    assume(np.linalg.norm(axis) > 1e-3)
    a = axis / np.linalg.norm(axis)
    expected = Rotation.from_rotvec(a * angle).as_matrix()
    np.testing.assert_allclose(rotation_matrix(axis, angle), expected, rtol=0, atol=1e-13)


def test_rotation_matrix_with_an_array_of_angles_gives_one_matrix_per_angle() -> None:
    angles = np.array([0.0, 0.5, -2.0])
    r = rotation_matrix([1.0, -1.0, 0.5], angles)
    assert r.shape == (3, 3, 3)
    a = np.array([1.0, -1.0, 0.5]) / np.linalg.norm([1.0, -1.0, 0.5])
    for k, ang in enumerate(angles):
        np.testing.assert_allclose(r[k], Rotation.from_rotvec(a * ang).as_matrix(), atol=1e-14)


def test_active_rotation_about_y_is_the_frame_rotation_by_minus_the_angle() -> None:
    # the link between the two conventions used throughout: R_active(y, a) = R2(-a)
    np.testing.assert_allclose(rotation_matrix([0.0, 1.0, 0.0], 0.2), frame_rotation(2, -0.2),
                               atol=1e-16)


@PROPERTY
@given(u=vectors(), v=vectors())
def test_skew_matrix_gives_the_cross_product(u: np.ndarray, v: np.ndarray) -> None:
    np.testing.assert_allclose(skew(u) @ v, np.cross(u, v), rtol=0, atol=1e-12)
