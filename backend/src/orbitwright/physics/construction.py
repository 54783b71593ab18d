r"""Prescribed motion of parts during construction: the kinematic multibody (paper §III.A-D).

A construction sequence is a structure at t = 0 and an ordered list of steps. The actions of a
step run at the same time; the step lasts as long as its longest action, and ``add`` /
``remove`` happen at the step's start. Parts moved by an action follow a prescribed path
relative to the structure frame (fixed to the base body), so the sequence gives, at every
instant, the composite mass, the system CG :math:`\mathbf{C}(t)`, the inertia
:math:`\mathbf{I}(t)` about the *instantaneous* system CG and its rate, and the relative
angular momentum of the moving parts (PHYSICS.md §5):

.. math::
    \mathbf{h} = \sum_i m_i\,\boldsymbol\rho_i \times \dot{\boldsymbol\rho}_i
               + \sum_i \mathbf{J}_i\,\boldsymbol\omega_{i,rel},
    \qquad \boldsymbol\rho_i = \mathbf{c}_i - \mathbf{C},

derivatives in the structure frame. With :math:`\sum m_i \boldsymbol\rho_i = 0` this is
:math:`\sum m_i \mathbf{c}_i\times\dot{\mathbf{c}}_i - M\,\mathbf{C}\times\dot{\mathbf{C}}
+ \sum \mathbf{J}_i\boldsymbol\omega_{i,rel}`.

The base body moves relative to the system CG (paper eqs. 18, 20): the structure origin, fixed
to the base, sits at :math:`-\mathbf{C}(t)` from the system CG and moves at
:math:`-\dot{\mathbf{C}} = -\frac{1}{M}\sum m_i \dot{\mathbf{c}}_i`, i.e.
:math:`M\dot{\mathbf{r}}_1 = -\sum m_i \dot{\mathbf{s}}_i` (eq. 18 with the joint motions as
prescribed velocities).

Motion models
-------------
``move``
    the part is carried rigidly along straight waypoint segments at constant speed; its
    reference point (``position`` of the part, or ``start`` of a rod) follows the path.
``extend``
    a rod deploys along its own axis from its fixed ``start`` at constant speed. *Mass model:*
    the rod's whole mass stays spread uniformly over its current length (a telescoping or
    coilable mast whose members deploy with it), so :math:`\mathbf{J} = \tfrac{m}{12}L(t)^2
    (E - \mathbf{u}\mathbf{u}^T)` and the CG moves at half the tip speed. A mass carried out by
    the tip is a ``move`` of a point mass.
``rotate``
    the part turns rigidly about an axis through a pivot at constant rate (arm slew, hinge).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orbitwright.physics.mass_properties import Body, Rod, parallel_axis
from orbitwright.physics.rotations import rotation_matrix, skew

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_EYE = np.eye(3)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of ``(n, 3)`` arrays (``numpy.cross`` without its overhead)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _matvec(m: FloatArray, v: FloatArray) -> FloatArray:
    """Row-wise ``m @ v`` for ``(n, 3, 3)`` and ``(n, 3)``."""
    return np.asarray((m @ v[..., None])[..., 0])


# -- actions ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Add:
    """Attach ``body`` as ``component_id`` at the start of the step."""

    component_id: str
    body: Body


@dataclass(frozen=True)
class Remove:
    """Detach ``component_id`` at the start of the step."""

    component_id: str


@dataclass(frozen=True)
class Move:
    """Carry ``component_id`` along ``path_m`` (``(n, 3)``, first point = where it is)."""

    component_id: str
    path_m: FloatArray
    speed_m_s: float


@dataclass(frozen=True)
class Extend:
    """Deploy the rod ``component_id`` along its axis to ``to_length_m``."""

    component_id: str
    to_length_m: float
    speed_m_s: float


@dataclass(frozen=True)
class Rotate:
    """Turn ``component_id`` by ``angle_rad`` about ``axis`` through ``pivot_m``."""

    component_id: str
    axis: FloatArray
    pivot_m: FloatArray
    angle_rad: float
    rate_rad_s: float


@dataclass(frozen=True)
class Wait:
    """Let ``duration_s`` pass."""

    duration_s: float


Action = Add | Remove | Move | Extend | Rotate | Wait


@dataclass(frozen=True)
class Step:
    """Actions that run together; the step lasts as long as the longest."""

    name: str
    actions: tuple[Action, ...]


class SequenceError(ValueError):
    """An action that cannot be carried out on the structure as it is at that step.

    ``location`` is the path of the offending field inside the plan, e.g.
    ``("steps", 2, "actions", 0, "component_id")``.
    """

    def __init__(self, location: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.location = location
        self.message = message


# -- part kinematics -------------------------------------------------------------------------


@dataclass(frozen=True)
class PartState:
    """Mass properties of one part over step-local times ``tau`` (``n`` samples)."""

    mass_kg: float
    cg_m: FloatArray  # (n, 3)
    cg_velocity_m_s: FloatArray  # (n, 3)
    cg_acceleration_m_s2: FloatArray  # (n, 3)
    inertia_kg_m2: FloatArray  # (n, 3, 3) about own CG
    inertia_rate_kg_m2_s: FloatArray  # (n, 3, 3)
    rate_rad_s: FloatArray  # (n, 3) angular velocity relative to the base


class _Motion:
    """A part's prescribed motion during one step."""

    duration_s: float
    body: Body

    def state(self, tau: FloatArray) -> PartState:
        raise NotImplementedError

    def final(self) -> Body:
        raise NotImplementedError

    def body_at(self, tau_s: float) -> Body:
        """The part as it is at step-local time ``tau_s`` (its end state past the motion)."""
        raise NotImplementedError


