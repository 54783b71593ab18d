r"""External torque models for the attitude simulation (paper eqs. (1), (3)-(4); PHYSICS.md §§1, 6).

The seam every model of :mod:`orbitwright.physics.attitude` shares. A torque model is an object
with a ``name`` and a method

.. code-block:: python

    loads(t_s, c_bl, omega_rad_s, ctx) -> BodyLoads

returning a force at the CG and a pure torque on **every body** (structure axes, N and N·m).
``ctx.bodies`` (:class:`BodyPoses`) says where every body is: its CG relative to the system CG,
its attitude, mass and inertia, in the rigid, kinematic and dynamic models alike, so a force on
an appendage acts where the appendage is. The engines add the loads up as the model needs them:
the rigid and kinematic models through their moment about the system CG,
:math:`\mathbf T = \sum_i \boldsymbol\rho_i\times\mathbf f_i + \boldsymbol\tau_i`, the dynamic
model body by body in its equations of motion (their generalised forces). The orbit itself is
prescribed circular (PHYSICS.md §1), so the net force is not integrated.

A model whose torque on the whole structure depends on the composite alone may also implement
``torque(t_s, c_bl, omega_rad_s, ctx) -> ndarray (3,)`` (:class:`CompositeTorqueModel`); the
rigid and kinematic engines then call that (same result, cheaper). Gravity gradient is one, and
the dynamic model's kernels evaluate it natively as the tidal force and gravity-gradient torque
on every body (the same loads as :meth:`GravityGradient.loads`).

Arguments passed to every model
-------------------------------
``t_s``
    Time since the start of the simulation, s.
``c_bl``
    Direction cosine matrix :math:`C_{BL}` (LVLH components → body components,
    :mod:`orbitwright.physics.rotations`). Its columns are the LVLH axes in body axes:
    ``c_bl[:, 0]`` the flight direction, ``c_bl[:, 1]`` the LVLH y axis (negative orbit normal),
    ``c_bl[:, 2]`` the nadir.
``omega_rad_s``
    Inertial angular velocity of the structure (base) frame in body axes, rad/s.
``ctx``
    :class:`TorqueContext`: orbit rate and angle, the composite inertia about the system CG,
    mass, the system CG in the structure frame, where in the plan the instant lies, and the
    bodies' poses.

A model may also offer a *compiled kernel* (:class:`CompiledTorqueModel`:
``compiled_torque() -> CompiledTorque``): a function written in the subset of Python that
numba compiles (floats and float arrays only), which the compiled right-hand sides of the rigid
and kinematic models (:mod:`orbitwright.physics.attitude.compiled`) call instead of the Python
method. A segment takes the compiled path only when every model of the run has one; the
Python methods stay the reference the kernels are tested against.

A model whose loads derive from a potential :math:`V(C_{BL}, \text{poses})` that is fixed in
LVLH also implements ``potential(c_bl, ctx) -> float`` (:class:`ConservativeTorqueModel`); the
engines then report the Jacobi integral (PHYSICS.md §6) whenever every model in use is one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


class BodyPoses(NamedTuple):
    """Where every body of the model is at one instant (``nb`` bodies; structure axes, SI).

    In the rigid and kinematic models the bodies are the plan's components as they are at the
    instant (a moving part where its motion has carried it; a rigid body given by its inertia
    alone is one body ``"structure"``); in the dynamic model they are the base body (every
    component without a joint, ``"base"``) and every part on a joint.
    """

    ids: tuple[str, ...]
    """Body names: component ids, ``"base"`` or ``"structure"``."""
    mass_kg: FloatArray
    """``(nb,)`` masses, kg."""
    position_m: FloatArray
    """``(nb, 3)`` each body's CG relative to the system CG, m."""
    rotation: FloatArray
    """``(nb, 3, 3)`` each body's attitude: its reference axes → structure axes (the identity
    where a body is given in the structure frame as it is, i.e. in the rigid and kinematic
    models; a part's joint rotation in the dynamic model)."""
    inertia_kg_m2: FloatArray
    """``(nb, 3, 3)`` each body's inertia about its own CG, structure axes."""
    surfaces: tuple[object, ...] = ()
    """The bodies' exposed surfaces (area, normal, centre of pressure) for solar pressure and
    drag: filled by the environment models when they come; empty until then."""


class BodyLoads(NamedTuple):
    """A model's loads on every body (``nb`` bodies, structure axes)."""

    force_n: FloatArray
    """``(nb, 3)`` force at each body's CG, N."""
    torque_n_m: FloatArray
    """``(nb, 3)`` pure torque on each body, N·m."""


