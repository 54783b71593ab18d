r"""Dynamic multibody: bodies on compliant joints in gravity gradient (paper §III.A, E).

The third tier of the attitude simulation, after the rigid body and the kinematic multibody of
:mod:`orbitwright.physics.dynamics`. Here the motion of the parts relative to the base is *not*
prescribed: each part hangs on a joint with springs and dampers, the orbital loads act on every
body, and the joint motion is solved together with the attitude (paper eqs. (13)-(17), the case
of §III.E, Fig. 14).

Model
-----
*Bodies.* Components without a joint form the **base body** (one rigid body, index 0). Every
component with a joint is a body of its own, attached to its *parent* (another jointed
component, or the base). Parents form a tree: a *chain* (each body on the previous one, paper
Fig. 6) and an *octopus* (every body on the base, Fig. 7) are its two extreme shapes.

*Joints* (paper §III.A: "a single degree of freedom for translation along the body axis to
which it connects and three degrees of freedom for rotation"). In the order parent → child:

1. a slide :math:`s` along the attachment axis :math:`\hat{\mathbf u}` (fixed in the parent);
2. a hinge :math:`\beta_x` about the joint's x axis (fixed in the parent), through the pivot
   :math:`\mathbf a + s\hat{\mathbf u}` (:math:`\mathbf a` the anchor);
3. a hinge :math:`\beta_y` about y as turned by :math:`\beta_x`;
4. a hinge :math:`\beta_z` about z as turned by :math:`\beta_x, \beta_y`.

So the child turns relative to its parent by the active rotation
:math:`R_J = R_x(\beta_x)R_y(\beta_y)R_z(\beta_z)` (an intrinsic x-y-z sequence, a gimbal: it
is singular, and the dynamics with it, where :math:`|\beta_y| \to 90°`; the engine stops
before that). Each coordinate :math:`\eta \in \{s, \beta_x, \beta_y, \beta_z\}` has a spring
:math:`K` and a damper :math:`C` acting on its deflection from a *setpoint* :math:`\eta_r(t)`:
the generalised force is :math:`-K(\eta - \eta_r) - C(\dot\eta - \dot\eta_r)` (N, N·m). The
setpoint is zero unless the plan moves the part along its joint: a ``move`` along the
attachment axis drives :math:`s_r(t)`, a ``rotate`` about a hinge axis drives that
:math:`\beta_r(t)` (the paper's appendages that "extend vertically with a given speed"). An
infinite stiffness **locks** a coordinate: it *is* its setpoint, so a move or rotation of a
locked coordinate is a prescribed motion (a rigid drive: the robot-arm slew of paper Fig. 13)
whose rate and position enter the kinematics but which is no generalised speed (below).

*Reference coordinates.* Every body is described in the structure frame as it is when every
joint coordinate is zero; for the structure at t = 0 that is the plan's geometry. Body
:math:`i` is then placed by :math:`\mathbf x = R_i\mathbf r + \mathbf t_i` (base axes), with
:math:`R_i = R_{p}R_J`, pivot :math:`\mathbf P_i = R_p(\mathbf a_i + s_i\hat{\mathbf u}_i) +
\mathbf t_p` and :math:`\mathbf t_i = \mathbf P_i - R_i\mathbf a_i`. A part attached later is
given in the structure frame of that moment with its parent at its setpoints; it joins with
zero deflection, moving with its parent.

Equations of motion
-------------------
*Coordinates.* The system CG moves on the circular orbit, paper eq. (13), and stays the origin:
eq. (17), :math:`\sum m_i\boldsymbol\rho_i = 0` with :math:`\boldsymbol\rho_i` the CG of body
:math:`i` from the system CG, fixes the base's position, so the coordinates are only the base
attitude (scalar-first quaternion of :math:`C_{BL}`, as in :mod:`~orbitwright.physics.dynamics`)
and the free joint coordinates :math:`\boldsymbol\eta`. The generalised speeds are
:math:`\mathbf u = [\boldsymbol\omega_0, \dot{\boldsymbol\eta}]`, with
:math:`\boldsymbol\omega_0` the base's inertial rate in base axes. *Prescribed* coordinates
(locked ones away from zero or moving) take part in the kinematics below with their setpoints'
values and rates (constant within a segment, so no acceleration of their own); the equations
are then the rows and columns of the free coordinates only — Kane's equations with rheonomic
constraints, whose velocity products carry the prescribed rates (Kane & Levinson 1985, §4.4).
Rods that extend change shape in a prescribed way too (*Extension*).

*Velocities.* With :math:`\hat{\mathbf g}_d` the axis of joint coordinate :math:`d` and
:math:`\mathbf P_d` its pivot (base axes), and :math:`\mathcal A(i)` the coordinates between
body :math:`i` and the base, the velocities relative to the base frame are

.. math::
    \boldsymbol\omega_i^{B} = \sum_{d\in\mathcal A(i),\,\text{hinge}}\hat{\mathbf g}_d\dot\eta_d,
    \qquad
    \dot{\mathbf c}_i^{B} = \sum_{d\in\mathcal A(i)} \mathbf L_{id}\,\dot\eta_d,\quad
    \mathbf L_{id} = \begin{cases}\hat{\mathbf g}_d\times(\mathbf c_i - \mathbf P_d)&
    \text{hinge}\\ \hat{\mathbf g}_d & \text{slide}\end{cases}

and the inertial ones (base axes) :math:`\mathbf v_i = \boldsymbol\omega_0\times\boldsymbol
\rho_i + \dot{\boldsymbol\rho}_i`, :math:`\boldsymbol\Omega_i = \boldsymbol\omega_0 +
\boldsymbol\omega_i^B`, :math:`\dot{\boldsymbol\rho}_i = \dot{\mathbf c}_i^B -
\sum_j m_j\dot{\mathbf c}_j^B / M`. Both are linear in **u**:
:math:`\mathbf v_i = V_i\mathbf u`, :math:`\boldsymbol\Omega_i = W_i\mathbf u`.

*Kane's equations* (Kane & Levinson 1985, ch. 6) project the Newton-Euler equations of every
body (paper eqs. (15), (16); the joint reactions :math:`\mathbf f_i, \mathbf n_i` drop out)
on the partial velocities:

.. math::
    \underbrace{\sum_i \left(m_iV_i^TV_i + W_i^T\mathbf J_iW_i\right)}_{\mathbf M(\mathbf q)}
    \dot{\mathbf u} = \sum_i V_i^T\left(\mathbf f_i - m_i\bar{\mathbf a}_i\right)
    + W_i^T\left(\boldsymbol\tau_i - \mathbf J_i\bar{\boldsymbol\alpha}_i
    - \boldsymbol\Omega_i\times\mathbf J_i\boldsymbol\Omega_i\right)
    + \begin{bmatrix}0\\ -K(\boldsymbol\eta - \boldsymbol\eta_r)
    - C(\dot{\boldsymbol\eta} - \dot{\boldsymbol\eta}_r)\end{bmatrix}

where :math:`\bar{\mathbf a}_i, \bar{\boldsymbol\alpha}_i` are the inertial accelerations at
:math:`\dot{\mathbf u} = 0` (Coriolis and centripetal terms:
:math:`\bar{\mathbf a}_i = \ddot{\boldsymbol\rho}_i|_{\ddot\eta=0}
+ 2\boldsymbol\omega_0\times\dot{\boldsymbol\rho}_i
+ \boldsymbol\omega_0\times(\boldsymbol\omega_0\times\boldsymbol\rho_i)`,
:math:`\bar{\boldsymbol\alpha}_i = \dot{\boldsymbol\omega}_i^B|_{\ddot\eta=0}
+ \boldsymbol\omega_0\times\boldsymbol\omega_i^B`, from the axis rates
:math:`\dot{\hat{\mathbf g}}_d = \boldsymbol\omega^B_{\text{carrier}(d)}\times\hat{\mathbf g}_d`).
The first three rows are paper eq. (14), :math:`d\mathbf H/dt = \mathbf T`, with
:math:`\mathbf H = (\mathbf M\mathbf u)_{1:3}`; :math:`\mathbf M_{1:3,1:3}` is the composite
inertia about the system CG. All of it is evaluated for all bodies at once (arrays over bodies
and joint coordinates; only the chain of rotations is a loop), and for a batch of states at once
(output samples, finite-difference Jacobians of the implicit methods).

*Orbital loads* (PHYSICS.md §6), on every body, with :math:`\hat{\mathbf c}` the nadir in base
axes (:math:`\hat{\mathbf R} = -\hat{\mathbf c}`) and :math:`\mathbf J_i` the body's inertia
about its own CG:

.. math::
    \mathbf f_i = -\Omega^2 m_i\left[\boldsymbol\rho_i
    - 3(\hat{\mathbf c}\cdot\boldsymbol\rho_i)\hat{\mathbf c}\right],\qquad
    \boldsymbol\tau_i = 3\Omega^2\,\hat{\mathbf c}\times(\mathbf J_i\hat{\mathbf c})

(the tidal force and the gravity-gradient torque, first order in size over orbit radius). They
sum to no force, and to the composite's gravity-gradient torque
:math:`3\Omega^2\hat{\mathbf c}\times(\mathbf I\hat{\mathbf c})` about the system CG, so a rigid
assembly gets exactly the rigid engine's load. Other torque models
(:mod:`orbitwright.physics.torques`) act on the base body as pure torques.

Integrals
---------
*Angular momentum* about the system CG, :math:`\mathbf H = \sum m_i\boldsymbol\rho_i\times
\mathbf v_i + \mathbf J_i\boldsymbol\Omega_i`, is conserved with no external load.

*Jacobi integral.* In LVLH, which turns at the constant :math:`\boldsymbol\omega_L =
-\Omega\hat{\mathbf y}`, the Lagrangian of the motion about the CG does not depend on time, so
:math:`h = T_2 - T_0 + V` is conserved (Whittaker's integral). With
:math:`\mathbf u_r = [\boldsymbol\omega_r, \dot{\boldsymbol\eta}]`, the base rate
:math:`\boldsymbol\omega_r = \boldsymbol\omega_0 + \Omega C_{BL}\hat{\mathbf y}` relative to
LVLH, and :math:`\hat{\mathbf n} = C_{BL}\hat{\mathbf y}`:

.. math::
    J = \underbrace{\tfrac12\mathbf u_r^T\mathbf M\mathbf u_r}_{\text{relative KE}}
      + \underbrace{\tfrac12\textstyle\sum K(\eta - \eta_r)^2}_{\text{springs}}
      + \underbrace{\tfrac12\Omega^2\left(3\hat{\mathbf c}^T\mathbf I\hat{\mathbf c}
        - \operatorname{tr}\mathbf I + \operatorname{tr}\mathbf I_r\right)}_{\text{tidal + GG}}
      - \underbrace{\tfrac12\Omega^2\hat{\mathbf n}^T\mathbf I\hat{\mathbf n}}_{\text{centrifugal}}

with :math:`\mathbf I` the composite inertia about the system CG and :math:`\mathbf I_r` the
same with every joint at its setpoint (a constant; it makes J equal the rigid engine's Jacobi
integral, PHYSICS.md §6, when the joints are undeflected). The tidal-and-GG term is the
second-order expansion of :math:`-\sum\mu m/|\mathbf R + \boldsymbol\rho|` summed over every
body's mass: :math:`\tfrac12\Omega^2\sum m_i(|\boldsymbol\rho_i|^2 - 3(\hat{\mathbf c}\cdot
\boldsymbol\rho_i)^2) + \tfrac32\Omega^2\hat{\mathbf c}^T\mathbf J_i\hat{\mathbf c}` up to a
constant. Without gravity gradient the tidal-and-GG term is left out and J = T - ω_L·H is
conserved as well. Damping makes J decrease at the rate :math:`\sum C\dot\eta^2`. It is output
where no setpoint moves and every load is conservative; NaN elsewhere.

Extension
---------
An ``extend`` of a rod on a joint deploys it from its fixed start with the kinematic engine's
mass model (:mod:`orbitwright.physics.construction`: the whole mass stays uniform over the
current length L(t)), so within the rod's own frame its CG moves at
:math:`\dot{\mathbf c}_0 = \tfrac12\dot L\hat{\mathbf e}` and its inertia about the CG grows
as :math:`\mathbf J \propto L^2`, :math:`\dot{\mathbf J} = (2\dot L/L)\mathbf J`. The mass
elements move along the rod's axis, through its CG, so they carry no angular momentum about it
(:math:`\mathbf H_i = \mathbf J_i\boldsymbol\Omega_i`). The deformation is prescribed:
virtual displacements of the rod stay rigid, and Kane's equations keep their form with the
rod's velocity and acceleration taking the extra terms :math:`R_i\dot{\mathbf c}_0` and
:math:`2\boldsymbol\omega_i\times R_i\dot{\mathbf c}_0` and its inertia torque
:math:`-(\mathbf J\dot{\boldsymbol\Omega} + \boldsymbol\Omega\times\mathbf J
\boldsymbol\Omega + \dot{\mathbf J}\boldsymbol\Omega)` (Newton-Euler for a body of
variable shape and constant mass). The angular momentum of the extension velocities,
:math:`\sum m_i\boldsymbol\rho_i\times R_i\dot{\mathbf c}_0`, is part of **H**; where an
extension starts or stops the free speeds jump as for a drive (*Integration*).

Events
------
``add`` and ``remove`` happen at the start of a step with the generalised speeds of the bodies
that stay continuous (an added part joins at rest relative to its parent, undeflected; a
removed part leaves with its own motion), the same rule as the kinematic engine. The CG of the
new assembly is put back on the orbit. A jointed part can be removed only when nothing hangs
on it.

Kernels
-------
The equations above are evaluated by one of two kernels that are written independently and
agree to rounding (``tests/backend/physics/test_mujoco_kernel.py``): this module's numpy
implementation of Kane's equations (``kernel="kane"``: readable, batched, the reference) and
MuJoCo's compiled forward dynamics driven with the same loads (``kernel="mujoco"``, the
default: about ten times cheaper per state, :mod:`orbitwright.physics.mujoco_kernel`). The
integrator, events and outputs are the same for both; the outputs (mass matrix, momentum,
Jacobi integral) always come from the numpy kernel, so the conservation checks of a MuJoCo run
are checks of one kernel against the other.

Integration
-----------
One :func:`scipy.integrate.solve_ivp` call per segment; segments end at plan steps, at every
instant where a setpoint velocity jumps, and at ``max_segment_s``. Joints make the system
stiff (their frequencies are usually far above Ω), so the default method is ``"LSODA"``
(Adams/BDF with automatic stiffness detection, Petzold 1983) with a Jacobian: with the numpy
kernel a finite difference from one batched evaluation, with MuJoCo the stiff part from the
factorised mass matrix (:mod:`~orbitwright.physics.mujoco_kernel`); ``"Radau"`` and ``"BDF"``
get the same Jacobian, explicit methods (``"DOP853"``) need none. A middle hinge past
:data:`GIMBAL_LIMIT_RAD` in any state the integrator tries stops the run. Absolute
tolerances are scaled per state: quaternion and hinge angles by 1, rates by Ω, slides by the
structure's radius of gyration (and Ω times it for their rates). The undamped joint
frequencies are the square roots of the generalised eigenvalues of (K, M) at the setpoints,
:func:`joint_frequencies_rad_s`; resolving the fastest one sets how many steps a run needs
(:meth:`MultibodySequence.implied_steps`). Where a prescribed coordinate's rate changes (a
drive starts or stops) the free speeds jump so that their generalised momenta stay continuous
(:func:`_prescribed_jump`; at t = 0 the initial rates are those before the first step).

Limits: no joint limits or friction; a joint's geometry (anchor, axis) is fixed in its parent
(a part hanging on a rod keeps its anchor while the rod extends); no contact.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Final, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp  # type: ignore[import-untyped, unused-ignore]
from scipy.linalg import eigh  # type: ignore[import-untyped, unused-ignore]
from scipy.linalg.lapack import dposv as _dposv  # type: ignore[import-untyped, unused-ignore]

from orbitwright.physics import construction as cs
from orbitwright.physics.construction import SequenceError
from orbitwright.physics.dynamics import (
    SimulationCancelled,
    common_columns,
    segment_columns,
)
from orbitwright.physics.mass_properties import (
    Body,
    Rod,
    composite,
)
from orbitwright.physics.mujoco_kernel import MujocoKernel
from orbitwright.physics.rotations import (
    dcm_from_euler321,
    dcm_from_quaternion,
    quaternion_from_dcm,
)
from orbitwright.physics.torques import (
    GravityGradient,
    TorqueContext,
    TorqueModel,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

BASE: Final = "base"
"""The parent name of a joint on the base body."""
COORDINATES: Final = ("translation", "rotation_x", "rotation_y", "rotation_z")
"""The four joint coordinates in their order: slide, then hinges x, y, z."""
DEFAULT_RTOL: Final = 1e-9
DEFAULT_ATOL: Final = 1e-11
"""Dimensionless; scaled per state (module docstring)."""
DEFAULT_METHOD: Final = "LSODA"
KERNELS: Final = ("mujoco", "kane")
DEFAULT_KERNEL: Final = "mujoco"
"""What evaluates the equations of motion: MuJoCo or this module's numpy kernel."""
STEPS_PER_PERIOD: Final = 20
"""Integration steps per period of the fastest joint mode counted by
:meth:`MultibodySequence.implied_steps` (what an accurate run needs when that mode rings)."""
GIMBAL_LIMIT_RAD: Final = math.radians(85.0)
"""A middle hinge angle past this stops the run (the three-hinge joint is singular at 90°)."""