def _const(v: FloatArray, n: int) -> FloatArray:
    return np.broadcast_to(v, (n, *v.shape)).copy()


@dataclass
class _MoveMotion(_Motion):
    body: Body
    path_m: FloatArray
    speed_m_s: float
    seg_len: FloatArray = field(init=False)
    cum: FloatArray = field(init=False)
    dirs: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        d = np.diff(self.path_m, axis=0)
        self.seg_len = np.linalg.norm(d, axis=1)
        keep = self.seg_len > 0
        self.dirs = np.zeros_like(d)
        self.dirs[keep] = d[keep] / self.seg_len[keep, None]
        self.cum = np.concatenate([[0.0], np.cumsum(self.seg_len)])
        self.duration_s = float(self.cum[-1] / self.speed_m_s)

    def _position(self, s: FloatArray) -> tuple[FloatArray, IntArray]:
        k = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.seg_len) - 1)
        pos = self.path_m[k] + (s - self.cum[k])[:, None] * self.dirs[k]
        return pos, k

    def state(self, tau: FloatArray) -> PartState:
        n = tau.shape[0]
        s = np.minimum(self.speed_m_s * tau, self.cum[-1])
        pos, k = self._position(s)
        moving = (tau < self.duration_s)[:, None]
        c = self.body.cg_m + (pos - self.path_m[0])
        v = np.where(moving, self.speed_m_s * self.dirs[k], 0.0)
        j = _const(self.body.inertia_cg_kg_m2, n)
        z3 = np.zeros((n, 3))
        return PartState(self.body.mass_kg, c, v, z3, j, np.zeros((n, 3, 3)), z3.copy())

    def final(self) -> Body:
        return self.body.translated(self.path_m[-1] - self.path_m[0])

    def body_at(self, tau_s: float) -> Body:
        pos, _ = self._position(np.array([min(self.speed_m_s * tau_s, self.cum[-1])]))
        return self.body.translated(pos[0] - self.path_m[0])


@dataclass
class _ExtendMotion(_Motion):
    body: Rod
    to_length_m: float
    speed_m_s: float

    def __post_init__(self) -> None:
        self.l0 = self.body.length_m
        self.sign = 1.0 if self.to_length_m >= self.l0 else -1.0
        self.duration_s = abs(self.to_length_m - self.l0) / self.speed_m_s
        self.u = self.body.axis

    def state(self, tau: FloatArray) -> PartState:
        n = tau.shape[0]
        length = self.l0 + self.sign * self.speed_m_s * np.minimum(tau, self.duration_s)
        rate = np.where(tau < self.duration_s, self.sign * self.speed_m_s, 0.0)
        start = np.asarray(self.body.start_m, dtype=float)
        c = start + 0.5 * length[:, None] * self.u
        v = 0.5 * rate[:, None] * self.u
        perp = _EYE - np.outer(self.u, self.u)
        m = self.body.mass_kg
        j = (m / 12.0) * (length**2)[:, None, None] * perp
        jd = (m / 6.0) * (length * rate)[:, None, None] * perp
        z3 = np.zeros((n, 3))
        return PartState(m, c, v, z3, j, jd, z3.copy())

    def final(self) -> Body:
        return self.body.with_length(self.to_length_m)

    def body_at(self, tau_s: float) -> Body:
        return self.body.with_length(
            self.l0 + self.sign * self.speed_m_s * min(tau_s, self.duration_s))