def moment_about_system_cg(bodies: BodyPoses, loads: BodyLoads) -> FloatArray:
    r"""The loads' moment about the system CG, :math:`\sum_i\boldsymbol\rho_i\times
    \mathbf f_i + \boldsymbol\tau_i` ``(3,)``, structure axes."""
    return np.asarray(np.cross(bodies.position_m, loads.force_n).sum(axis=0)
                      + loads.torque_n_m.sum(axis=0))


class TorqueContext(NamedTuple):
    """What a torque model may use besides the attitude and the rate at one instant.

    A named tuple (cheap to build: one is made at every evaluation of the equations of motion).
    """

    orbit_rate_rad_s: float
    """Orbital rate Ω of the circular orbit, rad/s."""
    orbit_angle_rad: float
    """Orbital angle Ω·t travelled since the start of the simulation, rad."""
    inertia_kg_m2: FloatArray
    """``(3, 3)`` composite inertia about the instantaneous system CG, structure axes."""
    mass_kg: float
    """Composite mass, kg (NaN for a rigid body given by its inertia alone)."""
    cg_m: FloatArray
    """``(3,)`` system CG in the structure frame (base-body origin), m."""
    step_index: int
    """Plan step the instant lies in (-1: before the first step, or a rigid run)."""
    tau_s: float
    """Time since the start of that step, s."""
    bodies: BodyPoses | None = None
    """Every body's pose; always given to :meth:`TorqueModel.loads` and
    :meth:`ConservativeTorqueModel.potential` (``None`` only where the rigid and kinematic
    engines call :meth:`CompositeTorqueModel.torque`)."""


class TorqueModel(Protocol):
    """External loads on every body (see the module docstring)."""

    @property
    def name(self) -> str:
        """Unique key of the model in the simulation output."""
        ...

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """Force at the CG and pure torque on each body of ``ctx.bodies``, structure axes."""
        ...


@runtime_checkable
class CompositeTorqueModel(TorqueModel, Protocol):
    """A model whose torque about the system CG is a function of the composite alone."""

    def torque(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
               ctx: TorqueContext) -> FloatArray:
        """Torque ``(3,)`` about the system CG, body axes, N·m (the moment of :meth:`loads`)."""
        ...


@runtime_checkable
class ConservativeTorqueModel(TorqueModel, Protocol):
    """A torque model derived from a potential fixed in the LVLH frame.

    For a small rotation of the body by :math:`\\delta\\boldsymbol\\alpha` (body axes) the
    potential changes by :math:`-\\mathbf{T}\\cdot\\delta\\boldsymbol\\alpha`.
    """

    def potential(self, c_bl: FloatArray, ctx: TorqueContext) -> float:
        """Potential energy, J."""
        ...


class CompiledTorque(NamedTuple):
    """A torque model's compiled kernel: which one, and its parameters.

    ``kernel`` is one of the ``KERNEL_*`` codes below, each the key of a numba-compatible
    function of this module with the signature

    .. code-block:: python

        kernel(params, t_s, c, omega_rad_s, inertia, orbit_rate_rad_s, out) -> None

    (``params (p,)``: :attr:`params`; ``c (9,)``: :math:`C_{BL}` row by row; ``omega_rad_s
    (3,)``; ``inertia (6,)``: Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the system CG; ``out (3,)``:
    the torque about the system CG, body axes, N·m, **added** to it); a conservative model's
    code also keys its potential, ``potential(params, c, inertia, orbit_rate_rad_s) -> float``
    (J), for the Jacobi column. The compiled engine
    dispatches on the code (``physics/attitude/compiled/rhs.py``); a model whose code it does not
    know runs on the Python path.
    """

    kernel: int
    params: tuple[float, ...] | FloatArray = ()
    """Floats (a tuple, or an array for long ones such as a packed environment table)."""


KERNEL_GRAVITY_GRADIENT = 1
"""Code of :func:`gravity_gradient_kernel`."""
KERNEL_SOLAR_PRESSURE = 2
KERNEL_AERODYNAMIC = 3
KERNEL_MAGNETIC_RESIDUAL = 4
KERNEL_MAGNETIC_CONTROL = 5
"""Codes of the environment's kernels (:mod:`orbitwright.physics.attitude.compiled.
environment`: solar pressure, drag, the residual dipole, the magnetic control laws)."""


class SegmentSpan(NamedTuple):
    """One integration segment of the rigid or kinematic model, as a torque model sees it
    (:meth:`SegmentedTorqueModel.for_segment`)."""

    t0_s: float
    t1_s: float
    step_index: int
    """Plan step the segment lies in (-1: before the first step, or a rigid run)."""
    step_start_s: float
    static: bool
    """Nothing moves in it: the inertia, the CG and every part are constant."""
    cg_m: FloatArray
    """``(3,)`` the system CG in the structure frame where ``static``."""
    piece_s: tuple[float, float] | None = None
    """The span of the integration piece this segment was cut from at the torque models'
    breakpoints (the same for every segment cut from it; None: the segment itself): what
    depends on the structure alone may be built once over it and shared."""


