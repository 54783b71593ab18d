r"""External torque models for the attitude simulation (paper eqs. (1), (3)-(4); PHYSICS.md §§1, 6).

A torque model is any object with a ``name`` and a method

.. code-block:: python

    torque(t_s, c_bl, omega_rad_s, ctx) -> ndarray (3,)

returning the torque about the **instantaneous system centre of gravity**, in structure (body)
axes, N·m. The simulation engine (:mod:`orbitwright.physics.dynamics`) sums the models it is
given and knows nothing else about them, so solar pressure, magnetic and drag models slot in
without touching the integrator. A *force* model (solar pressure on a surface, drag) enters the
attitude equations through its moment about the system CG, :math:`\mathbf{r}_{cp}\times\mathbf{F}`
with :math:`\mathbf{r}_{cp}` measured from the system CG (``ctx.cg_m`` gives the CG in the
structure frame); the orbit itself is prescribed circular (PHYSICS.md §1), so the net force is
not integrated.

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
    Inertial angular velocity of the structure frame in body axes, rad/s.
``ctx``
    :class:`TorqueContext`: orbit rate and angle, the composite inertia about the system CG,
    mass, the system CG in the structure frame and where in the plan the instant lies.

A model whose torque derives from a potential :math:`V(C_{BL})` that is fixed in LVLH also
implements ``potential(c_bl, ctx) -> float`` (:class:`ConservativeTorqueModel`); the engine
then reports the Jacobi integral (PHYSICS.md §6).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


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


class TorqueModel(Protocol):
    """An external torque about the system CG in body axes (see the module docstring)."""

    @property
    def name(self) -> str:
        """Unique key of the model in the simulation output."""
        ...

    def torque(
        self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray, ctx: TorqueContext
    ) -> FloatArray:
        """Torque ``(3,)`` about the system CG, body axes, N·m."""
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
    (paper §III.C).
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

    def potential(self, c_bl: FloatArray, ctx: TorqueContext) -> float:
        """:math:`\\tfrac32\\Omega^2\\,\\hat c^T I\\hat c`, J."""
        c = c_bl[:, 2]
        return float(1.5 * ctx.orbit_rate_rad_s**2 * (c @ ctx.inertia_kg_m2 @ c))


@dataclass(frozen=True)
class PrescribedTorque:
    """A torque given as a function of time, in body axes (a test load, a thruster profile).

    ``function(t_s)`` returns the ``(3,)`` torque about the system CG in N·m.
    """

    name: str
    function: Callable[[float], ArrayLike]

    def torque(
        self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray, ctx: TorqueContext
    ) -> FloatArray:
        """``function(t_s)`` as a ``(3,)`` float array."""
        return np.asarray(self.function(t_s), dtype=float).reshape(3)
