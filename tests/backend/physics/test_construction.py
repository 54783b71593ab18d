"""Prescribed motion of parts during construction (paper §III.A-D; PHYSICS.md §5)."""

import math

import numpy as np
import pytest
from orbitwright.physics.construction import (
    Add,
    ConstructionSequence,
    Extend,
    Move,
    Remove,
    Rotate,
    SequenceError,
    Step,
    Wait,
)
from orbitwright.physics.mass_properties import PointMass, Rod, box, composite
from scipy.spatial.transform import Rotation

M_BASE = 1000.0
BASE_SIZE = np.array([10.0, 8.0, 6.0])
BASE_J = M_BASE / 12.0 * np.diag([8.0**2 + 6.0**2, 10.0**2 + 6.0**2, 10.0**2 + 8.0**2])


def base() -> dict:  # type: ignore[type-arg]
    """A 1000 kg box centred on the structure origin."""
    return {"base": box(M_BASE, [0.0, 0.0, 0.0], BASE_SIZE)}


def reduced(m: float, big: float = M_BASE) -> float:
    return m * big / (m + big)


def v3(*x: float) -> np.ndarray:
    return np.array(x, dtype=float)


# -- closed forms ---------------------------------------------------------------------------


def test_point_mass_moved_radially_along_z_adds_reduced_mass_times_r2_to_ix_and_iy() -> None:
    m, speed = 50.0, 2.0
    initial = base() | {"p": PointMass(m, v3(0, 0, 0))}
    seq = ConstructionSequence(initial, [Step("out", (Move("p", np.array([[0, 0, 0], [0, 0, 20.0]]),
                                                          speed),))])
    tau = np.array([0.0, 2.5, 5.0, 7.5, 10.0])
    conf = seq.evaluate(0, tau)
    for k, t in enumerate(tau):
        r = speed * t
        expected = BASE_J + reduced(m) * r * r * np.diag([1.0, 1.0, 0.0])
        np.testing.assert_allclose(conf.inertia_kg_m2[k], expected, rtol=0, atol=1e-9)
        np.testing.assert_allclose(conf.cg_m[k], [0.0, 0.0, m * r / (M_BASE + m)], atol=1e-12)
    np.testing.assert_allclose(conf.mass_kg, M_BASE + m)


def test_base_velocity_is_minus_m2_over_m1_plus_m2_times_the_part_velocity_eq_20() -> None:
    m, speed = 200.0, 0.5
    start, end = v3(1, 2, 3), v3(4, -2, 3)  # 5 m, along (0.6, −0.8, 0)
    seq = ConstructionSequence(base() | {"p": PointMass(m, start)},
                               [Step("carry", (Move("p", np.stack([start, end]), speed),))])
    assert seq.step_duration_s[0] == pytest.approx(10.0, rel=1e-15)
    conf = seq.evaluate(0, [0.0, 3.0, 9.99, 10.0, 12.0])
    s_dot = speed * v3(0.6, -0.8, 0.0)
    expected = -m / (M_BASE + m) * s_dot
    for k in range(3):
        np.testing.assert_allclose(conf.base_velocity_m_s[k], expected, atol=1e-15)
    np.testing.assert_allclose(conf.base_velocity_m_s[3:], 0.0, atol=0)  # after the move
    # the base sits at −C from the system CG (eq. 18 integrated)
    c_end = m * end / (M_BASE + m)
    np.testing.assert_allclose(conf.base_offset_m[3], -c_end, atol=1e-13)


