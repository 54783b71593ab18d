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

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orbitwright.physics.mass_properties import Body, Rod, parallel_axis
from orbitwright.physics.rotations import rotation_matrix, skew

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_EYE = np.eye(3)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of ``(n, 3)`` arrays (``numpy.cross`` without its overhead)."""
    out = np.empty(np.broadcast(a, b).shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _matvec(m: FloatArray, v: FloatArray) -> FloatArray:
    """Row-wise ``m @ v`` for ``(n, 3, 3)`` and ``(n, 3)``."""
    return np.asarray((m @ v[..., None])[..., 0])


def _local_times(durations: FloatArray, counts: IntArray, samples: int) -> FloatArray:
    """Step-local sample times, step after step: ``samples`` evenly spaced from 0 to the
    duration inclusive (``numpy.linspace``) where ``counts`` is more than one, else one at 0."""
    tau = np.zeros(int(counts.sum()))
    lasting = counts > 1
    tau[np.repeat(lasting, counts)] = np.linspace(0.0, durations[lasting], samples, axis=-1).ravel()
    return tau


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
    """Mass properties of moving parts at ``n`` instants; row ``i`` is one part at one
    step-local time (a batch may hold several parts of one kind, see :meth:`_Motion.states`).
    A quantity that is the same at every instant may come as a single row that broadcasts."""

    mass_kg: FloatArray  # (n,)
    cg_m: FloatArray  # (n, 3)
    cg_velocity_m_s: FloatArray  # (n, 3)
    cg_acceleration_m_s2: FloatArray | None  # (n, 3); None unless asked for (``rates``)
    inertia_kg_m2: FloatArray  # (n, 3, 3) about own CG
    inertia_rate_kg_m2_s: FloatArray | None  # (n, 3, 3); None unless asked for (``rates``)
    rate_rad_s: FloatArray  # (n, 3) angular velocity relative to the base


def _per_row(values: Sequence[ArrayLike], which: IntArray) -> FloatArray:
    """``values[which[i]]`` for every row ``i``: the parameter of the motion row ``i`` is of
    (for a single motion, its value as one row, which broadcasts over all)."""
    if len(values) == 1:
        return np.asarray(values[0], dtype=float)[None]
    return np.take(np.asarray(values, dtype=float), which, axis=0)


class _Motion:
    """A part's prescribed motion during one step.

    :meth:`states` evaluates several motions of one kind at once: row ``i`` of ``tau`` is a
    step-local time of motion ``which[i]``, so that a whole history costs one call per kind of
    motion instead of one per step. Every row is computed with the same operations as a motion
    alone would be.
    """

    duration_s: float
    body: Body

    @classmethod
    def states(cls, motions: Sequence[Any], tau: FloatArray, which: IntArray,
               rates: bool = True) -> PartState:
        """Mass properties of ``motions[which[i]]`` at step-local time ``tau[i]``; the CG
        acceleration and the inertia rate only with ``rates``."""
        raise NotImplementedError

    def state(self, tau: FloatArray) -> PartState:
        """Mass properties of the part over step-local times ``tau``, rates included."""
        return self.states([self], tau, np.zeros(tau.shape[0], dtype=np.int64))

    def final(self) -> Body:
        raise NotImplementedError

    def body_at(self, tau_s: float) -> Body:
        """The part as it is at step-local time ``tau_s`` (its end state past the motion)."""
        raise NotImplementedError


@dataclass
class _MoveMotion(_Motion):
    r"""Carried along straight segments at constant speed :math:`v`: at arc length
    :math:`s = \min(v\tau, s_{end})` on segment k (from waypoint :math:`\mathbf{p}_k`, unit
    direction :math:`\mathbf{d}_k`, at arc length :math:`s_k`) the CG is
    :math:`\mathbf{c}_0 + \mathbf{p}_k + (s - s_k)\mathbf{d}_k - \mathbf{p}_0`, its velocity
    :math:`v\mathbf{d}_k` while moving."""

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
        self.cg0, self.j0 = self.body.cg_m, self.body.inertia_cg_kg_m2

    @staticmethod
    def _along(motions: Sequence[_MoveMotion], which: IntArray, s: FloatArray
               ) -> tuple[FloatArray, FloatArray]:
        """Point at arc length ``s`` on the path of ``motions[which]`` and the unit direction
        of its segment (the segment is the number of waypoints passed, the last one at the
        end of the path)."""
        size = max(len(m.cum) for m in motions)
        cum = np.full((len(motions), size), np.inf)  # past a path's end: never passed
        path = np.zeros((len(motions), size, 3))
        dirs = np.zeros((len(motions), size - 1, 3))
        for i, m in enumerate(motions):
            cum[i, : len(m.cum)], path[i, : len(m.cum)], dirs[i, : len(m.dirs)] = (
                m.cum, m.path_m, m.dirs)
        last = np.take(np.array([len(m.seg_len) - 1 for m in motions]), which)
        k = np.minimum(np.sum(np.take(cum, which, axis=0)[:, 1:] <= s[:, None], axis=1), last)
        at = which * size + k  # waypoint k of the row's path, in the flattened arrays
        direction = np.take(dirs.reshape(-1, 3), which * (size - 1) + k, axis=0)
        pos = np.take(path.reshape(-1, 3), at, axis=0) + (
            s - np.take(cum.reshape(-1), at))[:, None] * direction
        return pos, direction

    @classmethod
    def states(cls, motions: Sequence[_MoveMotion], tau: FloatArray, which: IntArray,
               rates: bool = True) -> PartState:
        n = tau.shape[0]
        speed = _per_row([m.speed_m_s for m in motions], which)
        s = np.minimum(speed * tau, _per_row([m.cum[-1] for m in motions], which))
        pos, direction = cls._along(motions, which, s)
        moving = (tau < _per_row([m.duration_s for m in motions], which))[:, None]
        c = _per_row([m.cg0 for m in motions], which) + (
            pos - _per_row([m.path_m[0] for m in motions], which))
        v = np.where(moving, speed[:, None] * direction, 0.0)
        j = _per_row([m.j0 for m in motions], which)
        mass = _per_row([m.body.mass_kg for m in motions], which)
        a, jd = (np.zeros((n, 3)), np.zeros((n, 3, 3))) if rates else (None, None)
        return PartState(mass, c, v, a, j, jd, np.zeros((n, 3)))

    def final(self) -> Body:
        return self.body.translated(self.path_m[-1] - self.path_m[0])

    def body_at(self, tau_s: float) -> Body:
        s = np.array([min(self.speed_m_s * tau_s, self.cum[-1])])
        pos, _ = self._along([self], np.zeros(1, dtype=np.int64), s)
        return self.body.translated(pos[0] - self.path_m[0])


@dataclass
class _ExtendMotion(_Motion):
    r"""A rod deploying from its fixed start along its axis :math:`\mathbf{u}` at speed
    :math:`\pm v` to length :math:`L(\tau) = L_0 \pm v\min(\tau, T)`; its mass stays uniform over
    the length, so :math:`\mathbf{c} = \mathbf{s} + \tfrac12 L\mathbf{u}` and
    :math:`\mathbf{J} = \tfrac{m}{12}L^2(E - \mathbf{u}\mathbf{u}^T)`."""

    body: Rod
    to_length_m: float
    speed_m_s: float

    def __post_init__(self) -> None:
        self.l0 = self.body.length_m
        self.sign = 1.0 if self.to_length_m >= self.l0 else -1.0
        self.duration_s = abs(self.to_length_m - self.l0) / self.speed_m_s
        self.u = self.body.axis
        self.perp = _EYE - np.outer(self.u, self.u)
        self.start = np.asarray(self.body.start_m, dtype=float)

    @classmethod
    def states(cls, motions: Sequence[_ExtendMotion], tau: FloatArray, which: IntArray,
               rates: bool = True) -> PartState:
        n = tau.shape[0]
        duration = _per_row([m.duration_s for m in motions], which)
        speed = _per_row([m.sign * m.speed_m_s for m in motions], which)  # signed
        length = _per_row([m.l0 for m in motions], which) + speed * np.minimum(tau, duration)
        rate = np.where(tau < duration, speed, 0.0)
        start = _per_row([m.start for m in motions], which)
        u = _per_row([m.u for m in motions], which)
        c = start + 0.5 * length[:, None] * u
        v = 0.5 * rate[:, None] * u
        perp = _per_row([m.perp for m in motions], which)
        mass = _per_row([m.body.mass_kg for m in motions], which)
        j = (mass / 12.0)[:, None, None] * (length**2)[:, None, None] * perp
        if not rates:
            return PartState(mass, c, v, None, j, None, np.zeros((n, 3)))
        jd = (mass / 6.0)[:, None, None] * (length * rate)[:, None, None] * perp
        return PartState(mass, c, v, np.zeros((n, 3)), j, jd, np.zeros((n, 3)))

    def final(self) -> Body:
        return self.body.with_length(self.to_length_m)

    def body_at(self, tau_s: float) -> Body:
        return self.body.with_length(
            self.l0 + self.sign * self.speed_m_s * min(tau_s, self.duration_s))


@dataclass
class _RotateMotion(_Motion):
    r"""Turned rigidly by :math:`\alpha(\tau) = \pm\omega\min(\tau, T)` about the unit axis
    :math:`\mathbf{u}` through the pivot :math:`\mathbf{p}`:
    :math:`\mathbf{c} = \mathbf{p} + R(\mathbf{c}_0 - \mathbf{p})`,
    :math:`\mathbf{J} = R\mathbf{J}_0R^T`, with Rodrigues' formula
    :math:`R = E + \sin\alpha\,[\mathbf{u}]_\times + (1 - \cos\alpha)[\mathbf{u}]_\times^2`
    (:func:`orbitwright.physics.rotations.rotation_matrix`)."""

    body: Body
    axis: FloatArray
    pivot_m: FloatArray
    angle_rad: float
    rate_rad_s: float

    def __post_init__(self) -> None:
        self.u = self.axis / np.linalg.norm(self.axis)
        self.sign = 1.0 if self.angle_rad >= 0 else -1.0
        self.duration_s = abs(self.angle_rad) / self.rate_rad_s
        # [u]x and [u]x² as rotation_matrix builds them (it normalises its axis again)
        self.ux = skew(self.u / np.linalg.norm(self.u))
        self.ux2 = self.ux @ self.ux
        self.arm0 = self.body.cg_m - self.pivot_m
        self.omega = self.sign * self.rate_rad_s * self.u
        self.j0 = self.body.inertia_cg_kg_m2

    @classmethod
    def states(cls, motions: Sequence[_RotateMotion], tau: FloatArray, which: IntArray,
               rates: bool = True) -> PartState:
        duration = _per_row([m.duration_s for m in motions], which)
        rate = _per_row([m.sign * m.rate_rad_s for m in motions], which)  # signed
        alpha = (rate * np.minimum(tau, duration))[:, None, None]
        r = (_EYE + np.sin(alpha) * _per_row([m.ux for m in motions], which)
             + (1.0 - np.cos(alpha)) * _per_row([m.ux2 for m in motions], which))
        arm = _matvec(r, _per_row([m.arm0 for m in motions], which))
        c = _per_row([m.pivot_m for m in motions], which) + arm
        w = np.where((tau < duration)[:, None], _per_row([m.omega for m in motions], which), 0.0)
        v = _cross(w, arm)
        j0 = _per_row([m.j0 for m in motions], which)
        j = r @ j0 @ np.swapaxes(r, -1, -2)
        mass = _per_row([m.body.mass_kg for m in motions], which)
        if not rates:
            return PartState(mass, c, v, None, j, None, w)
        wx = skew(w)
        return PartState(mass, c, v, _cross(w, v), j, wx @ j - j @ wx, w)

    def final(self) -> Body:
        return self.body.rotated(rotation_matrix(self.u, self.angle_rad), self.pivot_m)

    def body_at(self, tau_s: float) -> Body:
        alpha = self.sign * self.rate_rad_s * min(tau_s, self.duration_s)
        return self.body.rotated(rotation_matrix(self.u, alpha), self.pivot_m)


# -- what moving parts add ---------------------------------------------------------------------


@dataclass(frozen=True)
class _RateTerms:
    r"""What each row of a batch of moving parts adds to the rates and to **h**:
    :math:`m\dot{\mathbf{c}}`, :math:`m\ddot{\mathbf{c}}`, the rate of the second moment
    :math:`\dot{\mathbf{J}} + m(2\,\mathbf{c}\cdot\dot{\mathbf{c}}\,E
    - \dot{\mathbf{c}}\mathbf{c}^T - \mathbf{c}\dot{\mathbf{c}}^T)`, and the four parts of
    **h** and its rate (:math:`m\mathbf{c}\times\dot{\mathbf{c}}`,
    :math:`\mathbf{J}\boldsymbol\omega`, :math:`m\mathbf{c}\times\ddot{\mathbf{c}}`,
    :math:`\dot{\mathbf{J}}\boldsymbol\omega`; PHYSICS.md §5)."""

    first_rate: FloatArray
    first_acc: FloatArray
    second_rate: FloatArray
    h_orbit: FloatArray
    h_spin: FloatArray
    h_rate_orbit: FloatArray
    h_rate_spin: FloatArray


@dataclass(frozen=True)
class _Terms:
    r"""What each row of a batch of moving parts (:meth:`_Motion.states`) adds to the sums of
    :meth:`ConstructionSequence.evaluate`: :math:`m\mathbf{c}`, :math:`\mathbf{J}` and the
    Steiner term :math:`m(|\mathbf{c}|^2E - \mathbf{c}\mathbf{c}^T)`; the rates when asked
    for."""

    first: FloatArray
    inertia: FloatArray
    steiner: FloatArray
    rates: _RateTerms | None


def _part_terms(s: PartState) -> _Terms:
    """:class:`_Terms` of every row of ``s`` (with its rates when ``s`` has them), row by row
    the same operations as for one part alone."""
    m = s.mass_kg[:, None]
    acc, jd = s.cg_acceleration_m_s2, s.inertia_rate_kg_m2_s
    rates = None
    if acc is not None and jd is not None:
        cv = np.sum(s.cg_m * s.cg_velocity_m_s, axis=-1)
        outer = s.cg_velocity_m_s[:, :, None] * s.cg_m[:, None, :]
        rates = _RateTerms(
            m * s.cg_velocity_m_s, m * acc,
            jd + m[..., None] * (2.0 * cv[:, None, None] * _EYE - outer
                                 - np.swapaxes(outer, -1, -2)),
            m * _cross(s.cg_m, s.cg_velocity_m_s), _matvec(s.inertia_kg_m2, s.rate_rad_s),
            m * _cross(s.cg_m, acc), _matvec(jd, s.rate_rad_s),
        )
    return _Terms(m * s.cg_m, s.inertia_kg_m2, parallel_axis(s.mass_kg, s.cg_m), rates)


def _step_terms(motions: Sequence[_Motion], tau: FloatArray, rates: bool
                ) -> list[tuple[_Terms, int]]:
    """For each of a step's ``motions``, in order: the terms of its kind's batch at the times
    ``tau`` (one :meth:`_Motion.states` call per kind) and its place ``j`` in the batch (its
    rows are ``j n … (j + 1) n - 1``)."""
    kinds: dict[type[_Motion], list[int]] = {}
    for i, mo in enumerate(motions):
        kinds.setdefault(type(mo), []).append(i)
    n = tau.shape[0]
    placed: dict[int, tuple[_Terms, int]] = {}
    for kind, members in kinds.items():
        which = np.repeat(np.arange(len(members), dtype=np.int64), n)
        terms = _part_terms(kind.states([motions[i] for i in members], np.tile(tau, len(members)),
                                        which, rates=rates))
        for j, i in enumerate(members):
            placed[i] = (terms, j)
    return [placed[i] for i in range(len(motions))]


@dataclass
class _Rates:
    """The running sums of the rates and of **h** over a step's moving parts."""

    first_rate: FloatArray
    first_acc: FloatArray
    second_rate: FloatArray
    h: FloatArray
    h_rate: FloatArray

    @classmethod
    def zeros(cls, n: int) -> _Rates:
        return cls(np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3)),
                   np.zeros((n, 3)))

    def add(self, t: _RateTerms, row: Callable[[FloatArray], FloatArray]) -> None:
        """Add one part's rows of ``t`` (``row`` picks them), in the order of the sums."""
        self.first_rate += row(t.first_rate)
        self.first_acc += row(t.first_acc)
        self.second_rate += row(t.second_rate)
        self.h += row(t.h_orbit)
        self.h += row(t.h_spin)
        self.h_rate += row(t.h_rate_orbit)
        self.h_rate += row(t.h_rate_spin)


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