@dataclass
class _RotateMotion(_Motion):
    body: Body
    axis: FloatArray
    pivot_m: FloatArray
    angle_rad: float
    rate_rad_s: float

    def __post_init__(self) -> None:
        self.u = self.axis / np.linalg.norm(self.axis)
        self.sign = 1.0 if self.angle_rad >= 0 else -1.0
        self.duration_s = abs(self.angle_rad) / self.rate_rad_s

    def state(self, tau: FloatArray) -> PartState:
        alpha = self.sign * self.rate_rad_s * np.minimum(tau, self.duration_s)
        r = rotation_matrix(self.u, alpha)  # (n, 3, 3)
        r0 = self.body.cg_m - self.pivot_m
        arm = r @ r0
        c = self.pivot_m + arm
        moving = tau < self.duration_s
        w = np.where(moving[:, None], self.sign * self.rate_rad_s * self.u, 0.0)
        v = _cross(w, arm)
        a = _cross(w, v)
        j0 = self.body.inertia_cg_kg_m2
        j = r @ j0 @ np.swapaxes(r, -1, -2)
        wx = skew(w)
        jd = wx @ j - j @ wx
        return PartState(self.body.mass_kg, c, v, a, j, jd, w)

    def final(self) -> Body:
        return self.body.rotated(rotation_matrix(self.u, self.angle_rad), self.pivot_m)

    def body_at(self, tau_s: float) -> Body:
        alpha = self.sign * self.rate_rad_s * min(tau_s, self.duration_s)
        return self.body.rotated(rotation_matrix(self.u, alpha), self.pivot_m)


# -- configuration over time -----------------------------------------------------------------


@dataclass(frozen=True)
class Configuration:
    """Composite mass properties at ``n`` instants (structure frame, SI).

    ``inertia_kg_m2`` is about the instantaneous system CG; ``relative_momentum_kg_m2_s`` is
    **h** of PHYSICS.md §5 about that CG; the ``*_rate`` fields are body-frame time derivatives
    (``None`` when not computed: :meth:`ConstructionSequence.sample` leaves them out).
    """

    t_s: FloatArray
    step_index: IntArray
    mass_kg: FloatArray
    cg_m: FloatArray
    cg_velocity_m_s: FloatArray
    inertia_kg_m2: FloatArray
    inertia_rate_kg_m2_s: FloatArray | None
    relative_momentum_kg_m2_s: FloatArray
    relative_momentum_rate_n_m: FloatArray | None

    @property
    def base_offset_m(self) -> FloatArray:
        """Position of the base body's frame origin relative to the system CG (eqs. 18, 20)."""
        return -self.cg_m

    @property
    def base_velocity_m_s(self) -> FloatArray:
        """Velocity of the base body relative to the system CG (eq. 20)."""
        return -self.cg_velocity_m_s


@dataclass
class _PreparedStep:
    index: int
    name: str
    start_s: float
    duration_s: float
    static_mass: float
    static_first: FloatArray  # Σ m c
    static_second: FloatArray  # Σ J + m(|c|²E - c cᵀ) about the origin
    motions: list[_Motion]
    present: tuple[str, ...]  # ids present during the step (after adds/removes)
    by_id: dict[str, _Motion]  # the motions, by the id of the part they move


_Props = tuple[float, FloatArray, FloatArray]


def _sums(bodies: Sequence[Body], cache: dict[int, _Props] | None = None
          ) -> tuple[float, FloatArray, FloatArray]:
    """Mass, first moment Σ m c and second moment about the origin of ``bodies``.

    ``cache`` maps ``id(body)`` to its (mass, CG, inertia): bodies are immutable and a
    sequence keeps every one alive, so each is computed once however many steps it stays.
    """
    if not bodies:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    props = []
    for b in bodies:
        p = cache.get(id(b)) if cache is not None else None
        if p is None:
            p = (b.mass_kg, b.cg_m, b.inertia_cg_kg_m2)
            if cache is not None:
                cache[id(b)] = p
        props.append(p)
    m = np.array([p[0] for p in props], dtype=float)
    c = np.array([p[1] for p in props], dtype=float)
    j = np.array([p[2] for p in props], dtype=float)
    return float(m.sum()), (m[:, None] * c).sum(axis=0), j.sum(axis=0) + parallel_axis(m, c).sum(0)


