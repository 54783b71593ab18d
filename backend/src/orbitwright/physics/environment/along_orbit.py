r"""The environment along a circular orbit, sampled once per run (docs/environment.md).

Everything environmental depends on time alone, because the orbit is prescribed (circular,
PHYSICS.md §1): the Sun's direction and the lit fraction of its disc, the geomagnetic field,
the air density and the velocity through the co-rotating air. :func:`sample` evaluates them at
given times (one vectorised call of each model), in LVLH axes; :class:`Table` holds them on an
even grid over a run and interpolates linearly between its rows, which is what the torque
models read at every evaluation of the equations of motion (only the turn into body axes and
the sums over the surfaces depend on the state).

The structure is on the ascending node at the epoch (argument of latitude 0 at t = 0), the
orbit at ``raan_rad`` and ``inclination_rad`` in the J2000 equator and equinox.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline

from orbitwright.physics.disturbances.solar_pressure import SOLAR_PRESSURE_N_M2
from orbitwright.physics.environment import atmosphere, eclipse, geomagnetic
from orbitwright.physics.environment.circular_orbit import (
    eci_to_lvlh_matrix,
    position_velocity_eci,
)
from orbitwright.physics.environment.earth_orientation import apply, datetime64_from_jd
from orbitwright.physics.environment.sun import sun_position_eci
from orbitwright.physics.orbit import CircularOrbit

FloatArray = NDArray[np.float64]

IGRF_2025_POLE_LONGITUDE_RAD = math.radians(-72.8)
"""East longitude of the IGRF-14 north geomagnetic pole at 2025.0 (the default dipole's)."""


@dataclass(frozen=True)
class OrbitGeometry(CircularOrbit):
    """A circular orbit placed in space: :class:`~orbitwright.physics.orbit.CircularOrbit`
    (altitude, inclination; its radius, rate and period) with the node and the argument of
    latitude at the epoch."""

    raan_rad: float = 0.0
    arg_latitude_rad: float = 0.0


@dataclass(frozen=True)
class Environment:
    """The environment models and their inputs (names as in the plan document)."""

    epoch_jd: float
    eclipse: str = "conical"
    magnetic_field: str = "tilted_dipole"
    dipole_tilt_rad: float = geomagnetic.PAPER_TILT_RAD
    dipole_pole_longitude_rad: float = IGRF_2025_POLE_LONGITUDE_RAD
    dipole_b0_t: float = geomagnetic.B0_T
    residual_dipole_a_m2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    atmosphere: str = "nrlmsis"
    f107_sfu: float = 150.0
    f107a_sfu: float = 150.0
    ap: float = 15.0
    msis_version: float = 2.1
    solar_pressure_n_m2: float = SOLAR_PRESSURE_N_M2


@dataclass(frozen=True)
class Samples:
    """The environment at ``n`` instants, LVLH axes, SI."""

    t_s: FloatArray
    sun_lvlh: FloatArray
    """``(n, 3)`` unit vector toward the Sun."""
    lit_fraction: FloatArray
    """``(n,)`` lit fraction of the solar disc (0 umbra, 1 sunlit)."""
    field_lvlh_t: FloatArray
    """``(n, 3)`` geomagnetic field, T."""
    density_kg_m3: FloatArray
    """``(n,)`` air density (0 without an atmosphere)."""
    wind_lvlh_m_s: FloatArray
    """``(n, 3)`` the structure's velocity relative to the co-rotating air, m/s."""


def sample(orbit: OrbitGeometry, env: Environment, t_s: ArrayLike, density_stride: int = 1
           ) -> Samples:
    """The environment at times ``t_s`` ``(n,)`` since the epoch (module docstring).

    ``density_stride`` > 1 evaluates NRLMSIS (about 50 µs a point) at every so many of the
    times (and the last) and the others by a cubic spline of log ρ through them: for even
    times a few degrees of orbit apart the density is then within a few parts in 10⁵ of
    NRLMSIS at every time (the model's own values are not smoother than that, its uncertainty
    is ~10 %; tests/backend/physics/test_along_orbit.py).

    Raises
    ------
    ValueError
        For an unknown model name (eclipse, field, atmosphere) or bad atmosphere indices.
    """
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    rate = orbit.rate_rad_s
    u = orbit.arg_latitude_rad + rate * t
    jd = env.epoch_jd + t / 86400.0
    c = eci_to_lvlh_matrix(orbit.inclination_rad, orbit.raan_rad, u)
    r_eci, v_eci = position_velocity_eci(orbit.radius_m, rate, orbit.inclination_rad,
                                         orbit.raan_rad, u)
    sun = sun_position_eci(jd)
    lit = eclipse.lit_fraction(env.eclipse, r_eci, sun)
    sun_lvlh = apply(c, sun / np.linalg.norm(sun, axis=-1, keepdims=True))
    b = geomagnetic.field_lvlh(env.magnetic_field, jd, r_eci, c, tilt_rad=env.dipole_tilt_rad,
                               pole_longitude_rad=env.dipole_pole_longitude_rad,
                               b0_t=env.dipole_b0_t)
    if env.atmosphere == "nrlmsis":
        rho = _density(t, jd, r_eci, env, density_stride)
    elif env.atmosphere == "none":
        rho = np.zeros(t.shape[0])
    else:
        raise ValueError(f"unknown atmosphere {env.atmosphere!r}: one of "
                         f"{', '.join(atmosphere.MODELS)}")
    wind = apply(c, atmosphere.corotating_relative_velocity(r_eci, v_eci))
    return Samples(t, sun_lvlh, np.asarray(lit, dtype=float), b, np.asarray(rho, dtype=float),
                   wind)


ROWS_PER_ORBIT = 720
"""Rows of a :class:`Table` per orbit (every 0.5° of orbit angle)."""

DENSITY_NODE_SPACING_RAD = math.radians(4.0)
"""Orbit angle between the instants where NRLMSIS is evaluated when it is splined between
them (:func:`sample`'s ``density_stride``; tested at this spacing to 1e-4 of NRLMSIS)."""


def density_stride(step_rad: float) -> int:
    """The ``density_stride`` for even instants ``step_rad`` of orbit angle apart: NRLMSIS
    at most :data:`DENSITY_NODE_SPACING_RAD` apart (1: at every instant)."""
    return max(1, math.floor(DENSITY_NODE_SPACING_RAD / step_rad * (1.0 + 1e-9)))


DENSITY_STRIDE = density_stride(2.0 * math.pi / ROWS_PER_ORBIT)
"""A :class:`Table` evaluates NRLMSIS at every 8th row (4° of orbit) and splines the rest."""
CHANNELS = 11
"""Values of a :class:`Table` row: sun (3), lit fraction, field (3), density, wind (3)."""
def _density(t: FloatArray, jd: FloatArray, r_eci: FloatArray, env: Environment,
             stride: int) -> FloatArray:
    """NRLMSIS at ``t``, or at every ``stride``-th time of each UT day (and its last) with a
    cubic spline of log ρ between (:func:`sample`).

    The spline never crosses 00:00 UT: NRLMSIS takes the day of the year as a whole number
    (pymsis passes the date's day), so its seasonal terms, and the density, jump there — by
    0.6 % at 1000 km on 2025-03-21 (tests/backend/physics/test_along_orbit.py); a spline
    through the jump would be off by that much on both sides of it.
    """
    n = t.shape[0]
    day = datetime64_from_jd(jd).astype("datetime64[D]").astype(np.int64)
    starts = np.concatenate([[0], np.flatnonzero(np.diff(day)) + 1])
    ends = np.concatenate([starts[1:], [n]])
    rho = np.empty(n)
    for lo, hi in zip(starts.tolist(), ends.tolist(), strict=True):
        pick = np.arange(lo, hi)
        if stride > 1 and hi - lo > 4 * stride:
            pick = np.unique(np.append(pick[::stride], hi - 1))
        at = atmosphere.density_kg_m3(jd[pick], r_eci[pick], env.f107_sfu, env.f107a_sfu,
                                      env.ap, env.msis_version)
        rho[lo:hi] = (np.exp(CubicSpline(t[pick], np.log(at))(t[lo:hi]))
                      if pick.shape[0] < hi - lo else at)
    return rho


LIT = 3
"""Column of the lit fraction."""
HEADER = 4
"""Leading entries of :meth:`Table.packed`: dt, first interval, intervals, t_end."""


class Table:
    r"""The environment on an even grid over ``[0, t_end_s]``, interpolated between its rows.

    :meth:`row` returns the 11 values [sun (3), lit, field (3), density, wind (3)] at any time
    of the run (held at the ends outside it). Every smooth channel is a cubic spline through
    the rows (scipy's ``CubicSpline``, not-a-knot: continuous to the second derivative, so an
    8th-order integrator is not forced into short steps at every row, as a polyline's kinks
    force it); the lit fraction, which jumps at a shadow boundary, is linear between rows (a
    spline would ring there): its kinks are :meth:`breakpoints`, where the engine starts a
    new integration segment. Each interval ``i`` holds the 4 coefficients of every channel,
    :math:`v = ((c_0 f + c_1) f + c_2) f + c_3` with :math:`f = t - i\,\Delta t`; the compiled
    kernels read the same numbers (:meth:`packed`) with the same arithmetic.
    """

    def __init__(self, orbit: OrbitGeometry, env: Environment, t_end_s: float,
                 rows_per_orbit: int = ROWS_PER_ORBIT) -> None:
        if not (math.isfinite(t_end_s) and t_end_s > 0.0):
            raise ValueError(f"t_end_s must be positive and finite, not {t_end_s!r}")
        n = max(4, math.ceil(t_end_s / orbit.period_s * rows_per_orbit) + 1)
        self.dt_s = t_end_s / (n - 1)
        self.t_end_s = t_end_s
        grid = np.arange(n) * self.dt_s
        self.samples = sample(orbit, env, grid, DENSITY_STRIDE)
        s = self.samples
        rows = np.column_stack([s.sun_lvlh, s.lit_fraction, s.field_lvlh_t,
                                s.density_kg_m3, s.wind_lvlh_m_s])
        coef = np.asarray(CubicSpline(grid, rows, axis=0).c)  # (4, n - 1, 11)
        coef[0:2, :, LIT] = 0.0
        coef[2, :, LIT] = np.diff(rows[:, LIT]) / self.dt_s
        coef[3, :, LIT] = rows[:-1, LIT]
        self._coef = np.ascontiguousarray(coef.transpose(1, 2, 0))  # (n - 1, 11, 4)
        self._flat_rows: list[list[float]] | None = None
        self._n = n - 1
        slope = coef[2, :, LIT]
        kinks = np.flatnonzero(np.abs(np.diff(slope)) > 1e-12 / self.dt_s) + 1
        self._kinks = grid[kinks]

    def _locate(self, t_s: float) -> tuple[int, float]:
        tc = min(max(t_s, 0.0), self.t_end_s)
        i = min(int(tc / self.dt_s), self._n - 1)
        return i, tc - i * self.dt_s

    @property
    def _flat(self) -> list[list[float]]:
        """The coefficients as Python floats for :meth:`row`, built on its first call: the
        compiled kernels never need them, and for a long run the conversion costs as much as
        the models (half the table's cost at 10 orbits)."""
        if self._flat_rows is None:
            self._flat_rows = self._coef.reshape(self._n, -1).tolist()
        return self._flat_rows

    def row(self, t_s: float) -> list[float]:
        """The 11 interpolated values [sun (3), lit, field (3), density, wind (3)] at ``t_s``."""
        i, f = self._locate(t_s)
        c = self._flat[i]
        return [((c[j] * f + c[j + 1]) * f + c[j + 2]) * f + c[j + 3]
                for j in range(0, 4 * CHANNELS, 4)]

    def rows(self, t_s: ArrayLike) -> FloatArray:
        """:meth:`row` at many times ``(m,)`` → ``(m, 11)``."""
        tc = np.clip(np.asarray(t_s, dtype=float), 0.0, self.t_end_s)
        i = np.minimum((tc / self.dt_s).astype(np.int64), self._n - 1)
        f = (tc - i * self.dt_s)[:, None]
        c = self._coef[i]
        return np.asarray(((c[..., 0] * f + c[..., 1]) * f + c[..., 2]) * f + c[..., 3])

    def breakpoints(self, t0_s: float, t1_s: float) -> FloatArray:
        """The rows strictly inside ``(t0_s, t1_s)`` where the lit fraction's slope changes
        (a shadow or penumbra boundary)."""
        k = self._kinks
        return np.asarray(k[(k > t0_s) & (k < t1_s)])

    def packed(self, t0_s: float, t1_s: float) -> FloatArray:
        """The intervals covering ``[t0_s, t1_s]`` for a compiled kernel: [dt, first interval,
        intervals, t_end] then each interval's 11 × 4 coefficients."""
        i0, _ = self._locate(t0_s)
        i1, _ = self._locate(t1_s)
        i1 = min(i1 + 1, self._n - 1)
        head = np.array([self.dt_s, float(i0), float(i1 - i0 + 1), self.t_end_s])
        return np.concatenate([head, self._coef[i0:i1 + 1].ravel()])


def packed_row(p: FloatArray, offset: int, t_s: float, channel: int) -> float:  # pragma: no cover
    """Channel ``channel`` of :meth:`Table.row` from :meth:`Table.packed` stored at
    ``p[offset:]``: the same arithmetic, in the subset of Python numba compiles."""
    dt, i0, n, t_end = p[offset], int(p[offset + 1]), int(p[offset + 2]), p[offset + 3]
    tc = min(max(t_s, 0.0), t_end)
    i = int(tc / dt)
    j = min(max(i - i0, 0), n - 1)
    f = tc - (j + i0) * dt
    k = offset + HEADER + (j * CHANNELS + channel) * 4
    return float(((p[k] * f + p[k + 1]) * f + p[k + 2]) * f + p[k + 3])