def test_straight_move_carries_the_relative_momentum_of_reduced_mass_times_r_cross_v() -> None:
    # h = μ c × v for a point moving at c(t) = (x(t), 0, z0) past a base at rest at the origin
    m, speed, z0 = 100.0, 0.2, 7.0
    start, end = v3(-5, 0, z0), v3(5, 0, z0)
    seq = ConstructionSequence(base() | {"p": PointMass(m, start)},
                               [Step("pass", (Move("p", np.stack([start, end]), speed),))])
    conf = seq.evaluate(0, [0.0, 10.0, 30.0])
    h = reduced(m) * np.cross([0.0, 0.0, z0], [speed, 0.0, 0.0])  # = μ z0 v ŷ
    np.testing.assert_allclose(conf.relative_momentum_kg_m2_s, np.tile(h, (3, 1)), atol=1e-12)
    np.testing.assert_allclose(conf.relative_momentum_rate_n_m, 0.0, atol=1e-12)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_point_mass_slewed_on_an_arm_carries_reduced_mass_r2_omega(sign: float) -> None:
    m, r, omega = 80.0, 12.0, math.radians(0.1)  # the paper's 0.1 deg/s slew
    seq = ConstructionSequence(
        base() | {"arm": PointMass(m, v3(r, 0, 0))},
        [Step("slew", (Rotate("arm", v3(0, 0, 1), v3(0, 0, 0), sign * math.pi / 2, omega),))],
    )
    assert seq.step_duration_s[0] == pytest.approx(900.0, rel=1e-12)
    conf = seq.evaluate(0, [0.0, 100.0, 450.0, 899.0, 900.0])
    h = reduced(m) * r * r * omega * sign
    np.testing.assert_allclose(conf.relative_momentum_kg_m2_s[:4], np.tile([0, 0, h], (4, 1)),
                               rtol=1e-12, atol=1e-12 * abs(h))
    np.testing.assert_allclose(conf.relative_momentum_kg_m2_s[4], 0.0, atol=0)  # slew over
    # the arm ends on ±y
    end = seq.bodies_at(0, 900.0)["arm"].cg_m
    np.testing.assert_allclose(end, [0.0, sign * r, 0.0], atol=1e-12)


def test_a_slewed_box_adds_its_own_spin_momentum_j_omega() -> None:
    m, r, omega = 60.0, 9.0, 0.01
    arm = box(m, [r, 0.0, 0.0], [2.0, 1.0, 3.0])  # J_zz = m(a² + b²)/12 = 25
    seq = ConstructionSequence(
        base() | {"arm": arm},
        [Step("slew", (Rotate("arm", v3(0, 0, 2), v3(0, 0, 0), 1.0, omega),))],
    )
    conf = seq.evaluate(0, [10.0, 50.0])
    h = (reduced(m) * r * r + m * (4.0 + 1.0) / 12.0) * omega
    np.testing.assert_allclose(conf.relative_momentum_kg_m2_s, [[0, 0, h], [0, 0, h]],
                               rtol=1e-12, atol=1e-12 * h)


def test_extending_a_lone_rod_moves_its_cg_at_half_the_tip_speed_with_ml2_over_12() -> None:
    m, l0, l1, speed = 30.0, 2.0, 10.0, 0.5
    u = v3(1, 2, 2) / 3.0
    rod = Rod(m, v3(1, 1, 1), v3(1, 1, 1) + l0 * u)
    seq = ConstructionSequence({"mast": rod}, [Step("deploy", (Extend("mast", l1, speed),))])
    assert seq.step_duration_s[0] == pytest.approx(16.0, rel=1e-15)
    tau = np.array([0.0, 4.0, 8.0, 15.0, 16.0])
    conf = seq.evaluate(0, tau)
    perp = np.eye(3) - np.outer(u, u)
    for k, t in enumerate(tau):
        length = l0 + speed * t
        np.testing.assert_allclose(conf.cg_m[k], v3(1, 1, 1) + 0.5 * length * u, atol=1e-13)
        np.testing.assert_allclose(conf.inertia_kg_m2[k], m * length**2 / 12.0 * perp,
                                   rtol=0, atol=1e-12)
    for k in range(4):
        np.testing.assert_allclose(conf.cg_velocity_m_s[k], 0.5 * speed * u, atol=1e-15)
        length = l0 + speed * tau[k]
        np.testing.assert_allclose(conf.inertia_rate_kg_m2_s[k],
                                   m * length * speed / 6.0 * perp, rtol=0, atol=1e-12)
    np.testing.assert_allclose(conf.cg_velocity_m_s[4], 0.0, atol=0)