def _about_cg(mass: FloatArray, first: FloatArray, second: FloatArray
              ) -> tuple[FloatArray, FloatArray]:
    r"""The CG :math:`\mathbf{C} = \mathbf{F}/M` and the inertia about it,
    :math:`\mathbf{S} - M(|\mathbf{C}|^2E - \mathbf{C}\mathbf{C}^T)` made exactly symmetric,
    from the mass, first moment and second moment about the origin."""
    cg = first / mass[:, None]
    inertia = second - parallel_axis(mass, cg)
    return cg, 0.5 * (inertia + np.swapaxes(inertia, -1, -2))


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
            np.tile(s, (1, 1, 1)), None,
        )

    def evaluate(self, step_index: int, tau_s: ArrayLike) -> Configuration:
        """Composite mass properties at step-local times ``tau_s`` of one step."""
        p = self._prepared[step_index]
        tau = np.atleast_1d(np.asarray(tau_s, dtype=float))
        mass, first, second, rates = self._moments(p, tau, rates=True)
        return self._assemble(p.start_s + tau, np.full(tau.shape[0], step_index, dtype=np.int64),
                              mass, first, second, rates)

    def inertia_at(self, step_index: int, tau_s: ArrayLike) -> FloatArray:
        r"""``evaluate(step_index, tau_s).inertia_kg_m2`` alone, bit for bit, without the
        rates and **h**: the inertia about the instantaneous CG,
        :math:`\mathbf{I} = \mathbf{S} - M(|\mathbf{C}|^2E - \mathbf{C}\mathbf{C}^T)` with
        :math:`\mathbf{S}` the second moment about the origin (PHYSICS.md §5). What the
        exact worst margin's Brent refinement asks for, one instant at a time."""
        p = self._prepared[step_index]
        tau = np.atleast_1d(np.asarray(tau_s, dtype=float))
        mass, first, second, _ = self._moments(p, tau, rates=False)
        return _about_cg(mass, first, second)[1]

    @staticmethod
    def _moments(p: _PreparedStep, tau: FloatArray, rates: bool
                 ) -> tuple[FloatArray, FloatArray, FloatArray, _Rates | None]:
        r"""Mass, first and second moments about the origin of step ``p`` at ``tau`` (and the
        running sums of the rates when asked for).

        The moving parts of one kind are evaluated together (:func:`_step_terms`), then added
        to the sums part after part in the step's order, as one part at a time would be: the
        same numbers, bit for bit, at a fraction of the cost for a single instant."""
        n = tau.shape[0]
        mass = np.full(n, p.static_mass + sum(mo.body.mass_kg for mo in p.motions))
        first = np.tile(p.static_first, (n, 1))
        second = np.tile(p.static_second, (n, 1, 1))
        sums = _Rates.zeros(n) if rates and p.motions else None
        for terms, j in _step_terms(p.motions, tau, rates):
            def row(a: FloatArray, j: int = j) -> FloatArray:
                return a if a.shape[0] == 1 else a[j * n:(j + 1) * n]
            first = first + row(terms.first)
            second = second + row(terms.inertia) + row(terms.steiner)
            if sums is not None:
                assert terms.rates is not None
                sums.add(terms.rates, row)
        return mass, first, second, sums

    @staticmethod
    def _assemble(
        t: FloatArray, idx: IntArray, mass: FloatArray, first: FloatArray, second: FloatArray,
        rates: _Rates | None,
    ) -> Configuration:
        n = t.shape[0]
        cg, inertia = _about_cg(mass, first, second)
        if rates is None:
            zero3 = np.zeros((n, 3))
            return Configuration(t, idx, mass, cg, zero3, inertia, np.zeros((n, 3, 3)),
                                 np.zeros((n, 3)), np.zeros((n, 3)))
        cg_v = rates.first_rate / mass[:, None]
        cg_a = rates.first_acc / mass[:, None]
        cvv = np.sum(cg * cg_v, axis=-1)
        outer = cg_v[:, :, None] * cg[:, None, :]
        inertia_rate = rates.second_rate - mass[:, None, None] * (
            2.0 * cvv[:, None, None] * _EYE - outer - np.swapaxes(outer, -1, -2)
        )
        h = rates.h - mass[:, None] * _cross(cg, cg_v)
        h_rate = rates.h_rate - mass[:, None] * _cross(cg, cg_a)
        return Configuration(t, idx, mass, cg, cg_v, inertia, inertia_rate, h, h_rate)

    def sample(self, samples_per_step: int) -> Configuration:
        """The structure at t = 0, then ``samples_per_step`` evenly spaced instants of every
        step from its start to its end inclusive (one instant for a step of zero duration).

        Vectorised over the whole history: a step where nothing moves is computed once and
        repeated over its instants, and the moving parts of one kind are evaluated together
        (:meth:`_motion_batches`), so a 10,000-instant history costs a few milliseconds. The
        rate fields are not computed (``None``); use :meth:`evaluate` for them.
        """
        if samples_per_step < 2:
            raise ValueError("samples_per_step must be at least 2")
        steps = self._prepared
        counts = np.array([1] + [samples_per_step if p.duration_s > 0 else 1 for p in steps])
        durations = np.array([0.0] + [p.duration_s for p in steps])
        tau = _local_times(durations, counts, samples_per_step)
        t = np.repeat(np.array([0.0] + [p.start_s for p in steps]), counts) + tau
        idx = np.repeat(np.arange(-1, len(steps), dtype=np.int64), counts)
        # the instants computed: every one of a step with motions, the first of any other
        moves = np.array([False] + [bool(p.motions) for p in steps])
        computed = np.repeat(moves, counts)
        computed[np.cumsum(counts) - counts] = True
        repeats = np.diff(np.append(np.flatnonzero(computed), len(t)))
        columns = self._composite(tau[computed], np.where(moves, counts, 1))
        mass, cg, cg_v, inertia, h = (np.repeat(c, repeats, axis=0) for c in columns)
        return Configuration(t, idx, mass, cg, cg_v, inertia, None, h, None)

    def _composite(self, tau: FloatArray, counts: IntArray
                   ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        r"""Mass, CG, CG velocity, inertia about the CG and **h** at step-local times ``tau``:
        ``counts[0]`` instants of the initial structure, then ``counts[k + 1]`` of step k.

        Each instant sums the static parts of its step (prepared) and its moving parts
        (parallel-axis theorem about the origin, then moved to the CG):
        :math:`\mathbf{I} = \sum_i[\mathbf{J}_i + m_i(|\mathbf{c}_i|^2E
        - \mathbf{c}_i\mathbf{c}_i^T)] - M(|\mathbf{C}|^2E - \mathbf{C}\mathbf{C}^T)`,
        :math:`\mathbf{h} = \sum_i[m_i\mathbf{c}_i\times\dot{\mathbf{c}}_i
        + \mathbf{J}_i\boldsymbol\omega_i] - M\mathbf{C}\times\dot{\mathbf{C}}`.
        """
        steps = self._prepared
        offsets = np.concatenate([[0], np.cumsum(counts)])
        m0, f0, s0 = _sums(list(self.initial.values()), self._props)
        mass = np.repeat(np.array([m0] + [p.static_mass for p in steps]), counts)
        first = np.repeat(np.array([f0] + [p.static_first for p in steps]), counts, axis=0)
        second = np.repeat(np.array([s0] + [p.static_second for p in steps]), counts, axis=0)
        first_rate = np.zeros((len(tau), 3))
        h = np.zeros((len(tau), 3))
        for rows, st in self._motion_batches(tau, offsets):
            m = st.mass_kg[:, None]
            mass[rows] += st.mass_kg
            first[rows] += m * st.cg_m
            second[rows] += st.inertia_kg_m2 + parallel_axis(st.mass_kg, st.cg_m)
            first_rate[rows] += m * st.cg_velocity_m_s
            h[rows] += m * _cross(st.cg_m, st.cg_velocity_m_s)
            # J ω is ±0 where ω = 0, and x ± 0 = x for any x but -0, which a sum that
            # starts at +0 never is: a batch that does not turn adds nothing
            if np.any(st.rate_rad_s):
                h[rows] += _matvec(st.inertia_kg_m2, st.rate_rad_s)
        cg, inertia = _about_cg(mass, first, second)
        cg_v = first_rate / mass[:, None]
        h = h - mass[:, None] * _cross(cg, cg_v)
        return mass, cg, cg_v, inertia, h

    def _motion_batches(self, tau: FloatArray, offsets: IntArray
                        ) -> Iterator[tuple[IntArray, PartState]]:
        """The moving parts of every step at their sample times ``tau`` (rows
        ``offsets[k + 1]:offsets[k + 2]`` for step k), one batch per kind of motion and place
        in the step's list of motions: the first motions of all steps come before the second
        ones, so that every instant adds its parts in the order :meth:`evaluate` does."""
        batches: dict[tuple[int, type[_Motion]], list[tuple[int, _Motion]]] = {}
        for k, p in enumerate(self._prepared):
            for place, mo in enumerate(p.motions):
                batches.setdefault((place, type(mo)), []).append((k, mo))
        for (_, kind), members in sorted(batches.items(), key=lambda b: b[0][0]):
            ranges = [np.arange(offsets[k + 1], offsets[k + 2]) for k, _ in members]
            rows = np.concatenate(ranges)
            which = np.repeat(np.arange(len(members)), [len(r) for r in ranges])
            yield rows, kind.states([mo for _, mo in members], tau[rows], which, rates=False)

    def locate(self, t_s: float) -> tuple[int, float]:
        """``(step_index, tau_s)`` of absolute time ``t_s`` (the later step at a boundary;
        past the end, the last step at its end)."""
        if not self._prepared or (t_s <= 0.0 and self._prepared[0].duration_s == 0.0):
            return (0 if self._prepared else -1), 0.0
        starts = self.step_start_s
        k = int(np.searchsorted(starts, t_s, side="right") - 1)
        k = min(max(k, 0), len(starts) - 1)
        return k, min(t_s - starts[k], self._prepared[k].duration_s)