_EYE = np.eye(3)


# -- joints and actions ----------------------------------------------------------------------


@dataclass(frozen=True)
class Joint:
    """A compliant joint of a part on its parent (module docstring).

    Attributes
    ----------
    parent
        Component id of the parent part, or :data:`BASE`. A component without a joint is part
        of the base, so naming one is the same as naming the base.
    anchor_m
        ``(3,)`` pivot at zero slide, structure frame (reference coordinates), m.
    axis
        ``(3,)`` attachment axis of the slide (normalised here).
    stiffness
        ``(4,)`` [slide N/m, hinge x, y, z N·m/rad], each > 0; ``inf`` locks the coordinate.
    damping
        ``(4,)`` [slide N·s/m, hinge x, y, z N·m·s/rad], each ≥ 0.
    """

    parent: str
    anchor_m: FloatArray
    axis: FloatArray
    stiffness: FloatArray
    damping: FloatArray = field(default_factory=lambda: np.zeros(4))

    def __post_init__(self) -> None:
        anchor = np.asarray(self.anchor_m, dtype=float).reshape(3)
        axis = np.asarray(self.axis, dtype=float).reshape(3)
        k = np.asarray(self.stiffness, dtype=float).reshape(4)
        c = np.asarray(self.damping, dtype=float).reshape(4)
        n = float(np.linalg.norm(axis))
        if not (np.all(np.isfinite(anchor)) and math.isfinite(n) and n > 0.0):
            raise ValueError("a joint needs a finite anchor and a non-zero finite axis")
        if np.any(np.isnan(k)) or not np.all(k > 0.0):
            raise ValueError("joint stiffnesses must be positive (inf locks a coordinate)")
        if not (np.all(np.isfinite(c)) and np.all(c >= 0.0)):
            raise ValueError("joint dampings must be finite and non-negative")
        object.__setattr__(self, "anchor_m", anchor)
        object.__setattr__(self, "axis", axis / n)
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "damping", c)

    @property
    def free(self) -> BoolArray:
        """``(4,)`` which coordinates move (finite stiffness)."""
        return np.asarray(np.isfinite(self.stiffness))


@dataclass(frozen=True)
class Attach:
    """Add ``body`` as ``component_id`` on ``joint`` at the start of the step."""

    component_id: str
    body: Body
    joint: Joint


Action = cs.Action | Attach


@dataclass(frozen=True)
class Step:
    """Actions that run together; the step lasts as long as the longest."""

    name: str
    actions: tuple[Action, ...]


# -- small vector helpers --------------------------------------------------------------------


_EPS = np.zeros((9, 3))
for _i, _j, _k in itertools.permutations(range(3)):
    _EPS[3 * _j + _k, _i] = np.linalg.det(np.eye(3)[[_i, _j, _k]])