def test_extending_a_mast_radially_from_the_base_adds_its_own_and_steiner_inertia() -> None:
    # rod from (0, 0, 3) along +z: I_x = J_x + mL²/12 + μ(3 + L/2)², I_z unchanged
    m, speed = 40.0, 1.0
    rod = Rod(m, v3(0, 0, 3), v3(0, 0, 4))
    seq = ConstructionSequence(base() | {"mast": rod}, [Step("deploy", (Extend("mast", 21.0,
                                                                             speed),))])
    tau = np.array([0.0, 5.0, 20.0])
    conf = seq.evaluate(0, tau)
    for k, t in enumerate(tau):
        length = 1.0 + speed * t
        add = m * length**2 / 12.0 + reduced(m) * (3.0 + length / 2.0) ** 2
        np.testing.assert_allclose(conf.inertia_kg_m2[k], BASE_J + np.diag([add, add, 0.0]),
                                   rtol=1e-13, atol=1e-9)


def test_retracting_a_rod_moves_its_cg_back_and_ends_at_the_shorter_length() -> None:
    rod = Rod(10.0, v3(0, 0, 0), v3(0, 8, 0))
    seq = ConstructionSequence({"mast": rod}, [Step("stow", (Extend("mast", 2.0, 0.5),))])
    assert seq.step_duration_s[0] == pytest.approx(12.0, rel=1e-15)
    conf = seq.evaluate(0, [1.0])
    np.testing.assert_allclose(conf.cg_velocity_m_s[0], [0.0, -0.25, 0.0], atol=1e-15)
    end = seq.bodies_at(0, 12.0)["mast"]
    assert isinstance(end, Rod)
    np.testing.assert_allclose(end.end_m, [0.0, 2.0, 0.0], atol=1e-14)


# -- inertia and momentum at mid-step against independent computations ---------------------

PIVOT = v3(2.0, -1.0, 4.0)
AXIS = v3(1.0, 2.0, -2.0) / 3.0
RATE = 0.02
TURNED = box(70.0, [5.0, 2.0, 6.0], [3.0, 1.0, 2.0])
MOVED = box(40.0, [-3.0, 4.0, 1.0], [1.0, 1.0, 1.0])
PATH = np.array([[-3.0, 4.0, 1.0], [1.0, 4.0, 4.0], [1.0, -2.0, 4.0]])  # 5 m then 6 m
MAST = Rod(25.0, v3(-1.0, -2.0, -3.0), v3(-1.0, -2.0, -3.0) + v3(2.0, 3.0, 6.0) / 7.0)


def all_actions() -> dict[str, object]:
    return {
        "move": Move("moved", PATH, 0.25),
        "extend": Extend("mast", 15.0, 0.3),
        "rotate": Rotate("turned", AXIS, PIVOT, 1.5, RATE),
    }


def mixed_sequence(which: tuple[str, ...]) -> ConstructionSequence:
    initial = base() | {"turned": TURNED, "moved": MOVED, "mast": MAST}
    acts = all_actions()
    return ConstructionSequence(initial, [Step("mixed", tuple(acts[w] for w in which))])  # type: ignore[misc]


def test_a_path_with_a_repeated_waypoint_is_followed_at_constant_speed() -> None:
    path = np.array([[0.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0], [1.0, 2.0, 0]])
    seq = ConstructionSequence(base() | {"p": PointMass(10.0, v3(0, 0, 0))},
                               [Step("s", (Move("p", path, 1.0),))])
    assert seq.step_duration_s[0] == pytest.approx(3.0)
    conf = seq.evaluate(0, [0.5, 1.0, 1.5])
    part = (conf.cg_m * (M_BASE + 10.0)) / 10.0  # base at the origin: c_p = M C / m
    np.testing.assert_allclose(part, [[0.5, 0, 0], [1.0, 0, 0], [1.0, 0.5, 0]], atol=1e-12)
    v_part = conf.cg_velocity_m_s * (M_BASE + 10.0) / 10.0
    np.testing.assert_allclose(v_part, [[1.0, 0, 0], [0, 1.0, 0], [0, 1.0, 0]], atol=1e-12)


