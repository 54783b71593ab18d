"""Torque models (orbitwright.physics.torques) and how they plug into the engine.

Gravity gradient against paper eqs. (3)-(4) and its potential; a model written here, outside
the package, slots into ``simulate`` unchanged (the later solar, magnetic and drag models will
do the same); forced pitch against paper eq. (26).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from orbitwright.physics import construction as cs
from orbitwright.physics import mass_properties as mp
from orbitwright.physics.dynamics import simulate
from orbitwright.physics.rotations import dcm_from_euler321, rotation_matrix
from orbitwright.physics.torques import (
    ConservativeTorqueModel,
    GravityGradient,
    PrescribedTorque,
    TorqueContext,
    TorqueModel,
)

MU = 3.986004418e14
R_E = 6378.137e3
OM = math.sqrt(MU / (R_E + 1000e3) ** 3)
PERIOD = 2.0 * math.pi / OM
IX, IY, IZ = 1.0e8, 1.2e8, 0.5e8
LAGRANGE = np.diag([IX, IY, IZ])
ASYM = np.array([[1.0e8, 2.0e6, -1.0e6], [2.0e6, 1.2e8, 3.0e6], [-1.0e6, 3.0e6, 0.5e8]])


def _ctx(inertia: np.ndarray) -> TorqueContext:
    return TorqueContext(OM, 0.0, inertia, 1e5, np.zeros(3), -1, 0.0)


@pytest.mark.parametrize("theta", [-1.2, -0.3, 0.01, 0.5, 1.4])
def test_gravity_gradient_pitch_and_roll_follow_paper_eqs_3_and_4(theta: float) -> None:
    gg = GravityGradient()
    t_pitch = gg.torque(0.0, dcm_from_euler321([0.0, theta, 0.0]), np.zeros(3), _ctx(LAGRANGE))
    assert t_pitch == pytest.approx([0.0, -1.5 * OM**2 * (IX - IZ) * math.sin(2 * theta), 0.0],
                                    abs=1e-12)
    t_roll = gg.torque(0.0, dcm_from_euler321([theta, 0.0, 0.0]), np.zeros(3), _ctx(LAGRANGE))
    assert t_roll == pytest.approx([-1.5 * OM**2 * (IY - IZ) * math.sin(2 * theta), 0.0, 0.0],
                                   abs=1e-12)
    # yaw alone leaves the nadir on the body z axis: no torque
    t_yaw = gg.torque(0.0, dcm_from_euler321([0.0, 0.0, theta]), np.zeros(3), _ctx(LAGRANGE))
    assert np.allclose(t_yaw, 0.0, atol=1e-12)


def test_gravity_gradient_uses_the_products_of_inertia() -> None:
    """At zero attitude T = 3Ω² ẑ × Iẑ = 3Ω²(−I_yz, I_xz, 0): products drive the body toward
    its principal axes (paper §III.C)."""
    t = GravityGradient().torque(0.0, np.eye(3), np.zeros(3), _ctx(ASYM))
    assert t == pytest.approx(3 * OM**2 * np.array([-ASYM[1, 2], ASYM[0, 2], 0.0]), rel=1e-12)
    # and vanishes when a principal axis points to nadir
    _, axes = np.linalg.eigh(ASYM)
    for k in range(3):
        c_bl = np.zeros((3, 3))
        c_bl[:, 2] = axes[:, k]
        assert np.allclose(GravityGradient().torque(0.0, c_bl, np.zeros(3), _ctx(ASYM)), 0.0,
                           atol=1e-9)


def test_gravity_gradient_torque_is_minus_the_gradient_of_its_potential() -> None:
    """Turning the body by a small δα (body axes) changes V by −T·δα."""
    gg = GravityGradient()
    rng = np.random.default_rng(5)
    for _ in range(10):
        c_bl = dcm_from_euler321(rng.uniform(-1.5, 1.5, size=3))
        t = gg.torque(0.0, c_bl, np.zeros(3), _ctx(ASYM))
        for k in range(3):
            e = np.eye(3)[k]
            eps = 1e-6
            # body turned by +eps about e: C_B'L = R(e, eps)ᵀ C_BL (frame rotation)
            plus = rotation_matrix(e, eps).T @ c_bl
            minus = rotation_matrix(e, -eps).T @ c_bl
            dv = (gg.potential(plus, _ctx(ASYM)) - gg.potential(minus, _ctx(ASYM))) / (2 * eps)
            assert dv == pytest.approx(-t[k], rel=1e-6, abs=1e-9 * OM**2 * 1e8)


def test_protocols() -> None:
    gg: TorqueModel = GravityGradient()
    push: TorqueModel = PrescribedTorque("push", lambda t: (0.0, 0.0, 0.0))
    assert isinstance(gg, ConservativeTorqueModel)
    assert not isinstance(push, ConservativeTorqueModel)
    assert gg.name == "gravity_gradient" and push.name == "push"


class _ConstantBodyTorque:
    """A torque model written outside the package: constant, in body axes."""

    def __init__(self, torque_n_m: list[float]) -> None:
        self.name = "constant"
        self.value = np.array(torque_n_m)

    def torque(self, t_s: float, c_bl: np.ndarray, omega_rad_s: np.ndarray,
               ctx: TorqueContext) -> np.ndarray:
        return self.value


def test_a_new_torque_model_slots_in_shifting_the_pitch_equilibrium() -> None:
    """Constant pitch torque T against gravity gradient: the equilibrium moves to
    sin 2θ = 2T/(3Ω²(Ix − Iz)) (paper eq. 4 balanced by T) and a body started there stays."""
    t_y = 0.2 * 1.5 * OM**2 * (IX - IZ)
    theta_eq = 0.5 * math.asin(2 * t_y / (3 * OM**2 * (IX - IZ)))
    r = simulate(inertia_kg_m2=LAGRANGE, orbit_rate_rad_s=OM, t_end_s=2 * PERIOD, sample_s=60.0,
                 initial_angles_rad=[0.0, theta_eq, 0.0],
                 torques=(GravityGradient(), _ConstantBodyTorque([0.0, t_y, 0.0])))
    assert np.max(np.abs(r.angles_rad[:, 1] - theta_eq)) < 1e-9
    assert np.allclose(r.torques_n_m["constant"], [0.0, t_y, 0.0])
    total = r.torques_n_m["constant"] + r.torques_n_m["gravity_gradient"]
    assert np.allclose(total, 0.0, atol=1e-9 * t_y)


def test_forced_pitch_matches_paper_eq_26() -> None:
    """I_y θ'' + 3I_yΩ²k_pitch θ = T0 sin Ωt (eq. 25): started on the particular solution the
    response is θ = (T0/I_y)/(Ω²(3k_pitch − 1)) sin Ωt (eq. 26, phase 0 without damping)."""
    kp = (IX - IZ) / IY
    amp = 1e-4
    t0 = amp * IY * OM**2 * (3 * kp - 1)
    r = simulate(inertia_kg_m2=LAGRANGE, orbit_rate_rad_s=OM, t_end_s=2 * PERIOD, sample_s=60.0,
                 initial_rates_rad_s=[0.0, amp * OM, 0.0],
                 torques=(GravityGradient(),
                          PrescribedTorque("srp", lambda t: (0.0, t0 * math.sin(OM * t), 0.0))))
    # nonlinearity of sin 2θ: ~θ²/6 relative
    assert np.max(np.abs(r.angles_rad[:, 1] - amp * np.sin(OM * r.t_s))) < 1e-6 * amp


class _Recorder:
    """Records the context the engine hands to a model."""

    name = "recorder"

    def __init__(self) -> None:
        self.seen: list[tuple[float, TorqueContext]] = []

    def torque(self, t_s: float, c_bl: np.ndarray, omega_rad_s: np.ndarray,
               ctx: TorqueContext) -> np.ndarray:
        self.seen.append((t_s, ctx))
        return np.zeros(3)


def test_models_get_the_instantaneous_composite_and_their_place_in_the_plan() -> None:
    base = mp.explicit_inertia(1e5, [0.0, 0.0, 0.0], np.diag([2e7, 2.5e7, 1e7]))
    pm = mp.PointMass(1e3, np.array([0.0, 0.0, -30.0]))
    seq = cs.ConstructionSequence(
        {"base": base, "pm": pm},
        [cs.Step("wait", (cs.Wait(100.0),)),
         cs.Step("move", (cs.Move("pm", np.array([[0.0, 0.0, -30.0], [0.0, 60.0, -30.0]]), 0.1),))],
    )
    rec = _Recorder()
    simulate(seq, orbit_rate_rad_s=OM, t_end_s=500.0, sample_s=50.0, torques=(rec,))
    assert rec.seen
    for t, ctx in rec.seen:
        assert ctx.orbit_rate_rad_s == OM
        assert ctx.orbit_angle_rad == pytest.approx(OM * t, rel=1e-15)
        # at the boundary t = 100 s both steps are right (the end of one, the start of the next)
        k, tau = (0, t) if t < 100.0 or (t == 100.0 and ctx.step_index == 0) else (1, t - 100.0)
        assert ctx.step_index == k and ctx.tau_s == pytest.approx(tau, abs=1e-9)
        conf = seq.evaluate(k, tau)
        assert np.allclose(ctx.inertia_kg_m2, conf.inertia_kg_m2[0], rtol=1e-12)
        assert np.allclose(ctx.cg_m, conf.cg_m[0], atol=1e-12)
        assert ctx.mass_kg == pytest.approx(1.01e5)