"""Levi-Civita symbol as a (9, 3) matrix: (a × b)_i = Σ_jk ε_ijk a_j b_k."""
_EPS_ROWS = np.ascontiguousarray(_EPS.reshape(3, 3, 3).transpose(1, 0, 2).reshape(3, 9))
"""ρ @ _EPS_ROWS reshaped to (3, 3) holds e_j × ρ in row j."""


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product over the last axis with broadcasting (``numpy.cross`` without its
    overhead: small arrays through the outer product and the Levi-Civita matrix, large ones
    component by component)."""
    if a.size + b.size < 2000:
        o = a[..., :, None] * b[..., None, :]
        return np.asarray(o.reshape(*o.shape[:-2], 9) @ _EPS)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def _joint_rotation(beta: FloatArray) -> FloatArray:
    r""":math:`R_x(\beta_x)R_y(\beta_y)R_z(\beta_z)` (active), ``(..., 3)`` → ``(..., 3, 3)``."""
    c, s = np.cos(beta), np.sin(beta)
    cx, cy, cz = c[..., 0], c[..., 1], c[..., 2]
    sx, sy, sz = s[..., 0], s[..., 1], s[..., 2]
    cxsy, sxsy = cx * sy, sx * sy
    return np.stack((
        cy * cz, -cy * sz, sy,
        cx * sz + sxsy * cz, cx * cz - sxsy * sz, -sx * cy,
        sx * sz - cxsy * cz, sx * cz + cxsy * sz, cx * cy,
    ), axis=-1).reshape(*beta.shape[:-1], 3, 3)


# -- the assembly during one step ------------------------------------------------------------


@dataclass(frozen=True)
class _Part:
    """A component as the dynamic model holds it: body in reference coordinates, its joint
    (``None``: part of the base) and where it is in the plan (for error messages)."""

    body: Body
    joint: Joint | None
    loc: tuple[str | int, ...]


class _Tree:
    """The bodies present during a step as arrays: index 0 is the base, 1… the jointed parts
    with every parent before its children.

    Arrays (``nb`` bodies, ``nd`` free joint coordinates, ``n = 3 + nd`` generalised speeds):
    ``mass (nb,)``, ``cg0 (nb, 3)``, ``j0 (nb, 3, 3)`` and its square root ``l0`` (J = L Lᵀ),
    ``anchor``, ``axis (nb, 3)``, ``k``, ``c``, ``free (nb, 4)``; per free coordinate
    ``dof_body``, ``dof_kind`` (0 slide, 1-3 hinge x-z); ``anc (nb, nd)`` is 1 where the
    coordinate lies between the body and the base, ``prec (nd, nd)`` where coordinate e comes
    before coordinate d on the way from the base.
    """

    def __init__(self, parts: Mapping[str, _Part], driven: BoolArray | None = None) -> None:
        self._parts = parts
        base = [p.body for p in parts.values() if p.joint is None]
        if not base:
            raise ValueError("the base body needs at least one component without a joint")
        bp = composite(base)
        jointed = {k: p for k, p in parts.items() if p.joint is not None}
        order: list[str] = []
        placed = {BASE}
        pending = list(jointed)
        while pending:
            ready = [k for k in pending if self._parent_of(jointed[k]) in placed]
            if not ready:
                raise ValueError("the joints' parents form a cycle")
            order.extend(ready)
            placed.update(ready)
            pending = [k for k in pending if k not in placed]
        self.ids: tuple[str, ...] = tuple(order)
        self.base_ids: tuple[str, ...] = tuple(k for k, p in parts.items() if p.joint is None)
        index = {BASE: 0} | {k: i + 1 for i, k in enumerate(order)}
        nb = len(order) + 1
        self.nb = nb
        self.parent = np.zeros(nb, dtype=np.int64)
        self.mass = np.empty(nb)
        self.cg0 = np.empty((nb, 3))
        self.j0 = np.empty((nb, 3, 3))
        self.anchor = np.zeros((nb, 3))
        self.axis = np.zeros((nb, 3))
        self.axis[0, 2] = 1.0
        self.k = np.full((nb, 4), math.inf)
        self.c = np.zeros((nb, 4))
        self.mass[0], self.cg0[0], self.j0[0] = bp.mass_kg, bp.cg_m, bp.inertia_kg_m2
        self.locs: list[tuple[str | int, ...]] = [()]
        self.rod_axis = np.zeros((nb, 3))
        self.rod_length = np.zeros(nb)
        for i, key in enumerate(order, start=1):
            part = jointed[key]
            joint = part.joint
            assert joint is not None
            if isinstance(part.body, Rod):
                self.rod_axis[i] = part.body.axis
                self.rod_length[i] = part.body.length_m
            self.parent[i] = index[self._parent_of(part)]
            self.mass[i] = part.body.mass_kg
            self.cg0[i] = part.body.cg_m
            self.j0[i] = part.body.inertia_cg_kg_m2
            self.anchor[i] = joint.anchor_m
            self.axis[i] = joint.axis
            self.k[i] = joint.stiffness
            self.c[i] = joint.damping
            self.locs.append(part.loc)
        self.index = index
        self.free = np.isfinite(self.k)
        self.free[0] = False
        self.gimbal = self.free[:, 1] & self.free[:, 3]
        """``(nb,)`` joints that lock at a middle hinge angle of 90° (hinges x and z both free:
        their axes align there and the mass matrix is singular)."""
        anc_b = np.zeros((nb, nb), dtype=bool)
        for i in range(nb):
            j = i
            while True:
                anc_b[i, j] = True
                if j == 0:
                    break
                j = int(self.parent[j])
        # the joint coordinates of the kinematics: the free ones and, in a *kinematic* variant
        # of the tree (:meth:`kinematic`), locked ones whose prescribed setpoint is not zero
        kin = self.free if driven is None else self.free | driven
        flat = np.flatnonzero(kin.ravel())
        self.flat = flat
        gen = self.free.ravel()[flat]
        self.gen_pos = np.flatnonzero(gen)
        self.drv_pos = np.flatnonzero(~gen)
        self.sel = np.concatenate([[0, 1, 2], 3 + self.gen_pos]).astype(np.int64)
        self.dof_body = (flat // 4).astype(np.int64)
        self.dof_kind = (flat % 4).astype(np.int64)
        self.nd = int(flat.size)
        self.n = 3 + self.nd
        hinge = self.dof_kind > 0
        self.hinge = hinge
        self.hm = hinge.astype(float)[:, None]
        self.sm = (~hinge).astype(float)[:, None]
        self.anc = anc_b[:, self.dof_body].astype(float)
        self.anc_t = np.ascontiguousarray(self.anc.T)[:, :, None]  # (nd, nb, 1)
        strict = anc_b[self.parent[self.dof_body]][:, self.dof_body]
        same = (self.dof_body[:, None] == self.dof_body[None, :]) & (
            self.dof_kind[None, :] < self.dof_kind[:, None])
        self.prec = (strict | same).astype(float)
        self.chain = [(i, int(self.parent[i])) for i in range(1, nb)]
        self.jumps: list[IntArray] = []
        jump = self.parent.copy()
        while np.any(jump != 0):
            self.jumps.append(jump.copy())
            jump = jump[jump]
        self.zeros_nb3 = np.zeros((nb, 3))
        self.pivot_offset = self.anchor - self.anchor[self.parent]
        self.pivot_offset[0] = 0.0
        self.cg_offset = self.cg0 - self.anchor
        self.cg_offset[0] = self.cg0[0]
        w, v = np.linalg.eigh(self.j0)
        self.l0 = v * np.sqrt(np.clip(w, 0.0, None))[:, None, :]
        self.total_mass = float(self.mass.sum())
        self.mass_share = self.mass / self.total_mass
        self.sqrt_mass = np.sqrt(self.mass)[:, None]
        self.kf = self.k.ravel()[flat]
        self.cf = self.c.ravel()[flat]
        self.any_damping = bool(np.any(self.cf > 0.0))
        self._mujoco: MujocoKernel | None = None
        self._variants: dict[bytes, _Tree] = {}

    def kinematic(self, driven: BoolArray) -> _Tree:
        """This assembly with the locked coordinates ``driven (nb, 4)`` among the coordinates of
        the kinematics (cached): their values and rates are prescribed (``drv_pos`` among
        ``flat``), and only the free ones (``gen_pos``) are generalised speeds (``sel`` picks
        their rows of the mass matrix and forces, with the base's three)."""
        driven = driven & ~self.free
        driven[0] = False
        if not driven.any():
            return self
        key = driven.tobytes()
        if key not in self._variants:
            self._variants[key] = _Tree(self._parts, driven)
        return self._variants[key]

    @staticmethod
    def _parent_of(part: _Part) -> str:
        assert part.joint is not None
        return part.joint.parent

    def mujoco(self) -> MujocoKernel:
        """The assembly as a MuJoCo model (built once per assembly), with a joint for every
        coordinate of the kinematics and the prescribed ones marked."""
        if self._mujoco is None:
            self._mujoco = MujocoKernel(self.parent, self.mass, self.cg0, self.j0, self.anchor,
                                        self.axis, self.dof_body, self.dof_kind, self.drv_pos)
        return self._mujoco


class _Shape(NamedTuple):
    """The bodies' mass distribution at one instant when rods extend (module docstring,
    *Extension*), reference coordinates; every array may have a leading axis of ``K``
    instants."""

    cg0: FloatArray  # (nb, 3) CG
    l0: FloatArray  # (nb, 3, 3) square root of the inertia about the CG (J = L Lᵀ)
    cg_rate: FloatArray  # (nb, 3) velocity of the CG within the body
    inertia_rate: FloatArray  # (nb,) J̇ / J (the inertia scales as a whole)
    inertia_scale: FloatArray  # (nb,) J over the assembly's J (the square of the length ratio)


class _Eval(NamedTuple):
    """The kernel's results for a batch of ``K`` states."""

    mass_matrix: FloatArray  # (K, n, n)
    forces: FloatArray  # (K, n) every generalised force but the joints' springs and dampers
    cg_m: FloatArray  # (K, 3) system CG in base axes (from the base frame origin)
    cg_velocity_m_s: FloatArray  # (K, 3) its velocity relative to the base frame
    rho_m: FloatArray  # (K, nb, 3) body CGs from the system CG
    momentum_shape: FloatArray | None = None
    """(K, n) generalised momentum of the extension velocities (None: no rod extends); its
    first three entries are their angular momentum about the system CG."""


def _evaluate(tree: _Tree, eta: FloatArray, rate: FloatArray, w0: FloatArray, nadir: FloatArray,
              orbit_rate: float, gravity: bool, shape: _Shape | None = None) -> _Eval:
    """Mass matrix and generalised forces (module docstring) of ``K`` states at once.

    ``eta (K, nb, 4)`` every joint coordinate (locked ones at their setpoints), ``rate (K, nd)``
    the free coordinates' rates, ``w0 (K, 3)`` the base's inertial rate and ``nadir (K, 3)`` the
    nadir unit vector, both in base axes.

    The placements compose along the tree by pointer jumping (Hillis & Steele 1986): every
    body's 4×4 transform is multiplied by its current ancestor's, and the ancestor pointers
    double, so a chain of depth D needs ⌈log₂ D⌉ batched products instead of D.
    """
    t = tree
    kk = eta.shape[0]
    nb, nd, n = t.nb, t.nd, t.n
    slid = t.anchor + eta[:, :, :1] * t.axis  # pivot, reference coordinates
    tf = np.zeros((kk, nb, 4, 4))
    cs_ = np.cos(eta[:, :, 1:])
    sn_ = np.sin(eta[:, :, 1:])
    cx, cy, cz = cs_[..., 0], cs_[..., 1], cs_[..., 2]
    sx, sy, sz = sn_[..., 0], sn_[..., 1], sn_[..., 2]
    cxsy, sxsy = cx * sy, sx * sy
    tf[..., 0, 0] = cy * cz  # R_x R_y R_z, as _joint_rotation
    tf[..., 0, 1] = -cy * sz
    tf[..., 0, 2] = sy
    tf[..., 1, 0] = cx * sz + sxsy * cz
    tf[..., 1, 1] = cx * cz - sxsy * sz
    tf[..., 1, 2] = -sx * cy
    tf[..., 2, 0] = sx * sz - cxsy * cz
    tf[..., 2, 1] = sx * cz + cxsy * sz
    tf[..., 2, 2] = cx * cy
    tf[..., :3, 3] = slid - (tf[..., :3, :3] @ t.anchor[:, :, None])[..., 0]
    tf[..., 3, 3] = 1.0
    for jump in t.jumps:
        tf = tf[:, jump] @ tf
    rot = tf[..., :3, :3]
    trans = tf[..., :3, 3]
    rpar = rot[:, t.parent]
    piv = (rpar @ slid[..., None])[..., 0] + trans[:, t.parent]
    cg0, l0 = (t.cg0, t.l0) if shape is None else (shape.cg0, shape.l0)
    c = (rot @ cg0[..., None])[..., 0] + trans
    g = np.empty((kk, nb, 4, 3))
    g[:, :, 0] = (rpar @ t.axis[:, :, None])[..., 0]
    g[:, :, 1] = rpar[..., 0]
    g[:, :, 2] = rpar[..., 1] * cx[..., None] + rpar[..., 2] * sx[..., None]
    g[:, :, 3] = rot[..., 2]
    gf = g.reshape(kk, nb * 4, 3)[:, t.flat]
    pf = piv[:, t.dof_body]
    lrot = rot @ l0
    anc, prec, hm, sm = t.anc, t.prec, t.hm, t.sm
    gfh = gf * hm
    gr = gf * rate[:, :, None]
    grh = gr * hm
    grs = gr * sm
    share = t.mass_share
    # velocities and velocity-product accelerations relative to the base frame
    w_rel = anc @ grh
    w_car = prec @ grh
    x1 = _cross(np.concatenate((gfh, w_car, w_car, w_rel), axis=1),
                np.concatenate((pf, pf, gr, c), axis=1))
    gfxp = x1[:, :nd]
    gxp = gfxp * rate[:, :, None]
    gdr = x1[:, 2 * nd:3 * nd]
    v_rel = x1[:, 3 * nd:] + anc @ (grs - gxp)
    if shape is not None:  # an extending rod's CG moves within it
        dsh = (rot @ shape.cg_rate[..., None])[..., 0]
        v_rel = v_rel + dsh
    pdot = x1[:, nd:2 * nd] + prec @ (grs - gxp)
    gdrh = gdr * hm
    wd_rel = anc @ gdrh
    cg = share @ c
    rho = c - cg[:, None]
    w0b = w0[:, None] + t.zeros_nb3
    x2 = _cross(np.concatenate((gdrh, grh, wd_rel, w_rel, w0b, w0b), axis=1),
                np.concatenate((pf, pdot, c, v_rel, rho, w_rel), axis=1))
    a_rel = (x2[:, 2 * nd:2 * nd + nb] + x2[:, 2 * nd + nb:2 * nd + 2 * nb]
             + anc @ (gdr * sm - x2[:, :nd] - x2[:, nd:2 * nd]))
    if shape is not None:  # the second half of its Coriolis term, 2 ω × ċ
        a_rel = a_rel + _cross(w_rel, dsh)
    w0xrho = x2[:, 2 * nd + 2 * nb:2 * nd + 3 * nb]
    albar = wd_rel + x2[:, 2 * nd + 3 * nb:]
    cg_v = share @ v_rel
    rhod = v_rel - cg_v[:, None]
    rhodd = a_rel - (share @ a_rel)[:, None]
    # partial velocities as the rows of Z, so that M = Z Zᵀ
    lin = (_cross(gfh[:, :, None], c[:, None]) + (gf * sm - gfxp)[:, :, None]) * t.anc_t
    lin = lin - np.einsum("b,kdbi->kdi", share, lin)[:, :, None]
    sq = t.sqrt_mass
    z = np.empty((kk, n, nb, 6))
    z[:, :3, :, :3] = np.swapaxes(((rho * sq) @ _EPS_ROWS).reshape(kk, nb, 3, 3), 1, 2)
    z[:, 3:, :, :3] = lin * sq
    z[:, :3, :, 3:] = np.swapaxes(lrot, 1, 2)  # row j: e_jᵀ L
    z[:, 3:, :, 3:] = np.swapaxes(gfh[:, None] @ lrot, 1, 2) * t.anc_t
    zz = z.reshape(kk, n, nb * 6)
    mm = zz @ np.swapaxes(zz, 1, 2)
    # inertia forces and loads
    m = t.mass[:, None]
    abar = rhodd + _cross(w0b, 2.0 * rhod + w0xrho)
    wb = w0b + w_rel
    nb3 = nadir[:, None] + t.zeros_nb3
    jx = (lrot[:, None] @ (np.swapaxes(lrot, 2, 3)[:, None] @ np.concatenate(
        (albar, wb, nb3), axis=1).reshape(kk, 3, nb, 3, 1)))[..., 0]
    fl = -m * abar
    if gravity:
        om2 = orbit_rate * orbit_rate
        cr = (rho * nb3).sum(axis=-1, keepdims=True)
        fl = fl - om2 * m * (rho - 3.0 * cr * nb3)
    x3 = _cross(np.concatenate((wb, nb3, rho), axis=1),
                np.concatenate((jx[:, 1], jx[:, 2], fl), axis=1))
    tl = -jx[:, 0] - x3[:, :nb]
    if shape is not None:  # d(JΩ)/dt of a growing inertia: J̇Ω
        tl = tl - shape.inertia_rate[..., None] * jx[:, 1]
    if gravity:
        tl = tl + (3.0 * orbit_rate * orbit_rate) * x3[:, nb:2 * nb]
    q = np.empty((kk, n))
    q[:, :3] = (x3[:, 2 * nb:] + tl).sum(axis=1)
    q[:, 3:] = np.einsum("kdbi,kbi->kd", lin, fl) + (gfh * (anc.T @ tl)).sum(axis=-1)
    p_shape = None
    if shape is not None:
        p_shape = np.einsum("knbi,kbi->kn", z[:, :, :, :3], dsh * sq)
    return _Eval(mm, q, cg, cg_v, rho, p_shape)


def _setpoint_pose(tree: _Tree, eta: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rotation ``(nb, 3, 3)``, pivot ``(nb, 3)`` and joint axes ``(nb, 4, 3)`` (slide, hinge
    x, y, z) of one configuration ``eta (nb, 4)``, base axes."""
    rj = _joint_rotation(eta[:, 1:])
    d = tree.pivot_offset + eta[:, :1] * tree.axis
    rot = np.empty((tree.nb, 3, 3))
    piv = np.zeros((tree.nb, 3))
    rot[0] = _EYE
    for i, p in tree.chain:
        rot[i] = rot[p] @ rj[i]
        piv[i] = rot[p] @ d[i] + piv[p]
    rpar = rot[tree.parent]
    cx, sx = np.cos(eta[:, 1:2]), np.sin(eta[:, 1:2])
    g = np.stack(((rpar @ tree.axis[:, :, None])[..., 0], rpar[..., 0],
                  rpar[..., 1] * cx + rpar[..., 2] * sx, rot[..., 2]), axis=1)
    return rot, piv, g


def _rest_matrix(tree: _Tree, eta: FloatArray, shape: _Shape | None = None) -> FloatArray:
    """Mass matrix ``(n, n)`` of one configuration ``eta (nb, 4)``."""
    ev = _evaluate(tree, eta[None], np.zeros((1, tree.nd)), np.zeros((1, 3)),
                   np.array([[0.0, 0.0, 1.0]]), 0.0, False, shape)
    return np.asarray(ev.mass_matrix[0])


def _frequencies(tree: _Tree, eta: FloatArray) -> FloatArray:
    """Undamped joint frequencies (rad/s, ascending) of the free assembly at ``eta``: the
    square roots of the generalised eigenvalues of (K, M), the base free to turn."""
    if tree.nd == 0:
        return np.zeros(0)
    mm = _rest_matrix(tree, eta)
    kmat = np.zeros((tree.n, tree.n))
    kmat[3:, 3:] = np.diag(tree.kf)
    lam = eigh(kmat, mm, eigvals_only=True)
    return np.asarray(np.sqrt(np.clip(lam[3:], 0.0, None)))


# -- the sequence ----------------------------------------------------------------------------


@dataclass
class _StepPlan:
    """One step as the engine runs it: the assembly and the setpoints at the step's knots
    (setpoints are linear between knots)."""

    index: int
    name: str
    start_s: float
    duration_s: float
    tree: _Tree
    knots: FloatArray  # (m,) step-local times, 0 and duration included
    ref: FloatArray  # (m, nb, 4)
    lam: FloatArray | None = None  # (m, nb) rod lengths over their lengths at the step's start


_STIFFNESS_FIELD: Final = (("stiffness", "translation_n_m"),
                           ("stiffness", "rotation_n_m_rad", 0),
                           ("stiffness", "rotation_n_m_rad", 1),
                           ("stiffness", "rotation_n_m_rad", 2))


class MultibodySequence:
    """Parts on joints and the steps that build and move them, checked and prepared.

    Parameters
    ----------
    initial
        The structure at t = 0: component id → body (structure frame), in plan order.
    joints
        Component id → :class:`Joint` for the components at t = 0 that have one; the others
        form the base body.
    steps
        The steps. Supported actions: ``Wait``, ``Add`` (a part of the base), :class:`Attach`
        (a part on a joint), ``Remove``, ``Move`` of a jointed part along its attachment axis
        (drives the slide's setpoint) and ``Rotate`` of a jointed part about one of its hinge
        axes (drives that hinge's setpoint).

    Raises
    ------
    SequenceError
        With the plan location of the offending field: an unknown or cyclic parent, a base
        without components, a jointed part called ``"base"``, an action the dynamic model does
        not support, a move off the joint axis, a rotation about another axis, a joint
        coordinate that moves no mass (lock it), a parent removed before its children.
    """

    def __init__(self, initial: Mapping[str, Body], joints: Mapping[str, Joint],
                 steps: Sequence[Step]) -> None:
        self.initial: dict[str, Body] = dict(initial)
        self.joints: dict[str, Joint] = dict(joints)
        self.steps: list[Step] = list(steps)
        for key in self.joints:
            if key not in self.initial:
                raise ValueError(f"joint of '{key}', which is not a component at t = 0")
        order = list(self.initial)
        parts: dict[str, _Part] = {}
        for i, (key, body) in enumerate(self.initial.items()):
            loc: tuple[str | int, ...] = ("components", i)
            joint = self.joints.get(key)
            if joint is not None:
                joint = self._resolve_parent(key, joint, self.initial, self.joints, loc)
            parts[key] = _Part(body, joint, loc)
        self._check_cycles(parts, order)
        if all(p.joint is not None for p in parts.values()):
            raise SequenceError(("components",), "the dynamic model needs a base body: at "
                                "least one component without a joint")
        setpoints = {k: np.zeros(4) for k, p in parts.items() if p.joint is not None}
        self._initial_tree = _Tree(parts)
        self._check_tree(self._initial_tree, self._ref_array(self._initial_tree, setpoints))
        self._plans: list[_StepPlan] = []
        self._reshaped = False  # a rod extended in the step before: rebuild the assembly
        self.joint_ids: list[str] = list(self._initial_tree.ids)
        t = 0.0
        tree = self._initial_tree
        for si, step in enumerate(self.steps):
            plan, parts, setpoints = self._prepare(si, step, parts, setpoints, t, tree)
            self._plans.append(plan)
            tree = plan.tree
            for key in tree.ids:
                if key not in self.joint_ids:
                    self.joint_ids.append(key)
            t += plan.duration_s
        self.t_end_s = t

    # -- checks -----------------------------------------------------------------------------

    @staticmethod
    def _resolve_parent(key: str, joint: Joint, bodies: Mapping[str, object],
                        joints: Mapping[str, Joint | None], loc: tuple[str | int, ...]) -> Joint:
        if key == BASE:
            raise SequenceError((*loc, "id"), f"a component on a joint may not be called "
                                f"'{BASE}': that name is the base body's")
        if joint.parent == key:
            raise SequenceError((*loc, "joint", "parent"),
                                f"'{key}' cannot be its own parent")
        if joint.parent != BASE and joint.parent not in bodies:
            raise SequenceError((*loc, "joint", "parent"),
                                f"unknown parent '{joint.parent}': not a component of the "
                                f"structure (use '{BASE}' for the base body)")
        if joint.parent != BASE and joints.get(joint.parent) is None:
            return Joint(BASE, joint.anchor_m, joint.axis, joint.stiffness, joint.damping)
        return joint

    @staticmethod
    def _check_cycles(parts: Mapping[str, _Part], order: Sequence[str]) -> None:
        for key in order:
            seen = [key]
            part = parts[key]
            while part.joint is not None and part.joint.parent != BASE:
                nxt = part.joint.parent
                if nxt in seen:
                    path = " → ".join([*seen[seen.index(nxt):], nxt])
                    raise SequenceError((*parts[key].loc, "joint", "parent"),
                                        f"the joints' parents form a cycle: {path}")
                seen.append(nxt)
                part = parts[nxt]

    @staticmethod
    def _ref_array(tree: _Tree, setpoints: Mapping[str, FloatArray]) -> FloatArray:
        ref = np.zeros((tree.nb, 4))
        for i, key in enumerate(tree.ids, start=1):
            ref[i] = setpoints[key]
        return ref

    @staticmethod
    def _check_tree(tree: _Tree, ref: FloatArray) -> None:
        """Every free coordinate must move some mass, and the mass matrix be positive
        definite; a middle hinge at its setpoint must be clear of the gimbal singularity."""
        for i in range(1, tree.nb):
            if tree.gimbal[i] and abs(ref[i, 2]) > GIMBAL_LIMIT_RAD:
                raise SequenceError((*tree.locs[i], "joint"),
                                    "the joint's middle hinge (y) is set past "
                                    f"{math.degrees(GIMBAL_LIMIT_RAD):g}°, where the three "
                                    "hinges lock into each other")
        if tree.nd == 0:
            return
        mm = _rest_matrix(tree, ref)
        scale = max(float(np.max(np.abs(np.diag(mm)))), 1e-300)
        diag = np.diag(mm)[3:]
        for d in range(tree.nd):
            if not diag[d] > 1e-12 * scale:
                b, kind = int(tree.dof_body[d]), int(tree.dof_kind[d])
                what = "translation" if kind == 0 else f"rotation about {'xyz'[kind - 1]}"
                raise SequenceError(
                    (*tree.locs[b], "joint", *_STIFFNESS_FIELD[kind]),
                    f"the joint's {what} moves no mass or inertia of '{tree.ids[b - 1]}', so "
                    "it has no dynamics: lock it (stiffness null)")
        try:
            np.linalg.cholesky(mm / scale)
        except np.linalg.LinAlgError:
            raise SequenceError(("components",), "two joint coordinates move the parts in the "
                                "same way (the mass matrix is singular): lock one of them") \
                from None

    # -- steps ------------------------------------------------------------------------------

    def _prepare(self, si: int, step: Step, parts: dict[str, _Part],
                 setpoints: dict[str, FloatArray], start_s: float, prev_tree: _Tree
                 ) -> tuple[_StepPlan, dict[str, _Part], dict[str, FloatArray]]:
        parts = dict(parts)
        setpoints = {k: v.copy() for k, v in setpoints.items()}
        loc = ("steps", si, "actions")
        cs.check_one_action_per_component(si, step.actions)
        changed = self._reshaped
        self._reshaped = False
        for ai, action in enumerate(step.actions):
            if not isinstance(action, cs.Remove):
                continue
            cid = action.component_id
            if cid not in parts:
                raise SequenceError((*loc, ai, "component_id"),
                                    f"unknown component '{cid}': not in the structure at step "
                                    f"{si}")
            children = [k for k, p in parts.items() if p.joint is not None
                        and p.joint.parent == cid]
            if children:
                raise SequenceError((*loc, ai, "component_id"),
                                    f"'{cid}' still carries {', '.join(children)} on joints: "
                                    "remove those first")
            del parts[cid]
            setpoints.pop(cid, None)
            changed = True
            if all(p.joint is not None for p in parts.values()):
                raise SequenceError((*loc, ai, "component_id"),
                                    f"removing '{cid}' leaves no component in the base body")
        for ai, action in enumerate(step.actions):
            if not isinstance(action, cs.Add | Attach):
                continue
            cid = action.component_id
            aloc: tuple[str | int, ...] = (*loc, ai, "component")
            if cid in parts:
                raise SequenceError((*aloc, "id"),
                                    f"component '{cid}' is already in the structure")
            if isinstance(action, cs.Add):
                parts[cid] = _Part(action.body, None, aloc)
            else:
                joint = self._resolve_parent(
                    cid, action.joint, parts,
                    {k: p.joint for k, p in parts.items()}, aloc)
                rot, trans = self._pose_of(parts, setpoints, joint.parent)
                rt = rot.T
                body = action.body.translated(-trans).rotated(rt, np.zeros(3))
                joint = Joint(joint.parent, rt @ (joint.anchor_m - trans), rt @ joint.axis,
                              joint.stiffness, joint.damping)
                parts[cid] = _Part(body, joint, aloc)
                setpoints[cid] = np.zeros(4)
            changed = True
        tree = _Tree(parts) if changed else prev_tree
        ref0 = self._ref_array(tree, setpoints)
        if changed:
            self._check_tree(tree, ref0)
        rot, piv, g = _setpoint_pose(tree, ref0)
        profiles: list[tuple[int, int, FloatArray, FloatArray]] = []  # body, coord, knots, vals
        grows: list[tuple[int, FloatArray, FloatArray]] = []  # body, knots, length ratios
        extended: dict[str, Body] = {}
        duration = 0.0
        for ai, action in enumerate(step.actions):
            if isinstance(action, cs.Add | Attach | cs.Remove):
                continue
            if isinstance(action, cs.Wait):
                duration = max(duration, action.duration_s)
                continue
            cid = action.component_id
            here = (*loc, ai)
            name = {cs.Move: "move", cs.Extend: "extend", cs.Rotate: "rotate"}[type(action)]
            if cid not in parts:
                raise SequenceError((*here, "component_id"),
                                    f"unknown component '{cid}': not in the structure at step "
                                    f"{si}")
            if parts[cid].joint is None:
                raise SequenceError((*here, "component_id"),
                                    f"{name} of '{cid}', which has no joint, is not supported "
                                    "by the dynamic model (the base body is rigid); use "
                                    "kinematic, or give the part a joint")
            b = tree.index[cid]
            if isinstance(action, cs.Extend):
                body = parts[cid].body
                if not isinstance(body, Rod):
                    raise SequenceError((*here, "component_id"),
                                        f"only a rod can be extended; '{cid}' is not a rod")
                l0 = body.length_m
                knots = np.array([0.0, abs(action.to_length_m - l0) / action.speed_m_s])
                grows.append((b, knots, np.array([1.0, action.to_length_m / l0])))
                extended[cid] = body.with_length(action.to_length_m)
                duration = max(duration, float(knots[-1]))
                continue
            if isinstance(action, cs.Move):
                profiles.append((b, 0, *self._move_profile(action, parts[cid], tree, b, ref0,
                                                           rot, piv, g, here)))
                duration = max(duration, float(profiles[-1][2][-1]))
            else:
                kind, knots, vals = self._rotate_profile(action, tree, b, ref0, piv, g, here)
                profiles.append((b, kind, knots, vals))
                duration = max(duration, float(knots[-1]))
        knots = np.unique(np.concatenate([[0.0, duration]] + [p[2] for p in profiles]
                                         + [g[1] for g in grows]))
        knots = knots[knots <= duration]
        ref = np.repeat(ref0[None], knots.size, axis=0)
        for b, kind, kn, vals in profiles:
            ref[:, b, kind] = np.interp(knots, kn, vals)
        lam = np.ones((knots.size, tree.nb))
        for b, kn, vals in grows:
            lam[:, b] = np.interp(knots, kn, vals)
        for cid, body in extended.items():  # the assembly of the next step has the new length
            part = parts[cid]
            parts[cid] = _Part(body, part.joint, part.loc)
            self._reshaped = True
        for i, key in enumerate(tree.ids, start=1):
            setpoints[key] = ref[-1, i].copy()
            if tree.gimbal[i] and np.any(np.abs(ref[:, i, 2]) > GIMBAL_LIMIT_RAD):
                raise SequenceError((*loc,), f"step {si} turns the middle hinge (y) of "
                                    f"'{key}' past {math.degrees(GIMBAL_LIMIT_RAD):g}°, where "
                                    "the joint's three hinges lock into each other")
        plan = _StepPlan(si, step.name, start_s, duration, tree, knots, ref,
                         lam if grows else None)
        return plan, parts, setpoints

    @staticmethod
    def _pose_of(parts: Mapping[str, _Part], setpoints: Mapping[str, FloatArray], key: str
                 ) -> tuple[FloatArray, FloatArray]:
        """``(R, t)`` placing part ``key`` (x = R r + t) with every joint at its setpoint."""
        if key == BASE or parts[key].joint is None:
            return _EYE.copy(), np.zeros(3)
        joint = parts[key].joint
        assert joint is not None
        rp, tp = MultibodySequence._pose_of(parts, setpoints, joint.parent)
        eta = setpoints[key]
        rot = rp @ _joint_rotation(eta[1:])
        pivot = rp @ (joint.anchor_m + eta[0] * joint.axis) + tp
        return rot, pivot - rot @ joint.anchor_m

    @staticmethod
    def _move_profile(action: cs.Move, part: _Part, tree: _Tree, b: int, ref0: FloatArray,
                      rot: FloatArray, piv: FloatArray, g: FloatArray,
                      here: tuple[str | int, ...]) -> tuple[FloatArray, FloatArray]:
        cid = action.component_id
        trans = piv[b] - rot[b] @ tree.anchor[b]
        ref_pt = rot[b] @ part.body.reference_point_m + trans
        path = np.asarray(action.path_m, dtype=float)
        tol = 1e-6 * max(1.0, float(np.linalg.norm(ref_pt)))
        if float(np.linalg.norm(path[0] - ref_pt)) > tol:
            r = ref_pt
            raise SequenceError((*here, "path_m", 0),
                                f"the path must start where '{cid}' is, at "
                                f"[{r[0]:.6g}, {r[1]:.6g}, {r[2]:.6g}] m")
        u = g[b, 0]
        legs = np.diff(path, axis=0)
        along = legs @ u
        off = np.linalg.norm(legs - along[:, None] * u, axis=1)
        for j in range(legs.shape[0]):
            if off[j] > 1e-6 * max(1.0, abs(float(along[j]))):
                raise SequenceError((*here, "path_m", j + 1),
                                    f"in the dynamic model '{cid}' can only move along its "
                                    f"joint axis [{u[0]:.6g}, {u[1]:.6g}, {u[2]:.6g}]; this "
                                    "leg leaves it")
        dist = np.concatenate([[0.0], np.cumsum(np.abs(along))])
        knots = dist / action.speed_m_s
        vals = ref0[b, 0] + np.concatenate([[0.0], np.cumsum(along)])
        return knots, vals

    @staticmethod
    def _rotate_profile(action: cs.Rotate, tree: _Tree, b: int, ref0: FloatArray,
                        piv: FloatArray, g: FloatArray, here: tuple[str | int, ...]
                        ) -> tuple[int, FloatArray, FloatArray]:
        cid = action.component_id
        a = np.asarray(action.axis, dtype=float)
        a = a / np.linalg.norm(a)
        dots = g[b, 1:] @ a
        kind = int(np.argmax(np.abs(dots))) + 1
        if abs(dots[kind - 1]) < 1.0 - 1e-9:
            axes = "; ".join(f"{'xyz'[k]} [{v[0]:.6g}, {v[1]:.6g}, {v[2]:.6g}]"
                             for k, v in enumerate(g[b, 1:]))
            raise SequenceError((*here, "axis"),
                                f"in the dynamic model '{cid}' can only turn about one of its "
                                f"joint's hinge axes ({axes})")
        off = np.cross(np.asarray(action.pivot_m, dtype=float) - piv[b], a)
        if float(np.linalg.norm(off)) > 1e-6 * max(1.0, float(np.linalg.norm(piv[b]))):
            p = piv[b]
            raise SequenceError((*here, "pivot_m"),
                                f"the hinge of '{cid}' turns about its joint's pivot "
                                f"[{p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}] m; the pivot must lie "
                                "on that axis")
        angle = action.angle_rad * float(np.sign(dots[kind - 1]))
        knots = np.array([0.0, abs(action.angle_rad) / action.rate_rad_s])
        vals = np.array([ref0[b, kind], ref0[b, kind] + angle])
        return kind, knots, vals

    # -- queries ----------------------------------------------------------------------------

    @property
    def step_start_s(self) -> FloatArray:
        return np.array([p.start_s for p in self._plans])

    @property
    def step_duration_s(self) -> FloatArray:
        return np.array([p.duration_s for p in self._plans])

    @property
    def max_bodies(self) -> int:
        """Most bodies (the base counts as one) present at once."""
        return max([self._initial_tree.nb] + [p.tree.nb for p in self._plans])

    @property
    def max_components(self) -> int:
        """Most components present at once."""
        trees = [self._initial_tree] + [p.tree for p in self._plans]
        return max(len(t.ids) + len(t.base_ids) for t in trees)

    def joint_frequencies_rad_s(self, step_index: int = -1) -> FloatArray:
        """Undamped joint frequencies, rad/s ascending, of the assembly at the start of step
        ``step_index`` (-1: at t = 0), with the base free (module docstring)."""
        if step_index < 0:
            return _frequencies(self._initial_tree, np.zeros((self._initial_tree.nb, 4)))
        p = self._plans[step_index]
        return _frequencies(p.tree, p.ref[0])

    @property
    def fastest_joint_frequency_rad_s(self) -> float:
        """The highest undamped joint frequency over the whole sequence, rad/s (0 when every
        joint is locked)."""
        out = 0.0
        for k in range(-1, len(self._plans)):
            w = self.joint_frequencies_rad_s(k)
            if w.size:
                out = max(out, float(w[-1]))
        return out

    def implied_steps(self, t_end_s: float) -> int:
        """Integration steps a run to ``t_end_s`` needs when the fastest joint mode rings:
        :data:`STEPS_PER_PERIOD` per period of it (at least one)."""
        w = self.fastest_joint_frequency_rad_s
        return max(1, math.ceil(t_end_s * w / (2.0 * math.pi) * STEPS_PER_PERIOD))


# -- the simulation --------------------------------------------------------------------------


@dataclass(frozen=True)
class MultibodyResult:
    """Column arrays of one dynamic-multibody simulation, ``n`` samples (SI, radians).

    The attitude columns are those of :class:`orbitwright.physics.dynamics.SimulationResult`,
    for the **base body** (its axes are the structure axes): ``t_s``, ``step_index``,
    ``quaternion_bl``, ``angles_rad``, ``rates_rel_rad_s``, ``rates_inertial_rad_s``,
    ``axis_deviation_rad``, ``mass_kg``; ``inertia_kg_m2`` is the composite's about the
    system CG as the joints are deflected, ``principal_axis_offset_rad`` its principal axes,
    ``relative_momentum_kg_m2_s`` the angular momentum of the joint motion,
    :math:`\\mathbf H - \\mathbf I\\boldsymbol\\omega_0`; ``torques_n_m`` the external torque of
    each model about the system CG; ``jacobi_kg_m2_s2`` the Jacobi integral of the module
    docstring (NaN where it is not defined); ``base_offset_m`` and ``base_velocity_m_s`` the
    base frame's origin relative to the system CG (paper eq. (18)).

    Per jointed part (``joint_ids``, in order of first appearance; NaN while it is absent):
    ``joint_translation_m`` the slide :math:`s`, ``joint_translation_deflection_m``
    :math:`s - s_r`, ``joint_rotation_rad`` ``(n, 3)`` the hinge angles
    :math:`\\beta_x, \\beta_y, \\beta_z`, ``joint_deflection_rad`` their deflections from the
    setpoints.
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
    joint_ids: tuple[str, ...]
    joint_translation_m: dict[str, FloatArray]
    joint_translation_deflection_m: dict[str, FloatArray]
    joint_rotation_rad: dict[str, FloatArray]
    joint_deflection_rad: dict[str, FloatArray]
    segments_s: FloatArray
    orbit_rate_rad_s: float
    fastest_joint_frequency_rad_s: float
    method: str
    rtol: float
    atol: float
    rhs_evaluations: int
    kernel: str = DEFAULT_KERNEL
    model: str = "dynamic"


@dataclass
class _Seg:
    """One integration segment: a fixed assembly with setpoints linear in time."""

    t0: float
    t1: float
    step_index: int
    step_start_s: float
    tree: _Tree
    ref0: FloatArray  # (nb, 4) setpoints at t0
    ref_rate: FloatArray  # (nb, 4)
    lam0: FloatArray | None = None  # (nb,) rod length ratios at t0 (None: all 1)
    lam_rate: FloatArray | None = None  # (nb,) their rates, 1/s

    @property
    def moving(self) -> bool:
        return bool(np.any(self.ref_rate != 0.0)) or self.growing

    @property
    def growing(self) -> bool:
        return self.lam_rate is not None and bool(np.any(self.lam_rate != 0.0))

    def at(self, a: float, b: float) -> _Seg:
        """The part of this segment from ``a`` to ``b``."""
        lam0 = None if self.lam0 is None or self.lam_rate is None else (
            self.lam0 + self.lam_rate * (a - self.t0))
        return _Seg(a, b, self.step_index, self.step_start_s, self.tree,
                    self.ref0 + self.ref_rate * (a - self.t0), self.ref_rate, lam0,
                    self.lam_rate)


@dataclass
class _Switch:
    """Adds and removes at a step's start: map the state onto the new assembly."""

    before: _Tree
    after: _Tree
    ref: FloatArray  # (nb_after, 4) setpoints after the events


def _plan(seq: MultibodySequence, t_end: float) -> list[_Seg | _Switch]:
    items: list[_Seg | _Switch] = []
    tree = seq._initial_tree
    ref_end = np.zeros((tree.nb, 4))
    lam_end: FloatArray | None = None
    last_k, last_start = -1, 0.0
    for p in seq._plans:
        if p.start_s >= t_end:
            break
        if p.tree is not tree:
            items.append(_Switch(tree, p.tree, p.ref[0]))
            tree = p.tree
        local_end = min(p.duration_s, t_end - p.start_s)
        for j in range(p.knots.size - 1):
            a, b = float(p.knots[j]), float(p.knots[j + 1])
            if a >= local_end:
                break
            rate = (p.ref[j + 1] - p.ref[j]) / (b - a)
            t1 = p.start_s + b if b < local_end else min(p.start_s + p.duration_s, t_end)
            lam0 = lam_rate = None
            if p.lam is not None:
                lam0, lam_rate = p.lam[j].copy(), (p.lam[j + 1] - p.lam[j]) / (b - a)
            items.append(_Seg(p.start_s + a, t1, p.index, p.start_s, tree, p.ref[j].copy(),
                              rate, lam0, lam_rate))
        ref_end = p.ref[-1]
        lam_end = None if p.lam is None else p.lam[-1].copy()
        last_k, last_start = p.index, p.start_s
    if t_end > seq.t_end_s or not seq._plans:
        items.append(_Seg(seq.t_end_s, t_end, last_k, last_start, tree, ref_end.copy(),
                          np.zeros_like(ref_end), lam_end,
                          None if lam_end is None else np.zeros_like(lam_end)))
    return items


def _chunk(items: list[_Seg | _Switch], max_segment_s: float | None) -> list[_Seg | _Switch]:
    if max_segment_s is None:
        return items
    out: list[_Seg | _Switch] = []
    for it in items:
        if isinstance(it, _Switch) or it.t1 - it.t0 <= max_segment_s:
            out.append(it)
            continue
        m = math.ceil((it.t1 - it.t0) / max_segment_s)
        edges = np.linspace(it.t0, it.t1, m + 1).tolist()
        edges[-1] = it.t1
        for a, b in itertools.pairwise(edges):
            out.append(it.at(a, b))
    return out


def _switch_state(sw: _Switch, y: FloatArray) -> FloatArray:
    """The state on the new assembly: attitude and base rate kept, joint coordinates and rates
    of the parts that stay kept, new parts at their setpoints and at rest on their parents."""
    a, b = sw.before, sw.after
    old = {(a.ids[int(bd) - 1], int(kd)): j for j, (bd, kd)
           in enumerate(zip(a.dof_body, a.dof_kind, strict=True))}
    out = np.empty(7 + 2 * b.nd)
    out[:7] = y[:7]
    for j, (bd, kd) in enumerate(zip(b.dof_body, b.dof_kind, strict=True)):
        src = old.get((b.ids[int(bd) - 1], int(kd)))
        if src is None:
            out[7 + j] = sw.ref[int(bd), int(kd)]
            out[7 + b.nd + j] = 0.0
        else:
            out[7 + j] = y[7 + src]
            out[7 + b.nd + j] = y[7 + a.nd + src]
    return out


def _rod_shape(tree: _Tree, lam: FloatArray, lam_rate: FloatArray) -> _Shape:
    r"""Mass distribution of ``tree``'s bodies with every rod at ``lam`` times its length in
    the assembly (``(nb,)`` or ``(K, nb)``), growing at ``lam_rate (nb,)`` 1/s (module
    docstring, *Extension*): the CG moves along the rod at half the tip's speed and
    :math:`\mathbf J \propto L^2`."""
    half = 0.5 * tree.rod_length
    cg0 = tree.cg0 + ((lam - 1.0) * half)[..., None] * tree.rod_axis
    cg_rate = np.broadcast_to((lam_rate * half)[:, None] * tree.rod_axis, cg0.shape)
    return _Shape(cg0, tree.l0 * lam[..., None, None], np.ascontiguousarray(cg_rate),
                  np.broadcast_to(2.0 * lam_rate / lam, lam.shape), lam * lam)


def _drives(sg: _Segment) -> dict[str, FloatArray]:
    """Every part's prescribed rates in segment ``sg``: ``(5,)`` the locked coordinates'
    setpoint rates and the extension speed of a rod, m/s."""
    tr, seg = sg.tree, sg.seg
    speed = (np.zeros(tr.nb) if seg.lam_rate is None else seg.lam_rate * tr.rod_length)
    return {key: np.append(np.where(tr.free[i], 0.0, seg.ref_rate[i]), speed[i])
            for i, key in enumerate(tr.ids, start=1)}


def _prescribed_jump(sg: _Segment, y: FloatArray, before: Mapping[str, FloatArray]
                     ) -> FloatArray:
    r"""The state after the rates of prescribed coordinates change at the start of segment
    ``sg`` (a drive starts or stops: ``before`` holds every part's locked-coordinate rates of
    the segment before). The drives' reactions are impulsive but act on the prescribed
    coordinates only, so the generalised momenta of the free speeds are continuous:
    :math:`\mathbf M_{gg}\mathbf u_g^+ + \mathbf M_{gp}\dot{\boldsymbol\eta}_p^+ =
    \mathbf M_{gg}\mathbf u_g^- + \mathbf M_{gp}\dot{\boldsymbol\eta}_p^-` — for the base's
    rows the total angular momentum about the system CG, the kinematic engine's rule. An
    extension starting or stopping is a drive too: the generalised momentum of its velocities
    (:attr:`_Eval.momentum_shape`) enters the same balance."""
    tr, seg = sg.tree, sg.seg
    old = np.zeros((tr.nb, 5))
    for i, key in enumerate(tr.ids, start=1):
        if key in before:
            old[i] = before[key]
    new = np.zeros((tr.nb, 5))
    for i, v in enumerate(_drives(sg).values(), start=1):
        new[i] = v
    if np.array_equal(old, new):
        return y
    kt = tr.kinematic((seg.ref0 != 0.0) | (seg.ref_rate != 0.0) | (old[:, :4] != 0.0))
    nd = tr.nd
    eta = seg.ref0.copy()
    eta.ravel()[tr.flat] = y[7:7 + nd]
    lam = np.ones(tr.nb) if seg.lam0 is None else seg.lam0
    length = np.where(tr.rod_length > 0.0, tr.rod_length, 1.0)
    p_shape = []
    for rates in (old, new):
        ev = _evaluate(kt, eta[None], np.zeros((1, kt.nd)), np.zeros((1, 3)),
                       np.array([[0.0, 0.0, 1.0]]), 0.0, False,
                       _rod_shape(tr, lam, rates[:, 4] / length))
        mm = ev.mass_matrix[0]
        assert ev.momentum_shape is not None
        p_shape.append(ev.momentum_shape[0])
    u = np.zeros(kt.n)
    u[:3] = y[4:7]
    u[3 + kt.gen_pos] = y[7 + nd:]
    u[3 + kt.drv_pos] = old[:, :4].ravel()[kt.flat][kt.drv_pos]
    sel, drv = kt.sel, 3 + kt.drv_pos
    p = ((mm @ u + p_shape[0] - p_shape[1])[sel]
         - mm[np.ix_(sel, drv)] @ new[:, :4].ravel()[kt.flat][kt.drv_pos])
    ug = np.linalg.solve(mm[np.ix_(sel, sel)], p)
    out = y.copy()
    out[4:7] = ug[:3]
    out[7 + nd:] = ug[3:]
    return out


def _lvlh_columns(q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Columns y (negative orbit normal) and z (nadir) of :math:`C_{BL}` for ``(K, 4)``
    quaternions (normalised here)."""
    q = q / np.sqrt((q * q).sum(axis=1, keepdims=True))
    q0, q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    out = np.empty((q.shape[0], 2, 3))
    out[:, 0, 0] = 2.0 * (q1 * q2 + q0 * q3)
    out[:, 0, 1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    out[:, 0, 2] = 2.0 * (q2 * q3 - q0 * q1)
    out[:, 1, 0] = 2.0 * (q1 * q3 - q0 * q2)
    out[:, 1, 1] = 2.0 * (q2 * q3 + q0 * q1)
    out[:, 1, 2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return out[:, 0], out[:, 1]


class _GimbalLimit(Exception):
    """A middle hinge passed :data:`GIMBAL_LIMIT_RAD` at ``t_s``."""

    def __init__(self, t_s: float) -> None:
        super().__init__(t_s)
        self.t_s = t_s


class _Segment:
    """Right-hand side, Jacobian and outputs of one segment."""

    def __init__(self, seg: _Seg, omega: float, models: Sequence[TorqueModel],
                 kernel: str = "mujoco") -> None:
        self.seg = seg
        self.tree = seg.tree
        self.omega = omega
        self.gravity = any(isinstance(m, GravityGradient) for m in models)
        self.others = [m for m in models if not isinstance(m, GravityGradient)]
        self.models = list(models)
        t = self.tree
        self.ny = 7 + 2 * t.nd
        self.hy = np.flatnonzero((t.dof_kind == 2) & t.gimbal[t.dof_body])
        self.hy_state = 7 + self.hy
        self.nfev = 0
        # locked coordinates away from zero or moving: prescribed coordinates of the kinematics
        self.kt = t.kinematic((seg.ref0 != 0.0) | (seg.ref_rate != 0.0))
        kt = self.kt
        self.drv_ref0 = seg.ref0.ravel()[kt.flat][kt.drv_pos]
        self.drv_rate = seg.ref_rate.ravel()[kt.flat][kt.drv_pos]
        self.mj = kt.mujoco() if kernel == "mujoco" else None
        self.ref0f = seg.ref0.ravel()[t.flat]
        self.ratef = seg.ref_rate.ravel()[t.flat]
        # the springs and dampers: -K(η - η_r0 - η̇_r (t - t0)) - C(η̇ - η̇_r)
        self.kf_ref = t.kf * self.ref0f + t.cf * self.ratef
        self.k_ratef = t.kf * self.ratef
        self.moving = bool(np.any(self.ratef != 0.0))

    def shape(self, t: float | FloatArray) -> _Shape | None:
        """The bodies' mass distribution at ``t`` (scalar, or ``(K,)`` for a leading axis)
        while rods extend, None when none has changed length in this step."""
        s = self.seg
        if s.lam0 is None or s.lam_rate is None:
            return None
        tt = np.asarray(t, dtype=float)[..., None]
        return _rod_shape(self.tree, s.lam0 + s.lam_rate * (tt - s.t0), s.lam_rate)

    def _full(self, t: float, ef: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Every joint coordinate ``(K, nb, 4)`` and the setpoints ``(nb, 4)`` at ``t``."""
        tr, s = self.tree, self.seg
        ref = s.ref0 + s.ref_rate * (t - s.t0)
        eta = np.repeat(ref[None], ef.shape[0], axis=0)
        eta.reshape(ef.shape[0], -1)[:, tr.flat] = ef
        return eta, ref

    def kinematic_rates(self, df: FloatArray) -> FloatArray:
        """``(K, nd_kin)`` the rates of every coordinate of the kinematics from those of the
        free ones ``df (K, nd)``: the prescribed ones move at their setpoints' rates."""
        kt = self.kt
        if kt is self.tree:
            return df
        out = np.empty((df.shape[0], kt.nd))
        out[:, kt.gen_pos] = df
        out[:, kt.drv_pos] = self.drv_rate
        return out

    def kinematic_coordinates(self, t: float, ef: FloatArray) -> FloatArray:
        """``(nd_kin,)`` every coordinate of the kinematics of one state (free ones ``ef``)."""
        kt = self.kt
        if kt is self.tree:
            return ef
        out = np.empty(kt.nd)
        out[kt.gen_pos] = ef
        out[kt.drv_pos] = self.drv_ref0 + self.drv_rate * (t - self.seg.t0)
        return out

    def derivatives(self, t: float, y: FloatArray) -> tuple[FloatArray, _Eval, FloatArray]:
        """``dy/dt (K, ny)`` of states ``y (K, ny)``, the kernel's results and the base's
        rate relative to LVLH ``(K, 3)``."""
        tr = self.tree
        nd = tr.nd
        kk = y.shape[0]
        self.nfev += kk
        q = y[:, :4] / np.sqrt((y[:, :4] * y[:, :4]).sum(axis=1, keepdims=True))
        w0 = y[:, 4:7]
        ef, df = y[:, 7:7 + nd], y[:, 7 + nd:]
        ycol, zcol = _lvlh_columns(q)
        eta, ref = self._full(t, ef)
        ev = _evaluate(self.kt, eta, self.kinematic_rates(df), w0, zcol, self.omega,
                       self.gravity, self.shape(t))
        if self.kt is not tr:
            sel = self.kt.sel
            ev = ev._replace(mass_matrix=ev.mass_matrix[:, sel][:, :, sel],
                             forces=ev.forces[:, sel])
        forces = ev.forces
        rf = ref.ravel()[tr.flat]
        rr = self.seg.ref_rate.ravel()[tr.flat]
        forces[:, 3:] -= tr.kf * (ef - rf) + tr.cf * (df - rr)
        if self.others:
            for k in range(kk):
                c_bl = dcm_from_quaternion(q[k])
                ctx = TorqueContext(self.omega, self.omega * t, ev.mass_matrix[k, :3, :3],
                                    tr.total_mass, ev.cg_m[k], self.seg.step_index,
                                    t - self.seg.step_start_s)
                for m in self.others:
                    forces[k, :3] += m.torque(t, c_bl, w0[k], ctx)
        if kk == 1:
            x, info = _dposv(ev.mass_matrix[0], forces[0])[1:]
            if info != 0:
                raise RuntimeError("the mass matrix is not positive definite")
            udot = x[None]
        else:
            udot = np.linalg.solve(ev.mass_matrix, forces[..., None])[..., 0]
        wr = w0 + self.omega * ycol
        out = np.empty_like(y)
        q0, qv = q[:, :1], q[:, 1:]
        out[:, :1] = -0.5 * (qv * wr).sum(axis=1, keepdims=True)
        out[:, 1:4] = 0.5 * (q0 * wr + _cross(qv, wr))
        out[:, 4:7] = udot[:, :3]
        out[:, 7:7 + nd] = df
        out[:, 7 + nd:] = udot[:, 3:]
        return out, ev, wr

    def rhs(self, t: float, y: FloatArray) -> FloatArray:
        """``dy/dt`` for :func:`~scipy.integrate.solve_ivp`. A state with a middle hinge past
        :data:`GIMBAL_LIMIT_RAD` stops the run (checked here rather than by an event
        function, which ``solve_ivp`` would evaluate on every step at a cost comparable to
        the step's)."""
        if self.hy.size and (float(np.max(y[self.hy_state])) > GIMBAL_LIMIT_RAD
                             or float(np.min(y[self.hy_state])) < -GIMBAL_LIMIT_RAD):
            raise _GimbalLimit(t)
        if y.ndim == 1:
            if self.mj is not None:
                return self._rhs_mujoco(t, y)
            return np.asarray(self.derivatives(t, y[None])[0][0])
        return np.asarray(self.derivatives(t, y.T)[0].T)

    def _rhs_mujoco(self, t: float, y: FloatArray) -> FloatArray:
        """``dy/dt (ny,)`` of one state, the accelerations from MuJoCo
        (:mod:`orbitwright.physics.mujoco_kernel`)."""
        mj = self.mj
        assert mj is not None
        tr = self.tree
        nd = tr.nd
        self.nfev += 1
        q0, q1, q2, q3 = y[:4].tolist()
        norm = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
        q0, q1, q2, q3 = q0 / norm, q1 / norm, q2 / norm, q3 / norm
        q = np.array((q0, q1, q2, q3))
        w0, ef, df = y[4:7], y[7:7 + nd], y[7 + nd:]
        shape = self.shape(t)
        if self.kt is tr:
            mj.position(q, w0, ef, df, self.omega, self.gravity, shape)
        else:
            mj.position(q, w0, self.kinematic_coordinates(t, ef),
                        self.kinematic_rates(df[None])[0], self.omega, self.gravity, shape)
        force = self.kf_ref - tr.kf * ef - tr.cf * df
        if self.moving:
            force += (t - self.seg.t0) * self.k_ratef
        torque = None
        if self.others:
            c_bl = dcm_from_quaternion(q)
            cg, inertia = mj.system_cg_and_inertia()
            ctx = TorqueContext(self.omega, self.omega * t, inertia, tr.total_mass, cg,
                                self.seg.step_index, t - self.seg.step_start_s)
            torque = np.zeros(3)
            for m in self.others:
                torque += m.torque(t, c_bl, w0, ctx)
        udot = mj.accelerations(force, torque)
        wx, wy, wz = w0.tolist()
        # ω relative to LVLH: ω0 + Ω C_BL ŷ (C_BL's second column)
        om = self.omega
        wx += om * 2.0 * (q1 * q2 + q0 * q3)
        wy += om * (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3)
        wz += om * 2.0 * (q2 * q3 - q0 * q1)
        out = np.empty(self.ny)
        out[:4] = (-0.5 * (q1 * wx + q2 * wy + q3 * wz), 0.5 * (q0 * wx + q2 * wz - q3 * wy),
                   0.5 * (q0 * wy + q3 * wx - q1 * wz), 0.5 * (q0 * wz + q1 * wy - q2 * wx))
        out[4:7] = udot[:3]
        out[7:7 + nd] = df
        out[7 + nd:] = udot[3:]
        return out

    def jac(self, t: float, y: FloatArray, scale: FloatArray) -> FloatArray:
        """The Jacobian for the implicit methods: with MuJoCo, that of the stiff part from
        one evaluation (:mod:`orbitwright.physics.mujoco_kernel`); with the numpy kernel, a
        forward difference from one batched evaluation of ``ny + 1`` states."""
        if self.mj is not None:
            return self._jac_mujoco(t, y)
        h = np.sqrt(np.finfo(float).eps) * np.maximum(np.abs(y), scale)
        ys = np.repeat(y[None], self.ny + 1, axis=0)
        ys[np.arange(1, self.ny + 1), np.arange(self.ny)] += h
        f = self.derivatives(t, ys)[0]
        return np.asarray(((f[1:] - f[0]) / h[:, None]).T)

    def _jac_mujoco(self, t: float, y: FloatArray) -> FloatArray:
        mj = self.mj
        assert mj is not None
        tr = self.tree
        nd = tr.nd
        self._rhs_mujoco(t, y)
        a = mj.inverse_mass_columns()  # (3 + nd, nd)
        q = y[:4] / math.sqrt(float(y[:4] @ y[:4]))
        q0, q1, q2, q3 = q
        wr = y[4:7] + self.omega * np.array([2.0 * (q1 * q2 + q0 * q3),
                                             q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
                                             2.0 * (q2 * q3 - q0 * q1)])
        jm = np.zeros((self.ny, self.ny))
        wx, wy, wz = wr
        jm[:4, :4] = 0.5 * np.array([[0.0, -wx, -wy, -wz], [wx, 0.0, wz, -wy],
                                     [wy, -wz, 0.0, wx], [wz, wy, -wx, 0.0]])
        jm[:4, 4:7] = 0.5 * np.array([[-q1, -q2, -q3], [q0, -q3, q2], [q3, q0, -q1],
                                      [-q2, q1, q0]])
        rows = np.r_[4:7, 7 + nd:self.ny]
        jm[rows, 7:7 + nd] = -a * tr.kf
        jm[rows, 7 + nd:] = -a * tr.cf
        jm[7:7 + nd, 7 + nd:] = np.eye(nd)
        return jm



def simulate(
    sequence: MultibodySequence,
    *,
    orbit_rate_rad_s: float,
    t_end_s: float,
    sample_s: float,
    initial_angles_rad: ArrayLike = (0.0, 0.0, 0.0),
    initial_rates_rad_s: ArrayLike = (0.0, 0.0, 0.0),
    initial_joints: Mapping[str, tuple[ArrayLike, ArrayLike]] | None = None,
    torques: Sequence[TorqueModel] = (GravityGradient(),),
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    method: str = DEFAULT_METHOD,
    kernel: str = DEFAULT_KERNEL,
    max_segment_s: float | None = None,
    max_samples: int = 5_000_000,
    progress: Callable[[float], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> MultibodyResult:
    r"""Simulate a structure of parts on compliant joints on a circular orbit (module
    docstring).

    Parameters
    ----------
    sequence
        The parts, joints and steps.
    orbit_rate_rad_s, t_end_s, sample_s
        Orbital rate Ω, end time and output spacing (> 0), as in
        :func:`orbitwright.physics.dynamics.simulate`.
    initial_angles_rad, initial_rates_rad_s
        Attitude (3-2-1) of the base relative to LVLH at t = 0 and its rate relative to LVLH,
        body axes. The parts start at rest relative to their parents.
    initial_joints
        Optional component id → (deflections ``(4,)`` [m, rad, rad, rad] from the setpoints,
        rates ``(4,)``) at t = 0 for parts of the structure at t = 0 (locked coordinates
        must be zero).
    torques
        External load models; :class:`~orbitwright.physics.torques.GravityGradient` becomes
        the per-body tidal force and gravity-gradient torque, any other model acts on the base
        body. ``()``: no external load.
    rtol, atol, method
        Integrator settings (``atol`` is dimensionless, module docstring).
    kernel
        What evaluates the accelerations of the integrator's states: ``"mujoco"`` (MuJoCo,
        :mod:`orbitwright.physics.mujoco_kernel`) or ``"kane"`` (this module's numpy kernel);
        the two solve the same equations and are cross-checked in the tests. Outputs (mass
        matrix, momentum, Jacobi integral) always come from this module's kernel.
    max_segment_s, progress, should_stop
        As in :func:`orbitwright.physics.dynamics.simulate`.
    max_samples
        Most output samples.

    Raises
    ------
    ValueError
        On inconsistent inputs.
    SimulationCancelled
        When ``should_stop()`` asked for it.
    RuntimeError
        When the integrator fails or a middle hinge reaches the gimbal limit.
    """
    for name, v in (("orbit_rate_rad_s", orbit_rate_rad_s), ("t_end_s", t_end_s),
                    ("sample_s", sample_s), ("rtol", rtol), ("atol", atol)):
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be positive and finite, got {v!r}")
    if max_segment_s is not None and not (math.isfinite(max_segment_s) and max_segment_s > 0.0):
        raise ValueError(f"max_segment_s must be positive and finite, got {max_segment_s!r}")
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {', '.join(KERNELS)}, got {kernel!r}")
    names = [m.name for m in torques]
    if len(set(names)) != len(names):
        raise ValueError(f"torque model names must be unique, got {names}")
    angles0 = np.asarray(initial_angles_rad, dtype=float).reshape(3)
    rates0 = np.asarray(initial_rates_rad_s, dtype=float).reshape(3)
    if not (np.all(np.isfinite(angles0)) and np.all(np.isfinite(rates0))):
        raise ValueError("initial angles and rates must be finite")
    omega = float(orbit_rate_rad_s)
    t_end = float(t_end_s)
    nsamp = math.floor(t_end / sample_s * (1.0 + 1e-12))
    if nsamp + 2 > max_samples:
        raise ValueError(f"t_end_s / sample_s gives {nsamp + 1} samples, more than the "
                         f"{max_samples} allowed")
    times = np.arange(nsamp + 1, dtype=float) * sample_s
    if times[-1] >= t_end * (1.0 - 1e-12):
        times[-1] = t_end
    else:
        times = np.append(times, t_end)

    tree0 = sequence._initial_tree
    c0 = dcm_from_euler321(angles0)
    y = np.zeros(7 + 2 * tree0.nd)
    y[:4] = quaternion_from_dcm(c0)
    y[4:7] = rates0 - omega * c0[:, 1]
    for key, (defl, rate) in (initial_joints or {}).items():
        if key not in tree0.index:
            raise ValueError(f"initial_joints: '{key}' is not a part on a joint at t = 0")
        b = tree0.index[key]
        dv = np.asarray(defl, dtype=float).reshape(4)
        rv = np.asarray(rate, dtype=float).reshape(4)
        if np.any((dv != 0.0) & ~tree0.free[b]) or np.any((rv != 0.0) & ~tree0.free[b]):
            raise ValueError(f"initial_joints: '{key}' has locked coordinates set")
        for j in np.flatnonzero(tree0.dof_body == b):
            y[7 + j] = dv[tree0.dof_kind[j]]
            y[7 + tree0.nd + j] = rv[tree0.dof_kind[j]]

    items = _chunk(_plan(sequence, t_end), max_segment_s)
    implicit = method in ("LSODA", "Radau", "BDF")
    parts: list[dict[str, FloatArray]] = []
    joint_cols: list[dict[str, dict[str, FloatArray]]] = []
    segments: list[tuple[float, float]] = []
    nfev = 0
    pos = 0
    # the prescribed rates of the segment before: none at t = 0, where the initial rates are
    # those of the structure before its first step starts (the kinematic engine's rule)
    drives: dict[str, FloatArray] = {}
    for it in items:
        if isinstance(it, _Switch):
            y = _switch_state(it, y)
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
        sg = _Segment(it, omega, torques, kernel)
        tr = it.tree
        y = _prescribed_jump(sg, y, drives)
        drives = _drives(sg)
        scale = _state_scale(tr, omega)
        y[:4] /= np.linalg.norm(y[:4])
        kwargs: dict[str, object] = {}
        if implicit:
            kwargs["jac"] = lambda t, yy, sg=sg, scale=scale: sg.jac(t, yy, scale)
        try:
            sol = solve_ivp(sg.rhs, (it.t0, it.t1), y, method=method, t_eval=t_eval,
                            rtol=rtol, atol=atol * scale, **kwargs)
        except _GimbalLimit as e:
            raise RuntimeError(f"at t = {e.t_s:.6g} s a joint's middle hinge (y) reached "
                               f"{math.degrees(GIMBAL_LIMIT_RAD):g}°, where the three-hinge "
                               "joint is singular") from None
        nfev += sg.nfev
        if not sol.success:
            raise RuntimeError(f"integration failed at t = {it.t0:.6g} s: {sol.message}")
        y = sol.y[:, -1].copy()
        if t_sel.size:
            out, jc = _outputs(sg, t_sel, sol.y[:, : t_sel.size].T)
            parts.append(out)
            joint_cols.append(jc)
        segments.append((it.t0, it.t1))
        if progress is not None:
            progress(min(1.0, it.t1 / t_end))

    cat = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    ids = tuple(sequence.joint_ids)
    n = cat["t_s"].shape[0]
    jt: dict[str, dict[str, FloatArray]] = {}
    for what, width in (("translation", 1), ("translation_deflection", 1), ("rotation", 3),
                        ("deflection", 3)):
        jt[what] = {}
        for key in ids:
            blocks = []
            for p, jc in zip(parts, joint_cols, strict=True):
                m = p["t_s"].shape[0]
                got = jc[what].get(key)
                blocks.append(got if got is not None else np.full((m, width), np.nan))
            col = np.concatenate(blocks) if blocks else np.full((n, width), np.nan)
            jt[what][key] = col[:, 0] if width == 1 else col
    return MultibodyResult(
        **common_columns(cat, names),
        joint_ids=ids,
        joint_translation_m=jt["translation"],
        joint_translation_deflection_m=jt["translation_deflection"],
        joint_rotation_rad=jt["rotation"],
        joint_deflection_rad=jt["deflection"],
        segments_s=np.array(segments, dtype=float).reshape(-1, 2),
        orbit_rate_rad_s=omega,
        fastest_joint_frequency_rad_s=sequence.fastest_joint_frequency_rad_s,
        method=method,
        rtol=rtol,
        atol=atol,
        rhs_evaluations=nfev,
        kernel=kernel,
    )


def _state_scale(tree: _Tree, omega: float) -> FloatArray:
    """Per-state scale of the absolute tolerance (module docstring)."""
    i_sys = _rest_matrix(tree, np.zeros((tree.nb, 4)))[:3, :3]
    length = math.sqrt(float(np.trace(i_sys)) / tree.total_mass)
    slide = tree.dof_kind == 0
    pos = np.where(slide, length, 1.0)
    return np.concatenate([np.ones(4), np.full(3, omega), pos, omega * pos])


_OUTPUT_BATCH = 512


def _outputs(sg: _Segment, t: FloatArray, ys: FloatArray
             ) -> tuple[dict[str, FloatArray], dict[str, dict[str, FloatArray]]]:
    """Sampled outputs of one segment (``t (m,)``, ``ys (m, ny)``)."""
    tr, seg, omega = sg.tree, sg.seg, sg.omega
    nd = tr.nd
    m = t.shape[0]
    mm = np.empty((m, sg.kt.n, sg.kt.n))  # every coordinate of the kinematics
    cg = np.empty((m, 3))
    cgv = np.empty((m, 3))
    eta_all = np.empty((m, tr.nb, 4))
    h_shape = np.zeros((m, 3))
    refs = seg.ref0 + seg.ref_rate * (t - seg.t0)[:, None, None]
    for a in range(0, m, _OUTPUT_BATCH):
        b = min(m, a + _OUTPUT_BATCH)
        y = ys[a:b]
        eta = refs[a:b].copy()
        eta.reshape(b - a, -1)[:, tr.flat] = y[:, 7:7 + nd]
        eta_all[a:b] = eta
        _, zcol = _lvlh_columns(y[:, :4])
        ev = _evaluate(sg.kt, eta, sg.kinematic_rates(y[:, 7 + nd:]), y[:, 4:7], zcol, omega,
                       False, sg.shape(t[a:b]))
        mm[a:b], cg[a:b], cgv[a:b] = ev.mass_matrix, ev.cg_m, ev.cg_velocity_m_s
        if ev.momentum_shape is not None:
            h_shape[a:b] = ev.momentum_shape[:, :3]
    q = ys[:, :4] / np.linalg.norm(ys[:, :4], axis=1, keepdims=True)
    c = dcm_from_quaternion(q)
    w0 = ys[:, 4:7]
    wr = w0 + omega * c[:, :, 1]
    u = np.concatenate([w0, sg.kinematic_rates(ys[:, 7 + nd:])], axis=1)
    hb = np.einsum("kij,kj->ki", mm[:, :3], u) + h_shape
    inertia = mm[:, :3, :3].copy()
    h_rel = hb - np.einsum("kij,kj->ki", inertia, w0)
    nadir = c[:, :, 2]
    torques: dict[str, FloatArray] = {}
    for mo in sg.models:
        if isinstance(mo, GravityGradient):
            torques[mo.name] = 3.0 * omega**2 * _cross(nadir,
                                                       np.einsum("kij,kj->ki", inertia, nadir))
            continue
        out = np.empty((m, 3))
        for k in range(m):
            ctx = TorqueContext(omega, omega * float(t[k]), inertia[k], tr.total_mass, cg[k],
                                seg.step_index, float(t[k] - seg.step_start_s))
            out[k] = mo.torque(float(t[k]), c[k], w0[k], ctx)
        torques[mo.name] = out
    # any model other than gravity gradient acts on the base only as a torque (a conservative
    # one's potential is defined for the composite): the Jacobi integral is then left undefined
    conservative = not seg.moving and all(isinstance(mo, GravityGradient) for mo in sg.models)
    jac = np.full(m, np.nan)
    if conservative:
        ur = np.concatenate([wr, sg.kinematic_rates(ys[:, 7 + nd:])], axis=1)
        kin = 0.5 * np.einsum("ki,kij,kj->k", ur, mm, ur)
        defl = ys[:, 7:7 + nd] - refs.reshape(m, -1)[:, tr.flat]
        spring = 0.5 * np.sum(np.where(np.isfinite(tr.kf), tr.kf, 0.0) * defl**2, axis=1)
        n_hat = c[:, :, 1]
        jac = (kin + spring
               - 0.5 * omega**2 * np.einsum("ki,kij,kj->k", n_hat, inertia, n_hat))
        if sg.gravity:
            i_ref = _rest_matrix(tr, seg.ref0, sg.shape(seg.t0))[:3, :3]
            jac += 0.5 * omega**2 * (3.0 * np.einsum("ki,kij,kj->k", nadir, inertia, nadir)
                                     - np.trace(inertia, axis1=1, axis2=2)
                                     + float(np.trace(i_ref)))
    out_cols = segment_columns(t, seg.step_index, omega, q, c, wr, w0, np.full(m, tr.total_mass),
                               inertia, h_rel, hb, jac, cg, cgv, torques)
    jc: dict[str, dict[str, FloatArray]] = {"translation": {}, "translation_deflection": {},
                                            "rotation": {}, "deflection": {}}
    for i, key in enumerate(tr.ids, start=1):
        eta = eta_all[:, i]
        defl = eta - refs[:, i]
        jc["translation"][key] = eta[:, :1]
        jc["translation_deflection"][key] = defl[:, :1]
        jc["rotation"][key] = eta[:, 1:]
        jc["deflection"][key] = defl[:, 1:]
    return out_cols, jc