def test_inertia_mid_rotation_equals_the_composite_of_the_parts_turned_by_scipy() -> None:
    seq = mixed_sequence(("rotate",))
    tau = 30.0
    r = Rotation.from_rotvec(AXIS * RATE * tau).as_matrix()
    expected = composite([base()["base"], TURNED.rotated(r, PIVOT), MOVED, MAST])
    conf = seq.evaluate(0, [tau])
    np.testing.assert_allclose(conf.cg_m[0], expected.cg_m, atol=1e-12)
    np.testing.assert_allclose(conf.inertia_kg_m2[0], expected.inertia_kg_m2, rtol=0,
                               atol=1e-10 * np.abs(expected.inertia_kg_m2).max())


def test_inertia_mid_move_on_the_second_segment_equals_the_composite_of_the_parts() -> None:
    seq = mixed_sequence(("move",))
    tau = 28.0  # 7 m along the path: 2 m into the second leg (−y)
    offset = v3(1.0, 4.0 - 2.0, 4.0) - PATH[0]
    expected = composite([base()["base"], TURNED, MOVED.translated(offset), MAST])
    conf = seq.evaluate(0, [tau])
    np.testing.assert_allclose(conf.inertia_kg_m2[0], expected.inertia_kg_m2, rtol=0,
                               atol=1e-10 * np.abs(expected.inertia_kg_m2).max())
    np.testing.assert_allclose(conf.cg_velocity_m_s[0], 40.0 / 1135.0 * v3(0, -0.25, 0),
                               atol=1e-15)


@pytest.mark.parametrize("which", [("move",), ("extend",), ("rotate",),
                                   ("move", "extend", "rotate")])
def test_rates_equal_central_finite_differences_of_inertia_and_momentum(
    which: tuple[str, ...],
) -> None:
    seq = mixed_sequence(which)
    dt = 1e-3
    for tau in (7.0, 31.0):  # mid-step, away from the path's corner at 20 s
        conf = seq.evaluate(0, [tau - dt, tau, tau + dt])
        fd_inertia = (conf.inertia_kg_m2[2] - conf.inertia_kg_m2[0]) / (2 * dt)
        fd_h = (conf.relative_momentum_kg_m2_s[2] - conf.relative_momentum_kg_m2_s[0]) / (2 * dt)
        rate = conf.inertia_rate_kg_m2_s[1]
        h_rate = conf.relative_momentum_rate_n_m[1]
        assert np.abs(rate).max() > 0.0
        # rel 1e-6 of the largest entry; a momentum that is constant (a straight move, an
        # extension) has h' = 0, judged against 1e-6 |h| per second instead
        np.testing.assert_allclose(rate, fd_inertia, rtol=0, atol=1e-6 * np.abs(rate).max())
        h_scale = max(float(np.abs(h_rate).max()),
                      1e-6 * float(np.abs(conf.relative_momentum_kg_m2_s[1]).max()))
        np.testing.assert_allclose(h_rate, fd_h, rtol=0, atol=1e-6 * h_scale)
        # and the CG velocity against the CG positions
        fd_cg = (conf.cg_m[2] - conf.cg_m[0]) / (2 * dt)
        np.testing.assert_allclose(conf.cg_velocity_m_s[1], fd_cg, rtol=0, atol=1e-9)


def doubled_sequence() -> ConstructionSequence:
    """Two parts of every kind of motion in one step, the kinds interleaved (evaluate batches
    the parts of one kind together and must add them back in the step's order)."""
    twin_turned = box(30.0, [-4.0, 1.0, -2.0], [1.0, 2.0, 1.0])
    twin_moved = PointMass(15.0, v3(6.0, -5.0, 2.0))
    twin_mast = Rod(12.0, v3(3.0, 3.0, -1.0), v3(3.0, 3.0, 1.0))
    initial = base() | {"turned": TURNED, "moved": MOVED, "mast": MAST,
                        "turned2": twin_turned, "moved2": twin_moved, "mast2": twin_mast}
    acts = all_actions()
    twins = (Move("moved2", np.array([[6.0, -5.0, 2.0], [6.0, -5.0, 9.0], [0.0, -5.0, 9.0]]),
                  0.4),
             Rotate("turned2", v3(0.0, 0.0, 1.0), v3(-1.0, 0.0, 0.0), -2.0, 0.05),
             Extend("mast2", 0.5, 0.05))
    order = (acts["move"], twins[1], acts["extend"], twins[0], acts["rotate"], twins[2])
    return ConstructionSequence(initial, [Step("doubled", order)])  # type: ignore[arg-type]