@runtime_checkable
class SegmentedTorqueModel(TorqueModel, Protocol):
    """A model whose torque has known discontinuities in time, or which has a compiled kernel
    only for a given segment (the environment's models).

    ``breakpoints(t0_s, t1_s)`` gives the instants strictly inside the span where its torque
    (or a derivative the integrator would stumble on) jumps as a known function of time (a
    shadow boundary, a control window's edge); the rigid and kinematic models start a new
    segment there. ``for_segment(span)`` gives the model to use inside one segment: the same
    loads (its Python methods stay the reference), with a compiled kernel
    (:class:`CompiledTorqueModel`) where it has one for that segment.
    """

    def breakpoints(self, t0_s: float, t1_s: float) -> FloatArray:
        """Instants in ``(t0_s, t1_s)`` where a new segment must start."""
        ...

    def for_segment(self, span: SegmentSpan) -> TorqueModel:
        """The model inside ``span``."""
        ...


def gravity_gradient_kernel(params: FloatArray, t_s: float, c: FloatArray,
                            omega_rad_s: FloatArray, inertia: FloatArray,
                            orbit_rate_rad_s: float, out: FloatArray) -> None:
    r""":meth:`GravityGradient.torque` as a compiled kernel (:class:`CompiledTorque`):
    :math:`3\Omega^2\,\hat c\times(I\hat c)` (paper eqs. (3)-(4)) added to ``out``, with
    :math:`\hat c` = column 2 of :math:`C_{BL}` (``c[2], c[5], c[8]``)."""
    c0, c1, c2 = c[2], c[5], c[8]
    a00, a11, a22, a01, a02, a12 = (inertia[0], inertia[1], inertia[2], inertia[3], inertia[4],
                                    inertia[5])
    i0 = a00 * c0 + a01 * c1 + a02 * c2
    i1 = a01 * c0 + a11 * c1 + a12 * c2
    i2 = a02 * c0 + a12 * c1 + a22 * c2
    k = 3.0 * orbit_rate_rad_s**2
    out[0] += k * (c1 * i2 - c2 * i1)
    out[1] += k * (c2 * i0 - c0 * i2)
    out[2] += k * (c0 * i1 - c1 * i0)


def gravity_gradient_potential_kernel(params: FloatArray, c: FloatArray, inertia: FloatArray,
                                      orbit_rate_rad_s: float) -> float:
    r""":meth:`GravityGradient.potential` as a compiled kernel:
    :math:`\tfrac32\Omega^2\,\hat c^T I\hat c`, J."""
    c0, c1, c2 = c[2], c[5], c[8]
    quad = (inertia[0] * c0 * c0 + inertia[1] * c1 * c1 + inertia[2] * c2 * c2
            + 2.0 * (inertia[3] * c0 * c1 + inertia[4] * c0 * c2 + inertia[5] * c1 * c2))
    return float(1.5 * orbit_rate_rad_s**2 * quad)


@runtime_checkable
class CompiledTorqueModel(TorqueModel, Protocol):
    """A torque model that also has a compiled kernel (module docstring)."""

    def compiled_torque(self) -> CompiledTorque:
        """Its kernel's code and parameters."""
        ...


def _body_poses(ctx: TorqueContext) -> BodyPoses:
    if ctx.bodies is None:
        raise ValueError("this model needs the bodies' poses (TorqueContext.bodies)")
    return ctx.bodies


