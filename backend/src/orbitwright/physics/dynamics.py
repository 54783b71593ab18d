r"""Nonlinear attitude dynamics on a circular orbit: rigid body and kinematic multibody.

This is the simulation engine behind the paper's §III transients (Figs. 8-13). It integrates the
full nonlinear equations, not the small-angle ones of paper eqs. (5)-(7).

Frames and state (PHYSICS.md §1)
--------------------------------
*LVLH* has x along the orbital velocity, z to nadir, y = z × x; it turns relative to inertial
space at :math:`\boldsymbol\omega_{LVLH} = -\Omega\hat{\mathbf y}` (LVLH axes). The *inertial*
frame of the outputs is the LVLH frame at t = 0, so
:math:`C_{LI}(t) = R_2(-\Omega t)`. The *body* (structure) frame is fixed to the base body.

The state is

- the scalar-first unit quaternion :math:`q = [q_0, \mathbf q]` of the attitude
  :math:`C_{BL} = (q_0^2 - \mathbf q^T\mathbf q)E + 2\mathbf q\mathbf q^T - 2q_0[\mathbf q]_\times`
  (:func:`orbitwright.physics.rotations.dcm_from_quaternion`);
- the total angular momentum :math:`\mathbf H` of the structure about the instantaneous system
  CG, in body axes.

Equations of motion
-------------------
Paper eq. (1) (and eq. (14) for the multibody, whose left side is :math:`d\mathbf H/dt`) in the
body frame:

.. math:: \left(\frac{d\mathbf H}{dt}\right)_B = \mathbf T - \boldsymbol\omega\times\mathbf H,
          \qquad \mathbf H = \mathbf I(t)\,\boldsymbol\omega + \mathbf h(t)

where :math:`\mathbf I(t)` is the composite inertia and :math:`\mathbf h(t)` the relative
angular momentum of the parts moving relative to the base (PHYSICS.md §5), both about the
instantaneous system CG and prescribed by the construction sequence (paper eqs. (19), (22)):
the inertial body rate is :math:`\boldsymbol\omega = \mathbf I^{-1}(\mathbf H - \mathbf h)`.
Differentiating :math:`\mathbf H` gives PHYSICS.md §5's Euler equation
:math:`\mathbf I\dot{\boldsymbol\omega} = \mathbf T - \dot{\mathbf I}\boldsymbol\omega -
\dot{\mathbf h} - \boldsymbol\omega\times(\mathbf I\boldsymbol\omega + \mathbf h)`; integrating
:math:`\mathbf H` instead needs neither :math:`\dot{\mathbf I}` nor :math:`\dot{\mathbf h}`, and
the velocity jumps where an action starts or stops (impulsive internal forces) conserve
:math:`\mathbf H`, so the body rate jumps there by itself. With no external torque
:math:`\mathbf I\boldsymbol\omega + \mathbf h` is conserved: for a pure extension this is paper
eq. (23), :math:`\omega(t) = \Omega I_0/(I_0 + I_2(t))`.

The rate relative to LVLH and the attitude kinematics are

.. math::
    \boldsymbol\omega_r = \boldsymbol\omega - C_{BL}\,\boldsymbol\omega_{LVLH}
                        = \boldsymbol\omega + \Omega\,C_{BL}\hat{\mathbf y},
    \qquad \dot C_{BL} = -[\boldsymbol\omega_r]_\times C_{BL},

.. math::
    \dot q_0 = -\tfrac12\,\mathbf q\cdot\boldsymbol\omega_r,\qquad
    \dot{\mathbf q} = \tfrac12\left(q_0\,\boldsymbol\omega_r
                      + \mathbf q\times\boldsymbol\omega_r\right)

(Markley & Crassidis 2014, ch. 3, scalar first; the sign is checked against a finite
difference of the DCM in the tests). A body at rest in LVLH has
:math:`\boldsymbol\omega = -\Omega\,C_{BL}\hat{\mathbf y}`, i.e. :math:`[0, -\Omega, 0]` at zero
attitude.

External torques :math:`\mathbf T` are the sum of pluggable models
(:mod:`orbitwright.physics.torques`); gravity gradient uses the whole inertia tensor,
:math:`3\Omega^2\hat{\mathbf c}\times(\mathbf I\hat{\mathbf c})`.

Add and remove
--------------
At the start of a step that adds or removes parts, :math:`\mathbf H` is reset so that the body
rate :math:`\boldsymbol\omega` is continuous: an added part joins *co-rotating* with the
structure (it was brought to rest relative to the structure before it was attached) and a
removed part leaves with the structure's motion (it carries its own share of the momentum away).
Since every motion of a step ends by the step's end, :math:`\mathbf h = 0` there and the reset
is :math:`\mathbf H^+ = \mathbf I^+\boldsymbol\omega^-`. The initial rate of a plan is the rate
of the structure at t = 0 *before* the first step's events: a motion that starts at t = 0 turns
the base at once (so the first sample, which is taken after the events, can differ from it).

Integration and step control
----------------------------
One :func:`scipy.integrate.solve_ivp` call per *segment*: segments end at every plan step
boundary and at every instant inside a step where a prescribed velocity jumps (a motion starts
or stops, a move turns a waypoint corner), so the integrator lands exactly on each of them and
never steps across a discontinuity of the right-hand side. Outputs come from the integrator's
dense output at the sample times inside the segment (``t_eval``). The quaternion is renormalised
at every segment boundary. A sample at a boundary belongs to the later segment (the state after
the boundary's events), except the last sample at ``t_end_s``; events at exactly ``t_end_s`` are
not applied.

Default method DOP853 (Dormand-Prince 8(5,3), Hairer, Nørsett & Wanner 1993), ``rtol`` =
1e-10, ``atol`` = 1e-12. ``atol`` is dimensionless: the absolute tolerance is ``atol`` on each
quaternion component and ``atol`` · H_ref on each component of **H**, with
H_ref = Ω · (largest principal moment of the segment's structure), the momentum of the
structure turning once per orbit. At these defaults a rigid body over 10 orbits keeps its
Jacobi integral to ~1e-10 relative and its attitude to ~1e-10 rad against a tight run
(``bench/bench_dynamics.py``).

Within a segment, the prescribed :math:`\mathbf I(t)`, :math:`\mathbf h(t)` and CG are taken from
a Chebyshev interpolant of :meth:`ConstructionSequence.evaluate` built once per segment
(accepted when its trailing coefficients are below 1e-13 of the channel's scale; moves and
extensions are exact quadratics, slews are split until they converge), so the right-hand side
costs a few microseconds; outputs use ``evaluate`` itself at the sample times.

Jacobi integral (PHYSICS.md §6)
-------------------------------
For a rigid body (constant **I**, **h** = 0) on a circular orbit whose external torques all
derive from a potential fixed in LVLH (gravity gradient, or no torque at all),

.. math:: J = \tfrac12\boldsymbol\omega_r^T\mathbf I\boldsymbol\omega_r
              - \tfrac12\Omega^2\,\hat{\mathbf n}^T\mathbf I\hat{\mathbf n} + \sum V,
          \qquad V_{GG} = \tfrac32\Omega^2\,\hat{\mathbf c}^T\mathbf I\hat{\mathbf c}

is conserved (:math:`\hat{\mathbf n} = C_{BL}\hat{\mathbf y}` up to sign, the orbit normal).
With gravity gradient this is PHYSICS.md §6's
:math:`\tfrac12\boldsymbol\omega_r^T\mathbf I\boldsymbol\omega_r
+ \tfrac12\Omega^2(3\hat c^T\mathbf I\hat c - \hat n^T\mathbf I\hat n)`. It is output where it
is defined: the rigid model, and the kinematic model at instants where no part moves; NaN
elsewhere and whenever a torque model has no potential.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Final, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp  # type: ignore[import-untyped, unused-ignore]

from orbitwright.physics.construction import (
    Add,
    Configuration,
    ConstructionSequence,
    Extend,
    Move,
    Remove,
    Rotate,
)
from orbitwright.physics.mass_properties import (
    Rod,
    inertia_defects,
    principal_axes,
    principal_axis_offset_rad,
)
from orbitwright.physics.rotations import (
    dcm_from_euler321,
    dcm_from_quaternion,
    euler321_from_dcm,
    quaternion_from_dcm,
)
from orbitwright.physics.torques import (
    ConservativeTorqueModel,
    GravityGradient,
    TorqueContext,
    TorqueModel,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
Model = Literal["rigid", "kinematic"]

DEFAULT_RTOL: Final = 1e-10
"""Default relative tolerance of the integrator."""
DEFAULT_ATOL: Final = 1e-12
"""Default dimensionless absolute tolerance (quaternion components; **H** / H_ref)."""
DEFAULT_METHOD: Final = "DOP853"
MAX_SAMPLES: Final = 5_000_000
"""Largest number of output samples one simulation may produce."""

_CHEB_TOL = 1e-13
_CHEB_SIZES = (16, 32)
_CHEB_MAX_DEPTH = 12
_I_INDEX = np.array([0, 3, 4, 3, 1, 5, 4, 5, 2])
"""Channels 0-5 hold Ixx, Iyy, Izz, Ixy, Ixz, Iyz; this rebuilds the 3×3 tensor."""


class SimulationCancelled(Exception):
    """Raised when ``should_stop()`` returned true; ``t_s`` is how far the run had got."""

    def __init__(self, t_s: float) -> None:
        super().__init__(f"simulation cancelled at t = {t_s:.6g} s")
        self.t_s = t_s


@dataclass(frozen=True)
class SimulationResult:
    """Column arrays of one simulation, ``n`` samples (SI units, radians; body = structure axes).

    Attributes
    ----------
    t_s
        Sample times, s: every multiple of ``sample_s`` up to ``t_end_s``, and ``t_end_s``.
    step_index
        Plan step of each sample (-1: a rigid run, or a plan without steps).
    quaternion_bl
        ``(n, 4)`` scalar-first unit quaternion of :math:`C_{BL}` (body relative to LVLH).
    angles_rad
        ``(n, 3)`` roll, pitch, yaw: the 3-2-1 angles of :math:`C_{BL}` (PHYSICS.md §1).
    rates_rel_rad_s
        ``(n, 3)`` body rate relative to LVLH, body axes.
    rates_inertial_rad_s
        ``(n, 3)`` inertial body rate ω, body axes.
    axis_deviation_rad
        ``(n,)`` largest angle between a body axis and the LVLH axis of the same name,
        :math:`\\arccos\\min_i C_{ii}`; it passes 90° when the structure tumbles.
    mass_kg
        ``(n,)`` composite mass (NaN for a rigid body given by its inertia alone).
    inertia_kg_m2
        ``(n, 3, 3)`` composite inertia about the system CG.
    principal_axis_offset_rad
        ``(n, 3)`` attitude at which the principal axes line up with LVLH (the libration
        centre, paper §III.C; see
        :func:`orbitwright.physics.mass_properties.principal_axis_offset_rad`).
    relative_momentum_kg_m2_s
        ``(n, 3)`` **h** of the moving parts about the system CG (PHYSICS.md §5).
    torques_n_m
        Each torque model's ``(n, 3)`` torque, by model name.
    total_momentum_body_kg_m2_s
        ``(n, 3)`` **H** = **I**ω + **h**, body axes.
    total_momentum_inertial_kg_m2_s
        ``(n, 3)`` **H** in the inertial frame (LVLH at t = 0).
    total_momentum_magnitude_kg_m2_s
        ``(n,)`` :math:`|\\mathbf H|`.
    jacobi_kg_m2_s2
        ``(n,)`` Jacobi integral (module docstring); NaN where it is not defined.
    base_offset_m, base_velocity_m_s
        ``(n, 3)`` position and velocity of the base body's frame origin relative to the system
        CG (paper eqs. (18), (20)), body axes.
    segments_s
        ``(m, 2)`` start and end of every integration segment.
    """

    t_s: FloatArray
    step_index: IntArray
    quaternion_bl: FloatArray
    angles_rad: FloatArray
    rates_rel_rad_s: FloatArray
    rates_inertial_rad_s: FloatArray
    axis_deviation_rad: FloatArray
    mass_kg: FloatArray
    inertia_kg_m2: FloatArray
    principal_axis_offset_rad: FloatArray
    relative_momentum_kg_m2_s: FloatArray
    torques_n_m: dict[str, FloatArray]
    total_momentum_body_kg_m2_s: FloatArray
    total_momentum_inertial_kg_m2_s: FloatArray
    total_momentum_magnitude_kg_m2_s: FloatArray
    jacobi_kg_m2_s2: FloatArray
    base_offset_m: FloatArray
    base_velocity_m_s: FloatArray
    segments_s: FloatArray
    orbit_rate_rad_s: float
    model: Model
    method: str
    rtol: float
    atol: float
    rhs_evaluations: int


# -- kinematics ----------------------------------------------------------------------------


def relative_rate_rad_s(c_bl: ArrayLike, omega_rad_s: ArrayLike, orbit_rate_rad_s: float
                        ) -> FloatArray:
    r"""Body rate relative to LVLH, :math:`\omega_r = \omega + \Omega\,C_{BL}\hat y`.

    Shapes ``c_bl (..., 3, 3)``, ``omega_rad_s (..., 3)``.
    """
    c = np.asarray(c_bl, dtype=float)
    return np.asarray(np.asarray(omega_rad_s, dtype=float) + orbit_rate_rad_s * c[..., :, 1])


def inertial_rate_rad_s(c_bl: ArrayLike, omega_rel_rad_s: ArrayLike, orbit_rate_rad_s: float
                        ) -> FloatArray:
    r"""Inertial body rate :math:`\omega = \omega_r - \Omega\,C_{BL}\hat y`."""
    c = np.asarray(c_bl, dtype=float)
    return np.asarray(np.asarray(omega_rel_rad_s, dtype=float) - orbit_rate_rad_s * c[..., :, 1])


def quaternion_rate(q: ArrayLike, omega_rel_rad_s: ArrayLike) -> FloatArray:
    r"""Time derivative of the scalar-first quaternion of :math:`C_{BL}`.

    .. math:: \dot q_0 = -\tfrac12\mathbf q\cdot\boldsymbol\omega_r,\qquad
              \dot{\mathbf q} = \tfrac12(q_0\omega_r + \mathbf q\times\omega_r)

    which is :math:`\dot C_{BL} = -[\boldsymbol\omega_r]_\times C_{BL}` for
    :func:`orbitwright.physics.rotations.dcm_from_quaternion`. Shapes ``(..., 4)``, ``(..., 3)``.
    """
    qq = np.asarray(q, dtype=float)
    w = np.asarray(omega_rel_rad_s, dtype=float)
    v = qq[..., 1:]
    out = np.empty(np.broadcast_shapes(qq.shape, (*w.shape[:-1], 4)))
    out[..., 0] = -0.5 * np.sum(v * w, axis=-1)
    out[..., 1:] = 0.5 * (qq[..., :1] * w + np.cross(v, w))
    return out


def lvlh_to_inertial_dcm(t_s: ArrayLike, orbit_rate_rad_s: float) -> FloatArray:
    r""":math:`C_{LI}(t) = R_2(-\Omega t)`: inertial (LVLH at t = 0) → LVLH components."""
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    ang = np.zeros((t.shape[0], 3))
    ang[:, 1] = -orbit_rate_rad_s * t
    return dcm_from_euler321(ang)


# -- the prescribed configuration in one segment ---------------------------------------------


@dataclass
class _Piece:
    """One integration segment: absolute times, where it lies in the plan, and how I(t), h(t)
    and the CG are obtained inside it."""

    t0: float
    t1: float
    step_index: int
    step_start_s: float
    kind: Literal["static", "fit", "direct"]
    mass: float
    inertia: FloatArray = field(default_factory=lambda: np.zeros((3, 3)))
    h: FloatArray = field(default_factory=lambda: np.zeros(3))
    cg: FloatArray = field(default_factory=lambda: np.zeros(3))
    fit_a: float = 0.0  # step-local interval of the Chebyshev fit
    fit_b: float = 0.0
    coef: FloatArray | None = None  # (degree + 1, 12)


@dataclass
class _Reset:
    """Add/remove events at the start of step ``step_index``: keep ω continuous."""

    step_index: int
    inertia_before: FloatArray
    h_before: FloatArray
    inertia_after: FloatArray


def _channels(conf: Configuration) -> FloatArray:
    """``(n, 12)``: Ixx, Iyy, Izz, Ixy, Ixz, Iyz, h (3), CG (3) - what the right-hand side needs."""
    i = conf.inertia_kg_m2
    return np.column_stack([
        i[:, 0, 0], i[:, 1, 1], i[:, 2, 2], i[:, 0, 1], i[:, 0, 2], i[:, 1, 2],
        conf.relative_momentum_kg_m2_s, conf.cg_m,
    ])


def _cheb_fit(seq: ConstructionSequence, k: int, a: float, b: float, omega_ref: float,
              depth: int = 0) -> list[tuple[float, float, FloatArray]] | None:
    """Chebyshev interpolants of the 12 channels on step-local ``[a, b]`` (split if needed).

    ``None`` when the channels do not converge even after splitting (a discontinuity that was
    not a breakpoint): the caller then evaluates the sequence directly.
    """
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    for n in _CHEB_SIZES:
        j = np.arange(n) + 0.5
        x = np.cos(np.pi * j / n)
        conf = seq.evaluate(k, mid + half * x)
        f = _channels(conf)
        basis = np.cos(np.pi * np.outer(np.arange(n), j) / n)
        coef = (2.0 / n) * (basis @ f)
        coef[0] *= 0.5
        mass = float(conf.mass_kg[0])
        s_i = float(np.max(np.abs(f[:, :6])))
        s_h = max(float(np.max(np.abs(f[:, 6:9]))), s_i * omega_ref)
        s_c = max(float(np.max(np.abs(f[:, 9:]))), math.sqrt(s_i / mass))
        scale = np.array([s_i] * 6 + [s_h] * 3 + [s_c] * 3)
        tail = np.max(np.abs(coef[-4:]), axis=0)
        if np.all(tail <= _CHEB_TOL * scale):
            significant = np.any(np.abs(coef) > 1e-3 * _CHEB_TOL * scale, axis=1)
            last = int(np.flatnonzero(significant)[-1]) if np.any(significant) else 0
            return [(a, b, coef[: last + 1].copy())]
    if depth >= _CHEB_MAX_DEPTH:
        return None
    left = _cheb_fit(seq, k, a, mid, omega_ref, depth + 1)
    right = _cheb_fit(seq, k, mid, b, omega_ref, depth + 1)
    if left is None or right is None:
        return None
    return left + right


def _motion_times(seq: ConstructionSequence, k: int) -> list[float]:
    """Step-local instants where a prescribed velocity of step ``k`` jumps, in the same float
    arithmetic as :mod:`orbitwright.physics.construction`."""
    bodies = seq.bodies_at(k, 0.0)
    times: list[float] = []
    for action in seq.steps[k].actions:
        if isinstance(action, Move):
            seg = np.linalg.norm(np.diff(np.asarray(action.path_m, dtype=float), axis=0), axis=1)
            times.extend((np.cumsum(seg) / action.speed_m_s).tolist())
        elif isinstance(action, Extend):
            body = bodies[action.component_id]
            if isinstance(body, Rod):
                times.append(abs(action.to_length_m - body.length_m) / action.speed_m_s)
        elif isinstance(action, Rotate):
            times.append(abs(action.angle_rad) / action.rate_rad_s)
    return times


def _static_piece(t0: float, t1: float, k: int, start: float, conf: Configuration, i: int
                  ) -> _Piece:
    return _Piece(t0, t1, k, start, "static", float(conf.mass_kg[i]),
                  inertia=conf.inertia_kg_m2[i].copy(),
                  h=conf.relative_momentum_kg_m2_s[i].copy(), cg=conf.cg_m[i].copy())


def _kinematic_plan(seq: ConstructionSequence, t_end: float, omega: float
                    ) -> list[_Piece | _Reset]:
    """The run up to ``t_end`` as an ordered list of add/remove resets and integration
    segments: every step is cut at its motions' velocity jumps; a segment where nothing moves
    holds a constant configuration, one where something moves a Chebyshev interpolant (or, if
    that fails to converge, direct evaluation). After the last step the final structure holds."""
    items: list[_Piece | _Reset] = []
    starts = seq.step_start_s.tolist()
    durations = seq.step_duration_s.tolist()
    prev_end = seq.initial_configuration()
    for k, (start, dur) in enumerate(zip(starts, durations, strict=True)):
        if start >= t_end:
            break
        first = seq.evaluate(k, 0.0)
        if any(isinstance(a, Add | Remove) for a in seq.steps[k].actions):
            items.append(_Reset(k, prev_end.inertia_kg_m2[0], prev_end.relative_momentum_kg_m2_s[0],
                                first.inertia_kg_m2[0]))
        if dur > 0.0:
            times = _motion_times(seq, k)
            moving_until = max(times, default=0.0)
            local_end = min(dur, t_end - start)
            cuts = sorted({0.0, local_end, *(t for t in times if 0.0 < t < local_end)})
            for a, b in itertools.pairwise(cuts):
                if b <= a:
                    continue
                t0, t1 = start + a, (start + b if b < local_end else min(start + dur, t_end))
                if a >= moving_until:
                    conf = seq.evaluate(k, 0.5 * (a + b))
                    items.append(_static_piece(t0, t1, k, start, conf, 0))
                    continue
                fits = _cheb_fit(seq, k, a, b, omega)
                mass = float(first.mass_kg[0])
                if fits is None:
                    items.append(_Piece(t0, t1, k, start, "direct", mass))
                    continue
                for fa, fb, coef in fits:
                    items.append(_Piece(start + fa, t1 if fb == b else start + fb, k, start,
                                        "fit", mass, fit_a=fa, fit_b=fb, coef=coef))
        prev_end = seq.evaluate(k, dur)
    if t_end > seq.t_end_s or not seq.steps:
        k = len(seq.steps) - 1
        t0 = seq.t_end_s if seq.steps else 0.0
        start = starts[k] if seq.steps else 0.0
        items.append(_static_piece(t0, t_end, k, start, prev_end, 0))
    return items


def _chunk(items: list[_Piece | _Reset], max_segment_s: float | None) -> list[_Piece | _Reset]:
    if max_segment_s is None:
        return items
    out: list[_Piece | _Reset] = []
    for it in items:
        if isinstance(it, _Reset) or it.t1 - it.t0 <= max_segment_s:
            out.append(it)
            continue
        n = math.ceil((it.t1 - it.t0) / max_segment_s)
        edges = np.linspace(it.t0, it.t1, n + 1).tolist()
        edges[-1] = it.t1
        for a, b in itertools.pairwise(edges):
            out.append(_Piece(a, b, it.step_index, it.step_start_s, it.kind, it.mass, it.inertia,
                              it.h, it.cg, it.fit_a, it.fit_b, it.coef))
    return out


# -- right-hand side -------------------------------------------------------------------------


def _make_rhs(piece: _Piece, seq: ConstructionSequence | None, omega: float,
              models: Sequence[TorqueModel]) -> Callable[[float, FloatArray], FloatArray]:
    """Right-hand side of dy/dt for y = [q0, q1, q2, q3, Hx, Hy, Hz] in ``piece``.

    Written with Python floats: at the sizes here this is several times faster than numpy.
    """
    k = piece.step_index
    start = piece.step_start_s
    mass = piece.mass
    mdl = list(models)
    static = piece.kind == "static"
    s_inertia = piece.inertia.copy()
    s_cg = piece.cg.copy()
    s_inertia.flags.writeable = False  # handed to every torque model: nobody may change it
    s_cg.flags.writeable = False
    (a00, a01, a02), (_, a11, a12), (_, _, a22) = s_inertia.tolist()
    s_inv = np.linalg.inv(s_inertia).tolist() if static else [[0.0] * 3] * 3
    (b00, b01, b02), (_, b11, b12), (_, _, b22) = s_inv
    s_h0, s_h1, s_h2 = piece.h.tolist()
    coef = piece.coef
    fa, fb = piece.fit_a, piece.fit_b
    kk = np.arange(coef.shape[0], dtype=float) if coef is not None else np.zeros(1)

    def config(t: float) -> tuple[list[float], FloatArray, FloatArray]:
        """[Ixx, Iyy, Izz, Ixy, Ixz, Iyz, h0, h1, h2], inertia (3, 3), cg (3,)."""
        tau = t - start
        if coef is not None:
            x = min(1.0, max(-1.0, (2.0 * tau - (fa + fb)) / (fb - fa)))
            vals = np.cos(kk * math.acos(x)) @ coef
            return vals[:9].tolist(), vals[_I_INDEX].reshape(3, 3), vals[9:]
        assert seq is not None
        conf = seq.evaluate(k, tau)
        i = conf.inertia_kg_m2[0]
        h = conf.relative_momentum_kg_m2_s[0]
        flat = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2], h[0], h[1], h[2]]
        return [float(v) for v in flat], i, conf.cg_m[0]

    def rhs(t: float, y: FloatArray) -> FloatArray:
        q0, q1, q2, q3, hx, hy, hz = y.tolist()
        if static:
            i00, i11, i22, i01, i02, i12 = a00, a11, a22, a01, a02, a12
            j00, j11, j22, j01, j02, j12 = b00, b11, b22, b01, b02, b12
            h0, h1, h2 = s_h0, s_h1, s_h2
            inertia, cg = s_inertia, s_cg
        else:
            vals, inertia, cg = config(t)
            i00, i11, i22, i01, i02, i12, h0, h1, h2 = vals
            # inverse of the symmetric tensor by its adjugate
            c00 = i11 * i22 - i12 * i12
            c01 = i02 * i12 - i01 * i22
            c02 = i01 * i12 - i02 * i11
            det = i00 * c00 + i01 * c01 + i02 * c02
            r = 1.0 / det
            j00, j01, j02 = c00 * r, c01 * r, c02 * r
            j11 = (i00 * i22 - i02 * i02) * r
            j12 = (i01 * i02 - i00 * i12) * r
            j22 = (i00 * i11 - i01 * i01) * r
        n = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
        # columns 1 (LVLH y) and 2 (nadir) of C_BL
        e10 = 2.0 * (q1 * q2 + q0 * q3) * n
        e11 = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * n
        e12 = 2.0 * (q2 * q3 - q0 * q1) * n
        p0, p1, p2 = hx - h0, hy - h1, hz - h2
        w0 = j00 * p0 + j01 * p1 + j02 * p2
        w1 = j01 * p0 + j11 * p1 + j12 * p2
        w2_ = j02 * p0 + j12 * p1 + j22 * p2
        r0, r1, r2 = w0 + omega * e10, w1 + omega * e11, w2_ + omega * e12
        tx = ty = tz = 0.0
        if mdl:
            e20 = 2.0 * (q1 * q3 - q0 * q2) * n
            e21 = 2.0 * (q2 * q3 + q0 * q1) * n
            e22 = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * n
            e00 = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * n
            e01 = 2.0 * (q1 * q2 - q0 * q3) * n
            e02 = 2.0 * (q1 * q3 + q0 * q2) * n
            c_bl = np.array([e00, e10, e20, e01, e11, e21, e02, e12, e22]).reshape(3, 3)
            w_arr = np.array([w0, w1, w2_])
            ctx = TorqueContext(omega, omega * t, inertia, mass, cg, k, t - start)
            for m in mdl:
                a, b, c = m.torque(t, c_bl, w_arr, ctx).tolist()
                tx += a
                ty += b
                tz += c
        return np.array([
            -0.5 * (q1 * r0 + q2 * r1 + q3 * r2),
            0.5 * (q0 * r0 + q2 * r2 - q3 * r1),
            0.5 * (q0 * r1 + q3 * r0 - q1 * r2),
            0.5 * (q0 * r2 + q1 * r1 - q2 * r0),
            tx - (w1 * hz - w2_ * hy),
            ty - (w2_ * hx - w0 * hz),
            tz - (w0 * hy - w1 * hx),
        ])

    return rhs


# -- the simulation --------------------------------------------------------------------------

_DEFAULT_TORQUES: Final[tuple[TorqueModel, ...]] = (GravityGradient(),)


def _sample_times(t_end: float, sample_s: float) -> FloatArray:
    n = math.floor(t_end / sample_s * (1.0 + 1e-12))
    if n + 2 > MAX_SAMPLES:
        raise ValueError(
            f"t_end_s / sample_s gives {n + 1} samples, more than the {MAX_SAMPLES} allowed"
        )
    t = np.arange(n + 1, dtype=float) * sample_s
    if t[-1] >= t_end * (1.0 - 1e-12):
        t[-1] = t_end
        return t
    return np.append(t, t_end)


def _check_inertia(inertia: FloatArray, what: str) -> None:
    problems = inertia_defects(inertia)
    if problems:
        raise ValueError(f"{what}: " + "; ".join(problems))
    w = np.linalg.eigvalsh(inertia)
    if not w[0] > 1e-12 * w[2]:
        raise ValueError(
            f"{what} is that of a point or a line (a principal moment is zero): its attitude "
            "is not defined"
        )


def _resolve_model(sequence: ConstructionSequence | None, inertia: ArrayLike | None,
                   model: Model | None) -> Model:
    if model is None:
        model = "kinematic" if sequence is not None else "rigid"
    if model not in ("rigid", "kinematic"):
        raise ValueError(f"model must be 'rigid' or 'kinematic', got {model!r}")
    if model == "kinematic" and sequence is None:
        raise ValueError("the kinematic model needs a construction sequence")
    if sequence is not None and inertia is not None:
        raise ValueError("give either a construction sequence or an inertia tensor, not both")
    if sequence is None and inertia is None:
        raise ValueError("give a construction sequence or, for a rigid body, its inertia tensor")
    return model


def _outputs(piece: _Piece, seq: ConstructionSequence | None, t: FloatArray, y: FloatArray,
             omega: float, models: Sequence[TorqueModel]) -> dict[str, FloatArray]:
    """Sampled outputs of one segment (``t (m,)``, ``y (7, m)``)."""
    m = t.shape[0]
    q = y[:4].T / np.linalg.norm(y[:4].T, axis=1, keepdims=True)
    hb = y[4:].T.copy()
    c = dcm_from_quaternion(q)
    tau = t - piece.step_start_s
    if piece.kind == "static" or seq is None:
        inertia = np.broadcast_to(piece.inertia, (m, 3, 3)).copy()
        h = np.broadcast_to(piece.h, (m, 3)).copy()
        cg = np.broadcast_to(piece.cg, (m, 3)).copy()
        cgv = np.zeros((m, 3))
        mass = np.full(m, piece.mass)
    else:
        conf = seq.evaluate(piece.step_index, tau)
        inertia, h, cg = conf.inertia_kg_m2, conf.relative_momentum_kg_m2_s, conf.cg_m
        cgv, mass = conf.cg_velocity_m_s, conf.mass_kg
    w = np.asarray(np.linalg.solve(inertia, (hb - h)[..., None])[..., 0], dtype=np.float64)
    wr = relative_rate_rad_s(c, w, omega)
    torques = {mo.name: np.zeros((m, 3)) for mo in models}
    potentials = [mo for mo in models if isinstance(mo, ConservativeTorqueModel)]
    jacobi_defined = piece.kind == "static" and len(potentials) == len(models)
    jac = np.full(m, np.nan)
    potential = np.zeros(m)
    for i in range(m):
        ctx = TorqueContext(omega, omega * float(t[i]), inertia[i], float(mass[i]), cg[i],
                            piece.step_index, float(tau[i]))
        for mo in models:
            torques[mo.name][i] = mo.torque(float(t[i]), c[i], w[i], ctx)
        if jacobi_defined:
            for pm in potentials:
                potential[i] += pm.potential(c[i], ctx)
    if jacobi_defined:
        n = c[:, :, 1]
        jac = (0.5 * np.einsum("ni,nij,nj->n", wr, inertia, wr)
               - 0.5 * omega**2 * np.einsum("ni,nij,nj->n", n, inertia, n) + potential)
    return segment_columns(t, piece.step_index, omega, q, c, wr, w, mass, inertia, h, hb, jac,
                           cg, cgv, torques)


def segment_columns(t: FloatArray, step_index: int, omega: float, q: FloatArray, c: FloatArray,
                    rates_rel: FloatArray, rates_inertial: FloatArray, mass: FloatArray,
                    inertia: FloatArray, h_rel: FloatArray, h_body: FloatArray,
                    jacobi: FloatArray, cg: FloatArray, cg_velocity: FloatArray,
                    torques: Mapping[str, FloatArray]) -> dict[str, FloatArray]:
    """The sampled columns of one segment as every engine outputs them (``m`` samples, SI):
    the attitude ``q``, ``c`` (:math:`C_{BL}`) and rates as given, the total angular momentum
    ``h_body`` also in inertial axes, the principal-axis offset of ``inertia``, the largest
    angle between a body axis and its LVLH axis, and the base's offset ``-cg`` from the system
    CG (paper eq. (18))."""
    h_inertial = np.einsum("nji,nj->ni", lvlh_to_inertial_dcm(t, omega),
                           np.einsum("nji,nj->ni", c, h_body))
    _, axes = principal_axes(inertia)
    diag = np.clip(np.min(np.diagonal(c, axis1=1, axis2=2), axis=1), -1.0, 1.0)
    out = {
        "t_s": t,
        "step_index": np.full(t.shape[0], step_index, dtype=np.int64),
        "quaternion_bl": q,
        "angles_rad": euler321_from_dcm(c),
        "rates_rel_rad_s": rates_rel,
        "rates_inertial_rad_s": rates_inertial,
        "axis_deviation_rad": np.arccos(diag),
        "mass_kg": mass,
        "inertia_kg_m2": inertia,
        "principal_axis_offset_rad": principal_axis_offset_rad(axes),
        "relative_momentum_kg_m2_s": h_rel,
        "total_momentum_body_kg_m2_s": h_body,
        "total_momentum_inertial_kg_m2_s": h_inertial,
        "total_momentum_magnitude_kg_m2_s": np.linalg.norm(h_body, axis=1),
        "jacobi_kg_m2_s2": jacobi,
        "base_offset_m": -cg,
        "base_velocity_m_s": -cg_velocity,
    }
    for name, v in torques.items():
        out["torque:" + name] = v
    return out


def common_columns(cat: dict[str, FloatArray], names: Sequence[str]) -> dict[str, Any]:
    """The columns every simulation result shares, from concatenated segment outputs (keys as
    :func:`_outputs` writes them); the multibody engine builds its result from them too."""
    return {
        "t_s": cat["t_s"],
        "step_index": cat["step_index"].astype(np.int64),
        "quaternion_bl": cat["quaternion_bl"],
        "angles_rad": cat["angles_rad"],
        "rates_rel_rad_s": cat["rates_rel_rad_s"],
        "rates_inertial_rad_s": cat["rates_inertial_rad_s"],
        "axis_deviation_rad": cat["axis_deviation_rad"],
        "mass_kg": cat["mass_kg"],
        "inertia_kg_m2": cat["inertia_kg_m2"],
        "principal_axis_offset_rad": cat["principal_axis_offset_rad"],
        "relative_momentum_kg_m2_s": cat["relative_momentum_kg_m2_s"],
        "torques_n_m": {name: cat["torque:" + name] for name in names},
        "total_momentum_body_kg_m2_s": cat["total_momentum_body_kg_m2_s"],
        "total_momentum_inertial_kg_m2_s": cat["total_momentum_inertial_kg_m2_s"],
        "total_momentum_magnitude_kg_m2_s": cat["total_momentum_magnitude_kg_m2_s"],
        "jacobi_kg_m2_s2": cat["jacobi_kg_m2_s2"],
        "base_offset_m": cat["base_offset_m"],
        "base_velocity_m_s": cat["base_velocity_m_s"],
    }


def simulate(
    sequence: ConstructionSequence | None = None,
    *,
    orbit_rate_rad_s: float,
    t_end_s: float,
    sample_s: float,
    inertia_kg_m2: ArrayLike | None = None,
    initial_angles_rad: ArrayLike = (0.0, 0.0, 0.0),
    initial_rates_rad_s: ArrayLike = (0.0, 0.0, 0.0),
    torques: Sequence[TorqueModel] = _DEFAULT_TORQUES,
    model: Model | None = None,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    method: str = DEFAULT_METHOD,
    max_segment_s: float | None = None,
    progress: Callable[[float], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> SimulationResult:
    r"""Simulate the attitude of a structure on a circular orbit (module docstring).

    Parameters
    ----------
    sequence
        The construction sequence. With ``model="kinematic"`` (the default when a sequence is
        given) its moves, extensions, rotations, adds and removes drive I(t) and h(t)
        (paper eqs. (19), (22)); with ``model="rigid"`` the structure is frozen as it is at
        t = 0.
    orbit_rate_rad_s
        Orbital rate Ω (> 0).
    t_end_s
        End of the simulation, s (> 0). It may be shorter or longer than the sequence; after the
        last step the final structure is held.
    sample_s
        Output spacing, s (> 0).
    inertia_kg_m2
        For a rigid body without a sequence: its ``(3, 3)`` inertia about its CG, body axes.
    initial_angles_rad
        Roll, pitch, yaw (3-2-1) of the structure relative to LVLH at t = 0, rad.
    initial_rates_rad_s
        Body rate relative to LVLH at t = 0, body axes, rad/s (before the first step's events).
    torques
        External torque models (:mod:`orbitwright.physics.torques`), names unique; default
        gravity gradient only. ``()`` switches every external torque off.
    model
        ``"rigid"`` or ``"kinematic"``; ``None`` picks kinematic when a sequence is given.
    rtol, atol
        Integrator tolerances (module docstring: ``atol`` is dimensionless).
    method
        :func:`scipy.integrate.solve_ivp` method; DOP853 by default.
    max_segment_s
        Split integration segments longer than this (finer progress reports and cancellation
        checks, at a small cost per restart). ``None``: segments end only at plan events.
    progress
        Called with the completed fraction of ``t_end_s`` (0-1) after each segment.
    should_stop
        Polled before each segment; when it returns true :class:`SimulationCancelled` is
        raised.

    Raises
    ------
    ValueError
        On inconsistent or non-physical inputs.
    SimulationCancelled
        When ``should_stop()`` asked for it.
    RuntimeError
        When the integrator fails.
    """
    mdl = _resolve_model(sequence, inertia_kg_m2, model)
    for name, v in (("orbit_rate_rad_s", orbit_rate_rad_s), ("t_end_s", t_end_s),
                    ("sample_s", sample_s), ("rtol", rtol), ("atol", atol)):
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be positive and finite, got {v!r}")
    if max_segment_s is not None and not (math.isfinite(max_segment_s) and max_segment_s > 0.0):
        raise ValueError(f"max_segment_s must be positive and finite, got {max_segment_s!r}")
    names = [mo.name for mo in torques]
    if len(set(names)) != len(names):
        raise ValueError(f"torque model names must be unique, got {names}")
    angles0 = np.asarray(initial_angles_rad, dtype=float).reshape(3)
    rates0 = np.asarray(initial_rates_rad_s, dtype=float).reshape(3)
    if not (np.all(np.isfinite(angles0)) and np.all(np.isfinite(rates0))):
        raise ValueError("initial angles and rates must be finite")
    omega = float(orbit_rate_rad_s)
    t_end = float(t_end_s)
    times = _sample_times(t_end, float(sample_s))

    seq = sequence if mdl == "kinematic" else None
    items: list[_Piece | _Reset]
    if mdl == "rigid":
        if inertia_kg_m2 is not None:
            i0 = np.asarray(inertia_kg_m2, dtype=float)
            _check_inertia(i0, "inertia_kg_m2")
            i0 = 0.5 * (i0 + i0.T)
            piece = _Piece(0.0, t_end, -1, 0.0, "static", math.nan, i0, np.zeros(3), np.zeros(3))
        else:
            assert sequence is not None
            conf0 = sequence.initial_configuration()
            _check_inertia(conf0.inertia_kg_m2[0], "the structure at t = 0")
            piece = _static_piece(0.0, t_end, -1, 0.0, conf0, 0)
        items = [piece]
        inertia_init, h_init = piece.inertia, piece.h
    else:
        assert seq is not None
        conf0 = seq.initial_configuration()
        _check_inertia(conf0.inertia_kg_m2[0], "the structure at t = 0")
        items = _kinematic_plan(seq, t_end, omega)
        inertia_init, h_init = conf0.inertia_kg_m2[0], conf0.relative_momentum_kg_m2_s[0]
    items = _chunk(items, max_segment_s)

    c0 = dcm_from_euler321(angles0)
    q = quaternion_from_dcm(c0)
    hb = inertia_init @ inertial_rate_rad_s(c0, rates0, omega) + h_init

    parts: list[dict[str, FloatArray]] = []
    segments: list[tuple[float, float]] = []
    nfev = 0
    pos = 0
    for it in items:
        if isinstance(it, _Reset):
            w = np.linalg.solve(it.inertia_before, hb - it.h_before)
            hb = hb + (it.inertia_after - it.inertia_before) @ w
            continue
        if it.t1 <= it.t0:
            continue
        if should_stop is not None and should_stop():
            raise SimulationCancelled(it.t0)
        last = it.t1 >= t_end
        stop = (np.searchsorted(times, it.t1, side="right") if last
                else np.searchsorted(times, it.t1, side="left"))
        t_sel = times[pos:stop]
        pos = int(stop)
        t_eval = t_sel if t_sel.size and t_sel[-1] == it.t1 else np.append(t_sel, it.t1)
        if it.kind == "static":
            scale_inertia = it.inertia
        else:
            assert seq is not None
            scale_inertia = seq.evaluate(it.step_index, it.t0 - it.step_start_s).inertia_kg_m2[0]
        moments = np.linalg.eigvalsh(scale_inertia)
        if not moments[0] > 1e-12 * moments[2]:
            raise ValueError(
                f"step {it.step_index} at t = {it.t0:.6g} s: the structure is a point or a line "
                "(a principal moment is zero), its attitude is not defined"
            )
        h_ref = omega * float(moments[2])
        atol_vec = atol * np.array([1.0, 1.0, 1.0, 1.0, h_ref, h_ref, h_ref])
        y0 = np.concatenate([q / np.linalg.norm(q), hb])
        sol = solve_ivp(_make_rhs(it, seq, omega, torques), (it.t0, it.t1), y0, method=method,
                        t_eval=t_eval, rtol=rtol, atol=atol_vec)
        if not sol.success:
            raise RuntimeError(f"integration failed at t = {it.t0:.6g} s: {sol.message}")
        nfev += int(sol.nfev)
        q = sol.y[:4, -1].copy()
        hb = sol.y[4:, -1].copy()
        if t_sel.size:
            parts.append(_outputs(it, seq, t_sel, sol.y[:, : t_sel.size], omega, torques))
        segments.append((it.t0, it.t1))
        if progress is not None:
            progress(min(1.0, it.t1 / t_end))

    cat = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return SimulationResult(
        **common_columns(cat, names),
        segments_s=np.array(segments, dtype=float).reshape(-1, 2),
        orbit_rate_rad_s=omega,
        model=mdl,
        method=method,
        rtol=rtol,
        atol=atol,
        rhs_evaluations=nfev,
    )
