r"""The paper's Table 1 computed for a given structure: disturbance levels against GG.

For a structure at zero attitude (structure axes = LVLH) on one circular orbit, sampled at
``samples`` even instants from the epoch, this gives

- the gravity-gradient **restoring** torque at a deviation (default 1°) about roll and pitch,
  from :math:`\mathbf T = 3\Omega^2\hat{\mathbf c}\times(\mathbf I\hat{\mathbf c})` with the
  nadir :math:`\hat{\mathbf c}` turned by the deviation (paper eqs. (3)-(4), Table 1 row 1:
  :math:`3\Omega^2(I_x - I_z)\theta`); yaw has no direct GG restoring torque (0);
- for each disturbance — ``solar_pressure`` (PHYSICS.md §7, zero in shadow, scaled in the
  penumbra), ``magnetic_residual`` (M × B, eq. 28), ``aerodynamic`` (per surface, co-rotating
  air) — its torque history about the CG, the peak :math:`\max|T_i|` and the orbit average of
  each axis, and the first harmonic of its pitch torque at the orbit rate;
- the shadow fraction, the forced pitch amplitude of eq. (26) under the first harmonic of all
  disturbances together, its amplification and the resonance warning
  (:mod:`.forced_pitch`), whether a disturbance exceeds the GG restoring torque on roll or
  pitch (Table 2, last row: control required), and the dipole :math:`M_z` the paper's law
  (eq. 29) needs to make the pitch first harmonic where :math:`|B_x|` is largest (a lower
  bound: elsewhere on the orbit it needs more).

k_pitch here is :math:`(I_{xx} - I_{zz})/I_{yy}` of the given tensor (products of inertia
ignored in this estimate; PHYSICS.md §2 gives the principal-axis rule). Self-shadowing between
parts is out of scope. The orbit is circular (PHYSICS.md §1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orbitwright.physics.disturbances import aerodynamic, forced_pitch, magnetic, solar_pressure
from orbitwright.physics.disturbances import surfaces as surfaces_mod
from orbitwright.physics.disturbances.surfaces import Surfaces
from orbitwright.physics.environment import along_orbit
from orbitwright.physics.environment.along_orbit import (
    IGRF_2025_POLE_LONGITUDE_RAD,
    Environment,
    OrbitGeometry,
)

FloatArray = NDArray[np.float64]

__all__ = ["IGRF_2025_POLE_LONGITUDE_RAD", "DisturbanceTable", "Environment", "OrbitGeometry",
           "TorqueLevels", "disturbance_table", "disturbance_tables",
           "gravity_gradient_restoring_n_m", "orbit_samples", "ratio_to_gravity_gradient"]

@dataclass(frozen=True)
class TorqueLevels:
    """Levels of one disturbance over the orbit, structure axes [x, y, z], N·m."""

    peak_n_m: FloatArray
    mean_n_m: FloatArray
    pitch_first_harmonic_n_m: float


@dataclass(frozen=True)
class DisturbanceTable:
    """Table 1 for one structure (see the module docstring)."""

    t_s: FloatArray
    deviation_rad: float
    gravity_gradient_n_m: FloatArray
    torques_n_m: dict[str, FloatArray]
    levels: dict[str, TorqueLevels]
    lit_fraction: FloatArray
    eclipse_fraction: float
    field_t: FloatArray
    density_kg_m3: FloatArray
    k_pitch: float
    pitch_first_harmonic_n_m: float
    forced_pitch_amplitude_rad: float
    amplification: float
    resonance_warning: bool
    exceeds_gravity_gradient: dict[str, bool] = field(default_factory=dict)
    paper_law_dipole_a_m2: float = 0.0
    ratio_to_gravity_gradient: dict[str, float] = field(default_factory=dict)
    """Per disturbance: its largest peak about roll or pitch over the GG restoring torque
    about the same axis (:func:`ratio_to_gravity_gradient`); above 1 it exceeds it."""


def ratio_to_gravity_gradient(peak_n_m: ArrayLike, gravity_gradient_n_m: ArrayLike) -> float:
    """How far a disturbance's peak goes past the GG restoring torque: max over roll and pitch
    of |peak| / |GG| (Table 2, last row; yaw has no GG restoring torque at zero attitude, so it
    is not compared)."""
    peak = np.abs(np.asarray(peak_n_m, float))[:2]
    gg = np.abs(np.asarray(gravity_gradient_n_m, float))[:2]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(peak > 0.0, peak / gg, 0.0)
    return float(np.max(r))


def gravity_gradient_restoring_n_m(inertia_kg_m2: ArrayLike, rate_rad_s: float,
                                   deviation_rad: float) -> FloatArray:
    r"""Restoring GG torque ``[roll, pitch, 0]`` at a deviation about roll, then pitch.

    The nadir in body axes after a rotation φ about x is :math:`[0, \sin\varphi, \cos\varphi]`,
    after θ about y :math:`[-\sin\theta, 0, \cos\theta]`; the restoring torque is minus the
    component of :math:`3\Omega^2\hat{\mathbf c}\times\mathbf I\hat{\mathbf c}` about that axis
    (positive when stable): :math:`\tfrac32\Omega^2(I_y - I_z)\sin2\varphi` and
    :math:`\tfrac32\Omega^2(I_x - I_z)\sin2\theta` for a diagonal tensor (eqs. 3-4).
    """
    i = np.asarray(inertia_kg_m2, dtype=float)
    s, c = math.sin(deviation_rad), math.cos(deviation_rad)
    k = 3.0 * rate_rad_s**2
    roll_c = np.array([0.0, s, c])
    pitch_c = np.array([-s, 0.0, c])
    roll = -k * np.cross(roll_c, i @ roll_c)[0]
    pitch = -k * np.cross(pitch_c, i @ pitch_c)[1]
    return np.array([roll, pitch, 0.0])


def orbit_samples(orbit: OrbitGeometry, env: Environment, samples: int = 180
                  ) -> along_orbit.Samples:
    """The environment at the instants :func:`disturbance_table` samples (one orbit from the
    epoch, ``samples`` even instants); NRLMSIS at most 4° of orbit apart and splined between
    (:func:`~orbitwright.physics.environment.along_orbit.density_stride`: every second
    instant of the default 180)."""
    t = np.arange(samples, dtype=np.float64) * np.float64(orbit.period_s / samples)
    return along_orbit.sample(orbit, env, t,
                              along_orbit.density_stride(2.0 * math.pi / samples))


def disturbance_table(inertia_kg_m2: ArrayLike, cg_m: ArrayLike, surfaces: Surfaces,
                      orbit: OrbitGeometry, env: Environment, samples: int = 180,
                      deviation_rad: float = math.radians(1.0),
                      along: along_orbit.Samples | None = None) -> DisturbanceTable:
    """Table 1 for a structure: inertia about its CG ``(3, 3)``, CG ``(3,)`` and surfaces in
    the structure frame (see the module docstring).

    ``along`` is the environment at those instants when it is already known
    (:func:`orbit_samples`; one evaluation serves every configuration of a plan).

    Raises
    ------
    ValueError
        For fewer than 8 samples, a deviation outside (0, 90°), a non-physical inertia
        diagonal, or an unknown model name.
    """
    return disturbance_tables([(inertia_kg_m2, cg_m, surfaces)], orbit, env, samples,
                              deviation_rad, along)[0]


def _check_inertia(inertia: FloatArray) -> None:
    if not np.all(np.diag(inertia) > 0.0):
        raise ValueError("the inertia's diagonal must be positive")


def _surface_torques(parts: Sequence[Surfaces], cg_m: FloatArray, forces: FloatArray
                     ) -> FloatArray:
    r"""Torque ``(n, c, 3)`` of each of ``c`` structures about its CG ``(c, 3)`` from the
    forces ``(n, K, 3)`` on the elements of all of them, concatenated in order:
    :math:`\sum_{k\in j}(\mathbf c_k - \mathbf g_j)\times\mathbf F_k`."""
    counts = [p.count for p in parts]
    owner = np.repeat(np.arange(len(parts)), counts)
    centroids = np.concatenate([p.centroid_m for p in parts])
    arm = centroids - cg_m[owner]  # (K, 3)
    moment = np.cross(arm[None], forces)  # (n, K, 3)
    one_hot = np.zeros((owner.shape[0], len(parts)))
    one_hot[np.arange(owner.shape[0]), owner] = 1.0
    return np.asarray(np.einsum("nkx,kc->ncx", moment, one_hot))


def disturbance_tables(structures: Sequence[tuple[ArrayLike, ArrayLike, Surfaces]],
                       orbit: OrbitGeometry, env: Environment, samples: int = 180,
                       deviation_rad: float = math.radians(1.0),
                       along: along_orbit.Samples | None = None) -> list[DisturbanceTable]:
    """:func:`disturbance_table` of several structures ``(inertia, cg, surfaces)`` on the
    same orbit and environment at once: the forces on the elements of all of them in one
    evaluation over the instants, then each structure's moment about its own CG (the same
    numbers, vectorised over structures, instants and surfaces).

    Raises
    ------
    ValueError
        As :func:`disturbance_table`.
    """
    if samples < 8:
        raise ValueError(f"samples must be at least 8, not {samples}")
    if not 0.0 < deviation_rad < math.pi / 2:
        raise ValueError("the deviation must lie in (0, 90°)")
    if not structures:
        return []
    inertias = [np.asarray(i, dtype=float) for i, _, _ in structures]
    for i in inertias:
        _check_inertia(i)
    cgs = np.array([np.asarray(c, dtype=float) for _, c, _ in structures]).reshape(-1, 3)
    parts = [sf for _, _, sf in structures]
    rate = orbit.rate_rad_s
    env_t = along if along is not None else orbit_samples(orbit, env, samples)
    t = env_t.t_s
    lit, b, rho = env_t.lit_fraction, env_t.field_lvlh_t, env_t.density_kg_m3
    every = surfaces_mod.combined(parts)
    nc = len(parts)
    residual = magnetic.torque(np.asarray(env.residual_dipole_a_m2), b)
    per: dict[str, FloatArray] = {
        "solar_pressure": _surface_torques(parts, cgs, solar_pressure.forces(
            every, env_t.sun_lvlh, lit, env.solar_pressure_n_m2)),
        "magnetic_residual": np.broadcast_to(residual[:, None, :], (t.shape[0], nc, 3))}
    if env.atmosphere != "none":
        per["aerodynamic"] = _surface_torques(parts, cgs, aerodynamic.forces(
            every, env_t.wind_lvlh_m_s, rho))
    names = list(per)
    stacked = np.stack([per[n] for n in names])  # (names, n, c, 3)
    peaks = np.max(np.abs(stacked), axis=1)  # (names, c, 3)
    means = np.mean(stacked, axis=1)
    pitch = stacked[..., 1]  # (names, n, c)
    columns = np.concatenate([pitch.transpose(1, 0, 2).reshape(t.shape[0], -1),
                              pitch.sum(axis=0)], axis=1)
    harmonics = forced_pitch.first_harmonics(t, columns, rate)
    eclipse_fraction = float(1.0 - np.mean(lit))
    bx_max = float(np.max(np.abs(b[:, 0])))
    out = []
    for j in range(nc):
        inertia = inertias[j]
        gg = gravity_gradient_restoring_n_m(inertia, rate, deviation_rad)
        levels = {n: TorqueLevels(peaks[m, j].copy(), means[m, j].copy(),
                                  float(harmonics[m * nc + j]))
                  for m, n in enumerate(names)}
        t1 = float(harmonics[len(names) * nc + j])
        iy = float(inertia[1, 1])
        k_pitch = float((inertia[0, 0] - inertia[2, 2]) / iy)
        ratio = {n: ratio_to_gravity_gradient(lv.peak_n_m, gg) for n, lv in levels.items()}
        out.append(DisturbanceTable(
            t_s=t, deviation_rad=deviation_rad, gravity_gradient_n_m=gg,
            torques_n_m={n: np.ascontiguousarray(per[n][:, j]) for n in names},
            levels=levels, lit_fraction=lit, eclipse_fraction=eclipse_fraction,
            field_t=b, density_kg_m3=rho, k_pitch=k_pitch, pitch_first_harmonic_n_m=t1,
            forced_pitch_amplitude_rad=abs(forced_pitch.steady_amplitude_rad(t1, iy, k_pitch,
                                                                             rate)),
            amplification=forced_pitch.amplification(k_pitch),
            resonance_warning=forced_pitch.resonance_warning(k_pitch),
            exceeds_gravity_gradient={n: r > 1.0 for n, r in ratio.items()},
            paper_law_dipole_a_m2=t1 / bx_max if bx_max > 0.0 else math.inf,
            ratio_to_gravity_gradient=ratio,
        ))
    return out