@dataclass(frozen=True)
class GravityGradient:
    r"""Gravity-gradient torque of the composite on a circular orbit (paper eqs. (3)-(4)).

    With :math:`\hat{\mathbf{c}} = C_{BL}\hat{\mathbf{z}}` the nadir unit vector in body axes
    and :math:`\mathbf{I}` the inertia about the system CG,

    .. math:: \mathbf{T}_{GG} = 3\Omega^2\,\hat{\mathbf{c}} \times (\mathbf{I}\hat{\mathbf{c}}),
              \qquad V_{GG} = \tfrac32\Omega^2\,\hat{\mathbf{c}}^T\mathbf{I}\hat{\mathbf{c}}

    (first order in the structure size over the orbit radius; Hughes, *Spacecraft Attitude
    Dynamics*, §8.1). For a pitch offset θ it reduces to paper eq. (4),
    :math:`T_y = -\tfrac32\Omega^2(I_x - I_z)\sin 2\theta`. The whole tensor is used, so
    products of inertia produce the torque that drives the body toward its principal axes
    (paper §III.C). Body by body (:meth:`loads`, PHYSICS.md §6) it is the tidal force
    :math:`\mathbf f_i = -\Omega^2 m_i[\boldsymbol\rho_i - 3(\hat{\mathbf c}\cdot
    \boldsymbol\rho_i)\hat{\mathbf c}]` and the torque :math:`3\Omega^2\hat{\mathbf c}\times
    (\mathbf J_i\hat{\mathbf c})`, whose moment about the system CG is :math:`\mathbf T_{GG}`.
    """

    name: str = "gravity_gradient"

    def torque(
        self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray, ctx: TorqueContext
    ) -> FloatArray:
        """:math:`3\\Omega^2\\,\\hat c\\times(I\\hat c)`, N·m (body axes)."""
        c0, c1, c2 = c_bl[:, 2].tolist()
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = ctx.inertia_kg_m2.tolist()
        i0 = a00 * c0 + a01 * c1 + a02 * c2
        i1 = a10 * c0 + a11 * c1 + a12 * c2
        i2 = a20 * c0 + a21 * c1 + a22 * c2
        k = 3.0 * ctx.orbit_rate_rad_s**2
        return np.array([k * (c1 * i2 - c2 * i1), k * (c2 * i0 - c0 * i2), k * (c0 * i1 - c1 * i0)])

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """The tidal force and gravity-gradient torque on every body (class docstring)."""
        b = _body_poses(ctx)
        c = c_bl[:, 2]
        om2 = ctx.orbit_rate_rad_s**2
        rho = b.position_m
        force = -om2 * b.mass_kg[:, None] * (rho - 3.0 * (rho @ c)[:, None] * c)
        torque = 3.0 * om2 * np.cross(c, b.inertia_kg_m2 @ c)
        return BodyLoads(np.asarray(force), np.asarray(torque))

    @staticmethod
    def compiled_torque() -> CompiledTorque:
        """:func:`gravity_gradient_kernel`, no parameters."""
        return CompiledTorque(KERNEL_GRAVITY_GRADIENT)

    def potential(self, c_bl: FloatArray, ctx: TorqueContext) -> float:
        """:math:`\\tfrac32\\Omega^2\\,\\hat c^T I\\hat c`, J."""
        c = c_bl[:, 2]
        return float(1.5 * ctx.orbit_rate_rad_s**2 * (c @ ctx.inertia_kg_m2 @ c))


@dataclass(frozen=True)
class PrescribedLoad:
    """A force and a torque on one body given as functions of time, in structure axes (a
    test load, a thruster on an appendage).

    ``force(t_s)`` is the ``(3,)`` force in N at the CG of body ``body`` (an id of
    :attr:`BodyPoses.ids`), ``torque(t_s)`` a pure ``(3,)`` torque on it in N·m; either may be
    ``None``. A body that is not present at the instant gets nothing.
    """

    name: str
    body: str
    force: Callable[[float], ArrayLike] | None = None
    torque_n_m: Callable[[float], ArrayLike] | None = None

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """The prescribed force and torque on ``body``, zero on the others."""
        b = _body_poses(ctx)
        nb = len(b.ids)
        force, torque = np.zeros((nb, 3)), np.zeros((nb, 3))
        if self.body in b.ids:
            i = b.ids.index(self.body)
            if self.force is not None:
                force[i] = np.asarray(self.force(t_s), dtype=float).reshape(3)
            if self.torque_n_m is not None:
                torque[i] = np.asarray(self.torque_n_m(t_s), dtype=float).reshape(3)
        return BodyLoads(force, torque)


@dataclass(frozen=True)
class PrescribedTorque:
    """A torque on the structure given as a function of time, in body axes (a test load, a
    thruster profile): ``function(t_s)`` returns the ``(3,)`` torque in N·m. It acts on the
    first body (the base body of the dynamic model; in the rigid and kinematic models every
    part moves with the structure, so a pure torque acts on the whole of it)."""

    name: str
    function: Callable[[float], ArrayLike]

    def torque(
        self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray, ctx: TorqueContext
    ) -> FloatArray:
        """``function(t_s)`` as a ``(3,)`` float array."""
        return np.asarray(self.function(t_s), dtype=float).reshape(3)

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """The torque on the first body, nothing else."""
        nb = len(_body_poses(ctx).ids)
        torque = np.zeros((nb, 3))
        torque[0] = self.torque(t_s, c_bl, omega_rad_s, ctx)
        return BodyLoads(np.zeros((nb, 3)), torque)