@pytest.mark.parametrize("tau", [0.0, 7.0, 20.0, 31.0, 44.0, 60.0])
def test_several_parts_of_every_kind_in_one_step_equal_the_composite_of_the_parts(
    tau: float,
) -> None:
    seq = doubled_sequence()
    expected = composite(seq.bodies_at(0, tau).values())  # each part placed on its own
    conf = seq.evaluate(0, [tau])
    scale = np.abs(expected.inertia_kg_m2).max()
    np.testing.assert_allclose(conf.cg_m[0], expected.cg_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(conf.inertia_kg_m2[0], expected.inertia_kg_m2, rtol=0,
                               atol=1e-12 * scale)
    # the inertia alone (what the worst margin's refinement asks for) is evaluate's, exactly
    np.testing.assert_array_equal(seq.inertia_at(0, tau)[0], conf.inertia_kg_m2[0])


def test_several_parts_of_every_kind_have_rates_equal_to_finite_differences() -> None:
    seq = doubled_sequence()
    dt = 1e-3
    for tau in (7.0, 31.0):
        conf = seq.evaluate(0, [tau - dt, tau, tau + dt])
        fd_inertia = (conf.inertia_kg_m2[2] - conf.inertia_kg_m2[0]) / (2 * dt)
        fd_h = (conf.relative_momentum_kg_m2_s[2] - conf.relative_momentum_kg_m2_s[0]) / (2 * dt)
        rate, h_rate = conf.inertia_rate_kg_m2_s[1], conf.relative_momentum_rate_n_m[1]
        np.testing.assert_allclose(rate, fd_inertia, rtol=0, atol=1e-6 * np.abs(rate).max())
        np.testing.assert_allclose(h_rate, fd_h, rtol=0, atol=1e-6 * np.abs(h_rate).max())


def test_inertia_at_many_instants_is_evaluates_bit_for_bit() -> None:
    seq = doubled_sequence()
    tau = np.linspace(0.0, 1.2 * seq.step_duration_s[0], 13)
    np.testing.assert_array_equal(seq.inertia_at(0, tau), seq.evaluate(0, tau).inertia_kg_m2)


def test_rotation_about_an_off_centre_pivot_has_a_changing_momentum() -> None:
    # the finite-difference test above must see a non-zero h' somewhere to mean anything
    conf = mixed_sequence(("rotate",)).evaluate(0, [20.0])
    assert np.abs(conf.relative_momentum_rate_n_m[0]).max() > 1e-6


def test_sampled_history_agrees_with_pointwise_evaluation() -> None:
    seq = mixed_sequence(("move", "extend", "rotate"))
    conf = seq.sample(11)
    tau = np.linspace(0.0, seq.step_duration_s[0], 11)
    point = seq.evaluate(0, tau)
    np.testing.assert_allclose(conf.inertia_kg_m2[1:], point.inertia_kg_m2, rtol=1e-12,
                               atol=1e-9)
    np.testing.assert_allclose(conf.relative_momentum_kg_m2_s[1:],
                               point.relative_momentum_kg_m2_s, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(conf.cg_m[1:], point.cg_m, atol=1e-12)


def test_a_sampled_history_of_many_steps_agrees_with_evaluating_each_step() -> None:
    # several motions of mixed kinds and order per step, steps where nothing moves, an add: the
    # sampler batches the moving parts by kind and place and computes a still step once, but
    # every instant must sum its parts in the order evaluate() does (up to the association of
    # J + Steiner term, which differs between the two: rounding only)
    pts = {f"p{k}": PointMass(10.0 + k, v3(k, -k, 2.0)) for k in range(3)}
    initial = base() | {"turned": TURNED, "moved": MOVED, "mast": MAST} | pts
    acts = all_actions()
    steps = [
        Step("all", (acts["move"], acts["extend"], acts["rotate"])),  # type: ignore[arg-type]
        Step("wait", (Wait(30.0),)),
        Step("two", (Rotate("p0", AXIS, PIVOT, -0.5, RATE), Move("p1", np.array(
            [[1.0, -1.0, 2.0], [1.0, 3.0, 2.0], [4.0, 3.0, 2.0], [4.0, 3.0, 2.0]]), 0.5))),
        Step("add", (Add("q", PointMass(3.0, v3(0, 9, 0))), Wait(10.0))),
        Step("back", (Extend("mast", 2.0, 0.3), Move("p2", np.array([[2.0, -2.0, 2.0],
                                                                   [2.0, -2.0, 9.0]]), 1.0))),
        Step("instant", (Remove("q"),)),
    ]
    seq = ConstructionSequence(initial, steps)
    conf = seq.sample(9)
    for k in range(len(steps)):
        rows = conf.step_index == k
        point = seq.evaluate(k, conf.t_s[rows] - seq.step_start_s[k])
        for name in ("t_s", "mass_kg", "cg_m", "cg_velocity_m_s", "inertia_kg_m2",
                     "relative_momentum_kg_m2_s"):
            x, y = getattr(conf, name)[rows], getattr(point, name)
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-14 * max(np.abs(y).max(), 1e-300),
                                       err_msg=f"{name}, step {k}")
    np.testing.assert_array_equal(conf.inertia_kg_m2[0],
                                  seq.initial_configuration().inertia_kg_m2[0])


# -- timing and sampling --------------------------------------------------------------------


def test_step_lasts_as_long_as_its_longest_action() -> None:
    initial = base() | {"p": PointMass(5.0, v3(0, 0, 0)), "q": PointMass(5.0, v3(1, 0, 0))}
    step = Step("busy", (
        Move("p", np.array([[0, 0, 0], [6.0, 8.0, 0.0]]), 2.0),  # 10 m / 2 m/s = 5 s
        Rotate("q", v3(0, 0, 1), v3(0, 0, 0), -math.pi / 2, math.radians(10.0)),  # 9 s
        Wait(7.0),
    ))
    seq = ConstructionSequence(initial, [step])
    assert seq.step_duration_s[0] == pytest.approx(9.0, rel=1e-12)


def test_add_and_remove_are_instant_and_wait_sets_the_duration() -> None:
    steps = [
        Step("add", (Add("p", PointMass(5.0, v3(0, 0, 9))),)),
        Step("wait", (Wait(42.0),)),
        Step("remove", (Remove("p"),)),
        Step("extend", (Add("r", Rod(1.0, v3(0, 0, 0), v3(1, 0, 0))),)),
        Step("deploy", (Extend("r", 5.0, 0.5),)),
    ]
    seq = ConstructionSequence(base(), steps)
    np.testing.assert_allclose(seq.step_duration_s, [0.0, 42.0, 0.0, 0.0, 8.0])
    np.testing.assert_allclose(seq.step_start_s, [0.0, 0.0, 42.0, 42.0, 42.0])
    assert seq.t_end_s == pytest.approx(50.0)


def test_samples_start_with_the_structure_at_t0_as_step_minus_one() -> None:
    steps = [
        Step("add", (Add("p", PointMass(5.0, v3(0, 0, 9))),)),
        Step("carry", (Move("p", np.array([[0, 0, 9.0], [0, 0, 19.0]]), 1.0),)),
        Step("remove", (Remove("p"),)),
    ]
    conf = ConstructionSequence(base(), steps).sample(6)
    np.testing.assert_array_equal(conf.step_index, [-1, 0, 1, 1, 1, 1, 1, 1, 2])
    np.testing.assert_allclose(conf.t_s, [0, 0, 0, 2, 4, 6, 8, 10, 10])
    np.testing.assert_allclose(conf.mass_kg, [1000] + [1005] * 7 + [1000])
    np.testing.assert_allclose(conf.inertia_kg_m2[0], BASE_J, atol=1e-9)
    np.testing.assert_allclose(conf.inertia_kg_m2[-1], BASE_J, atol=1e-9)
    # the added mass 9 m up at the step's start
    np.testing.assert_allclose(conf.inertia_kg_m2[1], BASE_J + reduced(5.0) * 81.0 * np.diag(
        [1.0, 1.0, 0.0]), atol=1e-9)


def test_sample_needs_at_least_two_instants_per_step() -> None:
    with pytest.raises(ValueError):
        ConstructionSequence(base(), []).sample(1)


def test_initial_configuration_has_no_motion() -> None:
    conf = ConstructionSequence(base(), []).initial_configuration()
    np.testing.assert_array_equal(conf.step_index, [-1])
    np.testing.assert_allclose(conf.inertia_kg_m2[0], BASE_J, atol=1e-9)
    np.testing.assert_array_equal(conf.relative_momentum_kg_m2_s, [[0.0, 0.0, 0.0]])


def test_later_steps_start_from_where_earlier_moves_ended() -> None:
    steps = [
        Step("out", (Move("p", np.array([[0, 0, 0], [0, 0, 10.0]]), 1.0),)),
        Step("back", (Move("p", np.array([[0, 0, 10.0], [0, 0, 4.0]]), 1.0),)),
    ]
    seq = ConstructionSequence(base() | {"p": PointMass(5.0, v3(0, 0, 0))}, steps)
    np.testing.assert_allclose(seq.bodies_at(1, 6.0)["p"].cg_m, [0, 0, 4.0], atol=1e-14)
    conf = seq.evaluate(1, [0.0, 6.0])
    for k, r in enumerate((10.0, 4.0)):
        np.testing.assert_allclose(conf.inertia_kg_m2[k],
                                   BASE_J + reduced(5.0) * r * r * np.diag([1, 1, 0]), atol=1e-9)


def test_locate_maps_absolute_time_to_a_step_and_local_time() -> None:
    steps = [Step("a", (Wait(10.0),)), Step("b", (Wait(5.0),))]
    seq = ConstructionSequence(base(), steps)
    assert seq.locate(3.0) == (0, pytest.approx(3.0))
    assert seq.locate(10.0) == (1, pytest.approx(0.0))  # the later step at a boundary
    assert seq.locate(12.5) == (1, pytest.approx(2.5))
    assert seq.locate(99.0) == (1, pytest.approx(5.0))  # past the end: the last step's end


# -- errors with their location -------------------------------------------------------------


def location(initial: dict, steps: list[Step]) -> tuple:  # type: ignore[type-arg]
    with pytest.raises(SequenceError) as err:
        ConstructionSequence(initial, steps)
    return err.value.location


def test_unknown_component_ids_are_reported_at_their_action() -> None:
    far = np.array([[0, 0, 0], [1.0, 0, 0]])
    assert location(base(), [Step("s", (Wait(1.0),)), Step("t", (Move("ghost", far, 1.0),))]
                    ) == ("steps", 1, "actions", 0, "component_id")
    assert location(base(), [Step("s", (Wait(1.0), Remove("ghost")))]) == (
        "steps", 0, "actions", 1, "component_id")
    assert location(base(), [Step("s", (Extend("ghost", 3.0, 1.0),))]) == (
        "steps", 0, "actions", 0, "component_id")


def test_a_component_removed_earlier_is_unknown_later() -> None:
    initial = base() | {"p": PointMass(1.0, v3(0, 0, 0))}
    steps = [Step("rm", (Remove("p"),)),
             Step("rot", (Rotate("p", v3(0, 0, 1), v3(0, 0, 0), 1.0, 0.1),))]
    assert location(initial, steps) == ("steps", 1, "actions", 0, "component_id")


def test_adding_an_id_that_is_there_is_reported_at_the_component_id() -> None:
    assert location(base(), [Step("s", (Add("base", PointMass(1.0, v3(0, 0, 0))),))]) == (
        "steps", 0, "actions", 0, "component", "id")


def test_a_path_that_does_not_start_at_the_part_is_reported_at_its_first_point() -> None:
    initial = base() | {"p": PointMass(1.0, v3(0, 0, 5))}
    path = np.array([[0, 0, 5.1], [0, 0, 9.0]])
    assert location(initial, [Step("s", (Move("p", path, 1.0),))]) == (
        "steps", 0, "actions", 0, "path_m", 0)


def test_a_rod_is_moved_from_its_start_not_its_cg() -> None:
    initial = base() | {"r": Rod(1.0, v3(0, 0, 5), v3(0, 0, 7))}
    ok = ConstructionSequence(initial, [Step("s", (Move("r", np.array([[0, 0, 5.0], [3, 0, 5.0]]),
                                                        1.0),))])
    end = ok.bodies_at(0, 3.0)["r"]
    assert isinstance(end, Rod)
    np.testing.assert_allclose(end.end_m, [3, 0, 7], atol=1e-14)
    assert location(initial, [Step("s", (Move("r", np.array([[0, 0, 6.0], [3, 0, 6.0]]), 1.0),))]
                    ) == ("steps", 0, "actions", 0, "path_m", 0)


def test_extending_a_part_that_is_not_a_rod_is_reported() -> None:
    assert location(base(), [Step("s", (Extend("base", 3.0, 1.0),))]) == (
        "steps", 0, "actions", 0, "component_id")


def test_one_component_used_twice_in_a_step_is_reported_at_the_second_use() -> None:
    initial = base() | {"p": PointMass(1.0, v3(0, 0, 0))}
    step = Step("s", (Wait(2.0), Move("p", np.array([[0, 0, 0], [1.0, 0, 0]]), 1.0),
                      Rotate("p", v3(0, 0, 1), v3(1, 1, 0), 1.0, 0.1)))
    assert location(initial, [step]) == ("steps", 0, "actions", 2, "component_id")


def test_removing_everything_is_reported_at_the_step() -> None:
    assert location(base(), [Step("s", (Wait(1.0),)), Step("t", (Remove("base"),))]) == (
        "steps", 1, "actions")


def test_an_empty_structure_at_t0_is_reported_at_the_components() -> None:
    assert location({}, []) == ("components",)


def test_bodies_at_places_each_moving_part_where_its_motion_has_carried_it() -> None:
    base = box(1000.0, [0.0, 0.0, 0.0], [10.0, 10.0, 10.0])
    rod = Rod(10.0, np.array([0.0, 0.0, 5.0]), np.array([0.0, 0.0, 6.0]))
    cart = PointMass(5.0, np.array([1.0, 0.0, 0.0]))
    arm = PointMass(2.0, np.array([3.0, 0.0, 0.0]))
    seq = ConstructionSequence(
        {"base": base, "rod": rod, "cart": cart, "arm": arm},
        [Step("all", (Extend("rod", 11.0, 0.5),
                      Move("cart", np.array([[1.0, 0.0, 0.0], [1.0, 4.0, 0.0]]), 0.2),
                      Rotate("arm", np.array([0.0, 0.0, 1.0]), np.zeros(3),
                             math.radians(90.0), math.radians(4.5))))])
    b = seq.bodies_at(0, 10.0)  # half of every motion: each lasts 20 s
    rod_now = b["rod"]
    assert isinstance(rod_now, Rod)
    assert abs(rod_now.end_m[2] - (5.0 + 6.0)) < 1e-12  # 1 m + 0.5 m/s × 10 s
    assert np.allclose(b["cart"].cg_m, [1.0, 2.0, 0.0], atol=1e-12)
    h = 3.0 / math.sqrt(2.0)  # 45° about z
    assert np.allclose(b["arm"].cg_m, [h, h, 0.0], atol=1e-12)
    # the composite of these bodies is what evaluate gives at the same instant
    direct = composite(b.values())
    ev = seq.evaluate(0, [10.0])
    assert np.allclose(direct.inertia_kg_m2, ev.inertia_kg_m2[0], rtol=1e-12, atol=1e-9)
    assert seq.bodies_at(0, 0.0)["cart"] is cart  # at the step's start: the part as it was
