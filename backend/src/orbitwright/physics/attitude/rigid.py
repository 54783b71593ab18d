r"""The rigid and kinematic attitude models: one body whose inertia is given or prescribed.

Paper eq. (1) (and eq. (14) for the multibody, whose left side is :math:`d\mathbf H/dt`) in the
body frame, for the total angular momentum :math:`\mathbf H` of the structure about the
instantaneous system CG (body axes) and the attitude quaternion of :math:`C_{BL}`
(:mod:`orbitwright.physics.attitude.kinematics`):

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
eq. (23), :math:`\omega(t) = \Omega I_0/(I_0 + I_2(t))`. A body at rest in LVLH has
:math:`\boldsymbol\omega = -\Omega\,C_{BL}\hat{\mathbf y}`, i.e. :math:`[0, -\Omega, 0]` at zero
attitude.

:class:`Rigid` holds **I** constant and **h** = 0 (a tensor given, or a construction sequence
frozen at t = 0); :class:`Kinematic` takes both from the construction sequence.

External torques :math:`\mathbf T` are the sum of the torque models
(:mod:`orbitwright.physics.torques`): a composite model's torque (gravity gradient uses the
whole inertia tensor, :math:`3\Omega^2\hat{\mathbf c}\times(\mathbf I\hat{\mathbf c})`), and
for any other model the moment about the system CG of its loads on every part, at the part's
place at that instant.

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

Tolerances and interpolation
----------------------------
The driver (:mod:`orbitwright.physics.attitude.driver`) cuts the run into segments at every
plan step boundary and wherever a prescribed velocity jumps (a motion starts or stops, a move
turns a waypoint corner); the quaternion is renormalised at every segment boundary.

Default method DOP853 (Dormand-Prince 8(5,3), Hairer, Nørsett & Wanner 1993), ``rtol`` =
1e-10, ``atol`` = 1e-12. ``atol`` is dimensionless: the absolute tolerance is ``atol`` on each
quaternion component and ``atol`` · H_ref on each component of **H**, with
H_ref = Ω · (largest principal moment of the segment's structure), the momentum of the
structure turning once per orbit. At these defaults a rigid body over 10 orbits keeps its
Jacobi integral to ~1e-10 relative and its attitude to ~1e-10 rad against a tight run
(``bench/bench_dynamics.py``).

Compiled engine
---------------
Where the method is DOP853, a segment's inertia is constant or interpolated (below) and every
torque model has a compiled kernel (:class:`~orbitwright.physics.torques.CompiledTorque`;
gravity gradient has), the segment is integrated by
:mod:`orbitwright.physics.attitude.compiled`: the same equations and the same DOP853 steps,
compiled (a rigid run ~30 times faster, a kinematic one 3-6 times, where per-segment and
per-sample Python work remains; ``docs/benchmarks.md``). Anything else, or ``compiled=False``,
runs the Python right-hand side below under :func:`scipy.integrate.solve_ivp`, the reference
the compiled engine is tested against (agreement to 1e-9 relative).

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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Final, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orbitwright.physics.attitude.history import segment_columns
from orbitwright.physics.attitude.kinematics import (
    inertial_rate_rad_s,
    quaternion_rate_scalar,
    relative_rate_rad_s,
)
from orbitwright.physics.construction import (
    Add,
    Configuration,
    ConstructionSequence,
    Extend,
    Move,
    Remove,
    Rotate,
)
from orbitwright.physics.mass_properties import Body, Rod, degeneracy, inertia_defects
from orbitwright.physics.rotations import (
    dcm_entries,
    dcm_from_euler321,
    dcm_from_quaternion,
    quaternion_from_dcm,
)
from orbitwright.physics.torques import (
    BodyPoses,
    CompiledTorque,
    CompositeTorqueModel,
    ConservativeTorqueModel,
    SegmentSpan,
    TorqueContext,
    TorqueModel,
    moment_about_system_cg,
)

FloatArray = NDArray[np.float64]

DEFAULT_RTOL: Final = 1e-10
"""Default relative tolerance of the integrator."""
DEFAULT_ATOL: Final = 1e-12
"""Default dimensionless absolute tolerance (quaternion components; **H** / H_ref)."""
DEFAULT_METHOD: Final = "DOP853"

_CHEB_TOL = 1e-13
_CHEB_SIZES = (16, 32)
_CHEB_MAX_DEPTH = 12
_I_INDEX = np.array([0, 3, 4, 3, 1, 5, 4, 5, 2])
"""Channels 0-5 hold Ixx, Iyy, Izz, Ixy, Ixz, Iyz; this rebuilds the 3×3 tensor."""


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
    whole: tuple[float, float] | None = None
    """The piece this one was split from (:meth:`split`; None: not split)."""

    def split(self, a: float, b: float) -> _Piece:
        """The part of this segment from ``a`` to ``b``."""
        return _Piece(a, b, self.step_index, self.step_start_s, self.kind, self.mass,
                      self.inertia, self.h, self.cg, self.fit_a, self.fit_b, self.coef,
                      self.whole or (self.t0, self.t1))


@dataclass
class _Reset:
    """Add/remove events at the start of step ``step_index``: keep ω continuous."""

    step_index: int
    inertia_before: FloatArray
    h_before: FloatArray
    inertia_after: FloatArray

    def apply(self, y: FloatArray) -> FloatArray:
        r""":math:`\mathbf H^+ = \mathbf H^- + (\mathbf I^+ - \mathbf I^-)\boldsymbol\omega^-`."""
        hb = y[4:]
        w = np.linalg.solve(self.inertia_before, hb - self.h_before)
        return np.concatenate([y[:4], hb + (self.inertia_after - self.inertia_before) @ w])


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


def _kinematic_plan(seq: ConstructionSequence, t_end: float, omega: float,
                    interpolate: bool = True) -> list[_Piece | _Reset]:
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
                fits = _cheb_fit(seq, k, a, b, omega) if interpolate else None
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


# -- the bodies' poses for per-body load models ------------------------------------------------


def _poses(bodies: Sequence[Body], ids: Sequence[str]) -> BodyPoses:
    """The parts as :class:`~orbitwright.physics.torques.BodyPoses` (structure frame: each
    part's geometry is given as it is, so its rotation is the identity)."""
    mass = np.array([b.mass_kg for b in bodies])
    cg = np.array([b.cg_m for b in bodies]).reshape(-1, 3)
    system_cg = (mass @ cg) / float(mass.sum())
    inertia = np.array([b.inertia_cg_kg_m2 for b in bodies]).reshape(-1, 3, 3)
    return BodyPoses(tuple(ids), mass, cg - system_cg,
                     np.broadcast_to(np.eye(3), inertia.shape).copy(), inertia)


def _single_body(inertia: FloatArray) -> BodyPoses:
    return BodyPoses(("structure",), np.array([math.nan]), np.zeros((1, 3)), np.eye(3)[None],
                     inertia[None].copy())


def _poses_source(piece: _Piece, seq: ConstructionSequence | None
                  ) -> Callable[[float], BodyPoses]:
    """``poses(t)`` of the parts in ``piece`` (constant where nothing moves)."""
    if seq is None:
        fixed = _single_body(piece.inertia)
        return lambda t: fixed
    k, start = piece.step_index, piece.step_start_s

    def at(t: float) -> BodyPoses:
        parts = seq.bodies_at(k, t - start)
        return _poses(list(parts.values()), list(parts))

    if piece.kind == "static":
        fixed_poses = at(piece.t0)
        return lambda t: fixed_poses
    return at


# -- right-hand side -------------------------------------------------------------------------


def inverse_of_symmetric(i00: float, i11: float, i22: float, i01: float, i02: float,
                         i12: float) -> tuple[float, float, float, float, float, float]:
    r"""The inverse of a symmetric 3×3 tensor by its adjugate, :math:`I^{-1} =
    \operatorname{adj}(I)/\det I`, as its entries 00, 11, 22, 01, 02, 12 (Python floats: the
    right-hand sides call it at every evaluation; the compiled engine compiles it)."""
    c00 = i11 * i22 - i12 * i12
    c01 = i02 * i12 - i01 * i22
    c02 = i01 * i12 - i02 * i11
    r = 1.0 / (i00 * c00 + i01 * c01 + i02 * c02)
    return (c00 * r, (i00 * i22 - i02 * i02) * r, (i00 * i11 - i01 * i01) * r, c01 * r,
            c02 * r, (i01 * i02 - i00 * i12) * r)


def _make_rhs(piece: _Piece, seq: ConstructionSequence | None, omega: float,
              models: Sequence[TorqueModel]) -> Callable[[float, FloatArray], FloatArray]:
    """Right-hand side of dy/dt for y = [q0, q1, q2, q3, Hx, Hy, Hz] in ``piece``.

    Written with Python floats: at the sizes here this is several times faster than numpy.
    """
    k = piece.step_index
    start = piece.step_start_s
    mass = piece.mass
    mdl = list(models)
    composite: list[CompositeTorqueModel] = [
        m for m in mdl if _is_composite(m)]  # type: ignore[misc]
    per_body = [m for m in mdl if not _is_composite(m)]
    poses = _poses_source(piece, seq) if per_body else None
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
            j00, j11, j22, j01, j02, j12 = inverse_of_symmetric(i00, i11, i22, i01, i02, i12)
        # C_BL of the (not yet normalised) quaternion; columns 1 (LVLH y) and 2 (nadir)
        entries = dcm_entries(q0, q1, q2, q3, 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
        _, e10, _, _, e11, _, _, e12, _ = entries
        p0, p1, p2 = hx - h0, hy - h1, hz - h2
        w0 = j00 * p0 + j01 * p1 + j02 * p2
        w1 = j01 * p0 + j11 * p1 + j12 * p2
        w2_ = j02 * p0 + j12 * p1 + j22 * p2
        r0, r1, r2 = w0 + omega * e10, w1 + omega * e11, w2_ + omega * e12
        tx = ty = tz = 0.0
        if mdl:
            c_bl = np.array(entries).reshape(3, 3)
            w_arr = np.array([w0, w1, w2_])
            ctx = TorqueContext(omega, omega * t, inertia, mass, cg, k, t - start)
            for m in composite:
                a, b, c = m.torque(t, c_bl, w_arr, ctx).tolist()
                tx += a
                ty += b
                tz += c
            if poses is not None:
                now = poses(t)
                body_ctx = ctx._replace(bodies=now)
                for pb in per_body:
                    a, b, c = moment_about_system_cg(
                        now, pb.loads(t, c_bl, w_arr, body_ctx)).tolist()
                    tx += a
                    ty += b
                    tz += c
        return np.array([
            *quaternion_rate_scalar(q0, q1, q2, q3, r0, r1, r2),
            tx - (w1 * hz - w2_ * hy),
            ty - (w2_ * hx - w0 * hz),
            tz - (w0 * hy - w1 * hx),
        ])

    return rhs


def _is_composite(model: TorqueModel) -> bool:
    """:class:`CompositeTorqueModel` by its method (a runtime-checkable protocol's
    ``isinstance`` costs a fraction of a millisecond, paid per model and segment)."""
    return hasattr(model, "torque")


def _check_inertia(inertia: FloatArray, what: str) -> None:
    problems = inertia_defects(inertia)
    if problems:
        raise ValueError(f"{what}: " + "; ".join(problems))
    _check_extent(inertia, what)


def _check_extent(inertia: FloatArray, what: str) -> None:
    """A point or a line has no attitude (:func:`~orbitwright.physics.mass_properties.
    degeneracy`, the one rule)."""
    why = degeneracy(inertia)
    if why is not None:
        raise ValueError(f"{what} is {why}; its attitude is not defined")


# -- segments and models -----------------------------------------------------------------------


class _Compiled:
    """A segment's compiled integration (:mod:`orbitwright.physics.attitude.compiled`)."""

    def __init__(self, piece: _Piece, omega: float, kernels: Sequence[CompiledTorque]
                 ) -> None:
        from orbitwright.physics.attitude.compiled import load

        self.engine = load()
        width = max([1, *(len(k.params) for k in kernels)])
        self.kinds = np.array([k.kernel for k in kernels], dtype=np.int64)
        self.kparams = np.zeros((len(kernels), width))
        for row, k in zip(self.kparams, kernels, strict=True):
            row[: len(k.params)] = k.params
        if piece.kind == "static":
            self.params = self.engine.static_params(omega, piece.inertia, piece.h)
            self.coef = np.zeros((1, 12))
        else:
            assert piece.coef is not None
            self.params = self.engine.fit_params(omega, piece.step_start_s, piece.fit_a,
                                                 piece.fit_b)
            self.coef = np.ascontiguousarray(piece.coef)

    def __call__(self, t0: float, t1: float, y: FloatArray, t_eval: FloatArray, rtol: float,
                 atol: FloatArray) -> tuple[FloatArray, int]:
        """The states at ``t_eval`` ``(7, m)`` and the number of evaluations (the driver's
        ``Segment.integrate``)."""
        ys, nfev, status = self.engine.solve(
            float(t0), float(t1), np.ascontiguousarray(y, dtype=float),
            np.ascontiguousarray(t_eval, dtype=float), float(rtol),
            np.ascontiguousarray(atol, dtype=float), self.params, self.coef, self.kinds,
            self.kparams)
        if status != 0:
            raise RuntimeError(f"integration failed at t = {t0:.6g} s: Required step size is "
                               "less than spacing between numbers.")
        return ys, int(nfev)

    def loads(self, t: FloatArray, c: FloatArray, w: FloatArray, inertia: FloatArray,
              omega: float, with_potential: bool) -> tuple[FloatArray, FloatArray]:
        """Every model's torque ``(nk, m, 3)`` and the sum of their potentials ``(m,)`` at
        the samples (``c (m, 3, 3)``, ``w (m, 3)``, ``inertia (m, 3, 3)``)."""
        six = inertia.reshape(-1, 9)[:, [0, 4, 8, 1, 2, 5]]
        out, potential = self.engine.loads(
            self.kinds, self.kparams, np.ascontiguousarray(t, dtype=float),
            np.ascontiguousarray(c.reshape(-1, 9)), np.ascontiguousarray(w),
            np.ascontiguousarray(six), float(omega), bool(with_potential))
        return np.asarray(out), np.asarray(potential)


def _compiled(piece: _Piece, omega: float, models: Sequence[TorqueModel]) -> _Compiled | None:
    """The compiled integration of ``piece`` when every torque model has a kernel the compiled
    engine knows and the inertia is constant or interpolated; ``None``: the Python path."""
    if piece.kind == "direct" or not all(hasattr(mo, "compiled_torque") for mo in models):
        return None  # (hasattr: a runtime-checkable protocol's isinstance costs milliseconds)
    from orbitwright.physics.attitude.compiled import load

    known = load().KNOWN_KERNELS
    kernels = [mo.compiled_torque() for mo in models]  # type: ignore[attr-defined]
    if any(k.kernel not in known for k in kernels):
        return None
    return _Compiled(piece, omega, kernels)


class _Segment:
    """The driver's segment of one :class:`_Piece` (right-hand side and outputs)."""

    jacobian = None

    def __init__(self, piece: _Piece, seq: ConstructionSequence | None, omega: float,
                 models: Sequence[TorqueModel], compiled: bool = True,
                 scales: dict[int, FloatArray] | None = None) -> None:
        """``scales``: the tolerance scales of static pieces already checked, by their inertia
        (the pieces split from one at breakpoints share its tensor: checked once)."""
        self.piece = piece
        self.seq = seq
        self.omega = omega
        self.models = list(models)
        if piece.kind == "static":
            scale_inertia = piece.inertia
        elif piece.kind == "fit" and piece.coef is not None:  # the interpolant (to 1e-13)
            half = 0.5 * (piece.fit_b - piece.fit_a)
            x = (piece.t0 - piece.step_start_s - piece.fit_a - half) / half
            scale_inertia = np.asarray(np.polynomial.chebyshev.chebval(
                x, piece.coef[:, :6]))[_I_INDEX].reshape(3, 3)
        else:
            assert seq is not None
            scale_inertia = seq.evaluate(piece.step_index,
                                         piece.t0 - piece.step_start_s).inertia_kg_m2[0]
        known = None if scales is None or piece.kind != "static" else scales.get(
            id(piece.inertia))
        if known is None:
            _check_extent(scale_inertia,
                          f"step {piece.step_index} at t = {piece.t0:.6g} s: the structure")
            moments = np.linalg.eigvalsh(scale_inertia)
            h_ref = omega * float(moments[2])
            known = np.array([1.0, 1.0, 1.0, 1.0, h_ref, h_ref, h_ref])
            if scales is not None and piece.kind == "static":
                scales[id(piece.inertia)] = known
        self.atol_scale = known
        span = SegmentSpan(piece.t0, piece.t1, piece.step_index, piece.step_start_s,
                           piece.kind == "static", piece.cg, piece.whole)
        models = [mo.for_segment(span) if hasattr(mo, "for_segment") else mo
                  for mo in models]
        self.models = models
        self.integrate = _compiled(piece, omega, models) if compiled else None
        self._rhs: Callable[[float, FloatArray], FloatArray] | None = None

    @property
    def rhs(self) -> Callable[[float, FloatArray], FloatArray]:
        """The Python right-hand side (built when first asked for: a compiled segment never
        needs it)."""
        if self._rhs is None:
            self._rhs = _make_rhs(self.piece, self.seq, self.omega, self.models)
        return self._rhs

    @staticmethod
    def enter(y: FloatArray) -> FloatArray:
        return np.concatenate([y[:4] / np.linalg.norm(y[:4]), y[4:]])

    @staticmethod
    def evaluations(nfev: int) -> int:
        return nfev

    def outputs(self, t: FloatArray, y: FloatArray) -> dict[str, FloatArray]:
        """Sampled outputs of the segment (``t (m,)``, ``y (7, m)``)."""
        piece, seq, omega, models = self.piece, self.seq, self.omega, self.models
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
        potentials: list[ConservativeTorqueModel] = [
            mo for mo in models if hasattr(mo, "potential")]  # type: ignore[misc]
        jacobi_defined = piece.kind == "static" and len(potentials) == len(models)
        composite = [_is_composite(mo) for mo in models]
        poses = _poses_source(piece, seq) if not all(composite) else None
        jac = np.full(m, np.nan)
        potential = np.zeros(m)
        python_samples = m
        if self.integrate is not None:  # every load by the compiled kernels
            per_model, potential = self.integrate.loads(t, c, w, inertia, omega, jacobi_defined)
            torques = {mo.name: tq for mo, tq in zip(models, per_model, strict=True)}
            python_samples = 0
        for i in range(python_samples):
            ctx = TorqueContext(omega, omega * float(t[i]), inertia[i], float(mass[i]), cg[i],
                                piece.step_index, float(tau[i]))
            if poses is not None:
                ctx = ctx._replace(bodies=poses(float(t[i])))
            for mo, whole in zip(models, composite, strict=True):
                if whole:
                    torques[mo.name][i] = mo.torque(  # type: ignore[attr-defined]
                        float(t[i]), c[i], w[i], ctx)
                    continue
                assert ctx.bodies is not None
                torques[mo.name][i] = moment_about_system_cg(
                    ctx.bodies, mo.loads(float(t[i]), c[i], w[i], ctx))
            if jacobi_defined:
                for pm in potentials:
                    potential[i] += pm.potential(c[i], ctx)
        if jacobi_defined:
            n = c[:, :, 1]
            jac = (0.5 * np.einsum("ni,nij,nj->n", wr, inertia, wr)
                   - 0.5 * omega**2 * np.einsum("ni,nij,nj->n", n, inertia, n) + potential)
        return segment_columns(t, piece.step_index, omega, q, c, wr, w, mass, inertia, h, hb,
                               jac, cg, cgv, torques,
                               constant_inertia=piece.kind == "static" or seq is None)


def _split_at_breakpoints(items: Sequence[_Piece | _Reset], models: Sequence[TorqueModel]
                          ) -> list[Any]:
    """The run's pieces cut where a torque model's torque jumps at a known instant (a shadow
    boundary, a control window's edge: :class:`~orbitwright.physics.torques.
    SegmentedTorqueModel`), so that no integration step straddles a jump."""
    segmented = [mo for mo in models if hasattr(mo, "breakpoints")]
    if not segmented:
        return list(items)
    out: list[Any] = []
    for it in items:
        if isinstance(it, _Reset):
            out.append(it)
            continue
        cuts = sorted({float(t) for mo in segmented
                       for t in mo.breakpoints(it.t0, it.t1)})
        edges = [it.t0, *cuts, it.t1]
        out.extend(it.split(a, b) if len(edges) > 2 else it
                   for a, b in itertools.pairwise(edges))
    return out


class _Run:
    """One run of a rigid or kinematic model."""

    def __init__(self, items: list[_Piece | _Reset], seq: ConstructionSequence | None,
                 y0: FloatArray, omega: float, models: Sequence[TorqueModel],
                 compiled: bool = True) -> None:
        self.items: list[Any] = _split_at_breakpoints(items, models)
        self.compiled = compiled
        self.seq = seq
        self.y0 = y0
        self.omega = omega
        self.models = list(models)
        self._scales: dict[int, FloatArray] = {}  # the items hold the tensors alive

    def segment(self, piece: _Piece) -> _Segment:
        return _Segment(piece, self.seq, self.omega, self.models, self.compiled,
                        self._scales)

    @staticmethod
    def extras() -> dict[str, Any]:
        return {}


def _initial_state(angles: FloatArray, rates: FloatArray, omega: float, inertia: FloatArray,
                   h: FloatArray) -> FloatArray:
    c0 = dcm_from_euler321(angles)
    return np.concatenate([quaternion_from_dcm(c0),
                           inertia @ inertial_rate_rad_s(c0, rates, omega) + h])


class _PieceModel:
    """What :class:`Rigid` and :class:`Kinematic` share: tolerances and the event type."""

    name = ""
    default_rtol: float = DEFAULT_RTOL
    default_atol: float = DEFAULT_ATOL
    default_method: str = DEFAULT_METHOD

    @staticmethod
    def is_event(item: object) -> bool:
        return isinstance(item, _Reset)


@dataclass(frozen=True)
class Rigid(_PieceModel):
    """One rigid body: its inertia tensor about its CG (body axes), or a construction
    sequence frozen as it is at t = 0 (:meth:`frozen`)."""

    inertia_kg_m2: ArrayLike | None = None
    sequence: ConstructionSequence | None = None
    compiled: bool = True
    """Integrate on the compiled engine where it applies (module docstring); ``False``: the
    Python right-hand side everywhere (the reference)."""
    name = "rigid"

    def __post_init__(self) -> None:
        if (self.inertia_kg_m2 is None) == (self.sequence is None):
            raise ValueError("give a rigid body either its inertia tensor or a construction "
                             "sequence to freeze, not both")

    @classmethod
    def frozen(cls, sequence: ConstructionSequence) -> Rigid:
        """The structure of ``sequence`` at t = 0, held rigid."""
        return cls(sequence=sequence)

    def start(self, *, t_end_s: float, orbit_rate_rad_s: float, angles_rad: FloatArray,
              rates_rad_s: FloatArray, torques: Sequence[TorqueModel]) -> _Run:
        if self.inertia_kg_m2 is not None:
            i0 = np.asarray(self.inertia_kg_m2, dtype=float)
            _check_inertia(i0, "inertia_kg_m2")
            i0 = 0.5 * (i0 + i0.T)
            piece = _Piece(0.0, t_end_s, -1, 0.0, "static", math.nan, i0, np.zeros(3),
                           np.zeros(3))
            seq = None
        else:
            seq = self.sequence
            assert seq is not None
            conf0 = seq.initial_configuration()
            _check_inertia(conf0.inertia_kg_m2[0], "the structure at t = 0")
            piece = _static_piece(0.0, t_end_s, -1, 0.0, conf0, 0)
        y0 = _initial_state(angles_rad, rates_rad_s, orbit_rate_rad_s, piece.inertia, piece.h)
        return _Run([piece], seq, y0, orbit_rate_rad_s, torques, self.compiled)


@dataclass(frozen=True)
class Kinematic(_PieceModel):
    """The construction sequence's moves, extensions, rotations, adds and removes drive I(t)
    and h(t) (paper eqs. (19), (22)); after the last step the final structure is held.

    ``interpolate=False`` evaluates the sequence at every evaluation of the right-hand side
    instead of its Chebyshev interpolant (module docstring): slower, for checking the
    interpolant."""

    sequence: ConstructionSequence
    interpolate: bool = True
    compiled: bool = True
    """As :attr:`Rigid.compiled`."""
    name = "kinematic"

    def start(self, *, t_end_s: float, orbit_rate_rad_s: float, angles_rad: FloatArray,
              rates_rad_s: FloatArray, torques: Sequence[TorqueModel]) -> _Run:
        seq = self.sequence
        conf0 = seq.initial_configuration()
        _check_inertia(conf0.inertia_kg_m2[0], "the structure at t = 0")
        items = _kinematic_plan(seq, t_end_s, orbit_rate_rad_s, self.interpolate)
        y0 = _initial_state(angles_rad, rates_rad_s, orbit_rate_rad_s,
                            conf0.inertia_kg_m2[0], conf0.relative_momentum_kg_m2_s[0])
        return _Run(items, seq, y0, orbit_rate_rad_s, torques, self.compiled)