def check_one_action_per_component(step_index: int, actions: Sequence[object]) -> None:
    """Refuse a step whose actions name one component twice (one action per component per
    step), with the location of the second action."""
    touched: dict[str, int] = {}
    for ai, action in enumerate(actions):
        cid = getattr(action, "component_id", None)
        if cid is None:
            continue
        if cid in touched:
            raise SequenceError(
                ("steps", step_index, "actions", ai, "component_id"),
                f"component '{cid}' is already used by action {touched[cid]} of this step; "
                "one action per component per step",
            )
        touched[cid] = ai


class ConstructionSequence:
    """A structure and the steps that build it, prepared for evaluation at any instant.

    Parameters
    ----------
    initial
        The structure at t = 0: component id → body (at least one).
    steps
        Steps in order.

    Raises
    ------
    SequenceError
        If an action names a component that is not there, adds one that is, moves a part twice
        in one step, starts a path away from the part, extends something that is not a rod, or
        leaves the structure empty.
    """

    def __init__(self, initial: Mapping[str, Body], steps: Sequence[Step]) -> None:
        if not initial:
            raise SequenceError(
                ("components",), "the structure at t = 0 needs at least one component"
            )
        self.initial: dict[str, Body] = dict(initial)
        self.steps: list[Step] = list(steps)
        self._prepared: list[_PreparedStep] = []
        self._bodies_after: list[dict[str, Body]] = []
        bodies = dict(initial)
        self._props: dict[int, _Props] = {}
        t = 0.0
        for si, step in enumerate(self.steps):
            prepared, bodies = self._prepare(si, step, bodies, t, self._props)
            self._prepared.append(prepared)
            self._bodies_after.append(bodies)
            t += prepared.duration_s
        self.t_end_s = t

    # -- preparation ------------------------------------------------------------------------

    @staticmethod
    def _prepare(
        si: int, step: Step, bodies: dict[str, Body], start_s: float, cache: dict[int, _Props]
    ) -> tuple[_PreparedStep, dict[str, Body]]:
        bodies = dict(bodies)
        loc = ("steps", si, "actions")
        check_one_action_per_component(si, step.actions)
        # instants first: removes and adds at the step's start
        for ai, action in enumerate(step.actions):
            if isinstance(action, Remove):
                if action.component_id not in bodies:
                    raise SequenceError(
                        (*loc, ai, "component_id"),
                        f"unknown component '{action.component_id}': not in the structure at "
                        f"step {si}",
                    )
                del bodies[action.component_id]
            elif isinstance(action, Add):
                if action.component_id in bodies:
                    raise SequenceError(
                        (*loc, ai, "component", "id"),
                        f"component '{action.component_id}' is already in the structure",
                    )
                bodies[action.component_id] = action.body
        if not bodies:
            raise SequenceError((*loc,), f"step {si} leaves the structure empty")
        motions: dict[str, _Motion] = {}
        duration = 0.0
        for ai, action in enumerate(step.actions):
            if isinstance(action, Wait):
                duration = max(duration, action.duration_s)
                continue
            if isinstance(action, Add | Remove):
                continue
            cid = action.component_id
            if cid not in bodies:
                raise SequenceError(
                    (*loc, ai, "component_id"),
                    f"unknown component '{cid}': not in the structure at step {si}",
                )
            body = bodies[cid]
            motion: _Motion
            if isinstance(action, Move):
                ref = body.reference_point_m
                p0 = action.path_m[0]
                tol = 1e-6 * max(1.0, float(np.linalg.norm(ref)))
                if float(np.linalg.norm(p0 - ref)) > tol:
                    raise SequenceError(
                        (*loc, ai, "path_m", 0),
                        f"the path must start where '{cid}' is, at "
                        f"[{ref[0]:.6g}, {ref[1]:.6g}, {ref[2]:.6g}] m, not at "
                        f"[{p0[0]:.6g}, {p0[1]:.6g}, {p0[2]:.6g}] m",
                    )
                motion = _MoveMotion(body, np.asarray(action.path_m, float), action.speed_m_s)
            elif isinstance(action, Extend):
                if not isinstance(body, Rod):
                    raise SequenceError(
                        (*loc, ai, "component_id"),
                        f"only a rod can be extended; '{cid}' is not a rod",
                    )
                motion = _ExtendMotion(body, action.to_length_m, action.speed_m_s)
            else:
                motion = _RotateMotion(
                    body, np.asarray(action.axis, float), np.asarray(action.pivot_m, float),
                    action.angle_rad, action.rate_rad_s,
                )
            motions[cid] = motion
            duration = max(duration, motion.duration_s)
        static = [b for k, b in bodies.items() if k not in motions]
        sm, sf, ss = _sums(static, cache)
        prepared = _PreparedStep(
            si, step.name, start_s, duration, sm, sf, ss, list(motions.values()), tuple(bodies),
            dict(motions),
        )
        after = dict(bodies)
        for cid, mo in motions.items():
            after[cid] = mo.final()
        return prepared, after

    # -- queries ----------------------------------------------------------------------------

    @property
    def step_start_s(self) -> FloatArray:
        return np.array([p.start_s for p in self._prepared])

    @property
    def step_duration_s(self) -> FloatArray:
        return np.array([p.duration_s for p in self._prepared])

    def bodies_at(self, step_index: int, tau_s: float) -> dict[str, Body]:
        """The parts as they are at local time ``tau_s`` of step ``step_index`` (-1: t = 0).

        A moving part is where its motion has carried it at ``tau_s`` (at its start for
        ``tau_s`` = 0, at its end state once ``tau_s`` is past the motion's duration).
        """
        if step_index < 0:
            return dict(self.initial)
        if tau_s >= self._prepared[step_index].duration_s:
            return dict(self._bodies_after[step_index])
        before = self.initial if step_index == 0 else self._bodies_after[step_index - 1]
        out = {k: before[k] for k in self._prepared[step_index].present if k in before}
        for k in self._prepared[step_index].present:
            if k not in out:  # added in this step
                out[k] = next(
                    a.body for a in self.steps[step_index].actions
                    if isinstance(a, Add) and a.component_id == k
                )
        if tau_s > 0.0:
            for cid, mo in self._prepared[step_index].by_id.items():
                out[cid] = mo.body_at(tau_s)
        return out

    def initial_configuration(self) -> Configuration:
        """The structure at t = 0, before the first step (``step_index`` = -1)."""
        m, f, s = _sums(list(self.initial.values()), self._props)
        return self._assemble(
            np.zeros(1), np.full(1, -1, dtype=np.int64), np.full(1, m), np.tile(f, (1, 1)),
            np.tile(s, (1, 1, 1)), [],
        )

    def evaluate(self, step_index: int, tau_s: ArrayLike) -> Configuration:
        """Composite mass properties at step-local times ``tau_s`` of one step."""
        p = self._prepared[step_index]
        tau = np.atleast_1d(np.asarray(tau_s, dtype=float))
        n = tau.shape[0]
        states = [mo.state(tau) for mo in p.motions]
        mass = np.full(n, p.static_mass + sum(s.mass_kg for s in states))
        first = np.tile(p.static_first, (n, 1))
        second = np.tile(p.static_second, (n, 1, 1))
        for s in states:
            first = first + s.mass_kg * s.cg_m
            second = second + s.inertia_kg_m2 + parallel_axis(s.mass_kg, s.cg_m)
        return self._assemble(
            p.start_s + tau, np.full(n, step_index, dtype=np.int64), mass, first, second, states
        )

    @staticmethod
    def _assemble(
        t: FloatArray, idx: IntArray, mass: FloatArray, first: FloatArray, second: FloatArray,
        states: Sequence[PartState],
    ) -> Configuration:
        n = t.shape[0]
        cg = first / mass[:, None]
        inertia = second - parallel_axis(mass, cg)
        inertia = 0.5 * (inertia + np.swapaxes(inertia, -1, -2))
        first_rate = np.zeros((n, 3))
        first_acc = np.zeros((n, 3))
        second_rate = np.zeros((n, 3, 3))
        h = np.zeros((n, 3))
        h_rate = np.zeros((n, 3))
        for s in states:
            first_rate += s.mass_kg * s.cg_velocity_m_s
            first_acc += s.mass_kg * s.cg_acceleration_m_s2
            cv = np.sum(s.cg_m * s.cg_velocity_m_s, axis=-1)
            outer = s.cg_velocity_m_s[:, :, None] * s.cg_m[:, None, :]
            second_rate += s.inertia_rate_kg_m2_s + s.mass_kg * (
                2.0 * cv[:, None, None] * _EYE - outer - np.swapaxes(outer, -1, -2)
            )
            h += s.mass_kg * _cross(s.cg_m, s.cg_velocity_m_s)
            h += _matvec(s.inertia_kg_m2, s.rate_rad_s)
            h_rate += s.mass_kg * _cross(s.cg_m, s.cg_acceleration_m_s2)
            h_rate += _matvec(s.inertia_rate_kg_m2_s, s.rate_rad_s)
        cg_v = first_rate / mass[:, None]
        cg_a = first_acc / mass[:, None]
        if states:
            cvv = np.sum(cg * cg_v, axis=-1)
            outer = cg_v[:, :, None] * cg[:, None, :]
            inertia_rate = second_rate - mass[:, None, None] * (
                2.0 * cvv[:, None, None] * _EYE - outer - np.swapaxes(outer, -1, -2)
            )
            h = h - mass[:, None] * _cross(cg, cg_v)
            h_rate = h_rate - mass[:, None] * _cross(cg, cg_a)
        else:
            inertia_rate = second_rate
        return Configuration(t, idx, mass, cg, cg_v, inertia, inertia_rate, h, h_rate)

    def sample(self, samples_per_step: int) -> Configuration:
        """The structure at t = 0, then ``samples_per_step`` evenly spaced instants of every
        step from its start to its end inclusive (one instant for a step of zero duration).

        Vectorised over the whole history (the static parts of every step are broadcast, each
        moving part adds its own samples), so a 10,000-instant history costs a few
        milliseconds. The rate fields are not computed (``None``); use :meth:`evaluate` for them.
        """
        if samples_per_step < 2:
            raise ValueError("samples_per_step must be at least 2")
        steps = self._prepared
        counts = np.array([1] + [samples_per_step if p.duration_s > 0 else 1 for p in steps])
        offsets = np.concatenate([[0], np.cumsum(counts)])
        n = int(offsets[-1])
        m0, f0, s0 = _sums(list(self.initial.values()), self._props)
        mass = np.repeat(np.array([m0] + [p.static_mass for p in steps]), counts)
        first = np.repeat(np.array([f0] + [p.static_first for p in steps]), counts, axis=0)
        second = np.repeat(np.array([s0] + [p.static_second for p in steps]), counts, axis=0)
        idx = np.repeat(np.arange(-1, len(steps), dtype=np.int64), counts)
        t = np.zeros(n)
        first_rate = np.zeros((n, 3))
        h = np.zeros((n, 3))
        for k, p in enumerate(steps):
            sl = slice(int(offsets[k + 1]), int(offsets[k + 2]))
            tau = np.linspace(0.0, p.duration_s, int(counts[k + 1]))
            t[sl] = p.start_s + tau
            for mo in p.motions:
                st = mo.state(tau)
                mass[sl] += st.mass_kg
                first[sl] += st.mass_kg * st.cg_m
                second[sl] += st.inertia_kg_m2 + parallel_axis(st.mass_kg, st.cg_m)
                first_rate[sl] += st.mass_kg * st.cg_velocity_m_s
                h[sl] += st.mass_kg * _cross(st.cg_m, st.cg_velocity_m_s)
                h[sl] += _matvec(st.inertia_kg_m2, st.rate_rad_s)
        cg = first / mass[:, None]
        inertia = second - parallel_axis(mass, cg)
        inertia = 0.5 * (inertia + np.swapaxes(inertia, -1, -2))
        cg_v = first_rate / mass[:, None]
        h = h - mass[:, None] * _cross(cg, cg_v)
        return Configuration(t, idx, mass, cg, cg_v, inertia, None, h, None)

    def locate(self, t_s: float) -> tuple[int, float]:
        """``(step_index, tau_s)`` of absolute time ``t_s`` (the later step at a boundary;
        past the end, the last step at its end)."""
        if not self._prepared or (t_s <= 0.0 and self._prepared[0].duration_s == 0.0):
            return (0 if self._prepared else -1), 0.0
        starts = self.step_start_s
        k = int(np.searchsorted(starts, t_s, side="right") - 1)
        k = min(max(k, 0), len(starts) - 1)
        return k, min(t_s - starts[k], self._prepared[k].duration_s)


def degrees(x: float) -> float:
    """Radians to degrees (helper for messages)."""
    return math.degrees(x)
