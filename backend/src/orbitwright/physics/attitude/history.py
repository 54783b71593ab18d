"""The one result type every attitude model returns, and how its columns are built.

A model's segment reports its samples as a dictionary of columns (:func:`segment_columns`, plus
the joint columns of the dynamic model); the driver concatenates them into a :class:`History`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Final

import numpy as np
from numpy.typing import NDArray

from orbitwright.physics.attitude.kinematics import lvlh_to_inertial_dcm
from orbitwright.physics.mass_properties import principal_axes, principal_axis_offset_rad
from orbitwright.physics.rotations import euler321_from_dcm

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

MAX_SAMPLES: Final = 5_000_000
"""Largest number of output samples one simulation may produce."""

JOINT_COLUMNS: Final = (("translation", 1), ("translation_deflection", 1), ("rotation", 3),
                        ("deflection", 3))
"""The per-part joint columns of the dynamic model and their widths."""


@dataclass(frozen=True)
class History:
    r"""Column arrays of one simulation, ``n`` samples (SI units, radians; body = structure
    axes, the base body's in the dynamic model).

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
        :math:`\arccos\min_i C_{ii}`; it passes 90° when the structure tumbles.
    mass_kg
        ``(n,)`` composite mass (NaN for a rigid body given by its inertia alone).
    inertia_kg_m2
        ``(n, 3, 3)`` composite inertia about the system CG (as the joints are deflected, in
        the dynamic model).
    principal_axis_offset_rad
        ``(n, 3)`` attitude at which the principal axes line up with LVLH (the libration
        centre, paper §III.C; :func:`orbitwright.physics.mass_properties.
        principal_axis_offset_rad`).
    relative_momentum_kg_m2_s
        ``(n, 3)`` **h** of the parts' motion relative to the base about the system CG
        (PHYSICS.md §5; :math:`\mathbf H - \mathbf I\boldsymbol\omega_0` in the dynamic model).
    torques_n_m
        Each torque model's ``(n, 3)`` torque about the system CG, by model name.
    total_momentum_body_kg_m2_s
        ``(n, 3)`` **H** = **I**ω + **h**, body axes.
    total_momentum_inertial_kg_m2_s
        ``(n, 3)`` **H** in the inertial frame (LVLH at t = 0).
    total_momentum_magnitude_kg_m2_s
        ``(n,)`` :math:`|\mathbf H|`.
    jacobi_kg_m2_s2
        ``(n,)`` Jacobi integral (PHYSICS.md §6); NaN where it is not defined.
    base_offset_m, base_velocity_m_s
        ``(n, 3)`` position and velocity of the base body's frame origin relative to the system
        CG (paper eqs. (18), (20)), body axes.
    segments_s
        ``(m, 2)`` start and end of every integration segment.
    joint_ids
        Dynamic model: the parts on joints, in order of first appearance (empty otherwise).
        Per part (NaN while it is absent): ``joint_translation_m`` the slide :math:`s`,
        ``joint_translation_deflection_m`` :math:`s - s_r`, ``joint_rotation_rad`` ``(n, 3)``
        the hinge angles :math:`\beta_x, \beta_y, \beta_z`, ``joint_deflection_rad`` their
        deflections from the setpoints.
    model, kernel
        ``"rigid"``, ``"kinematic"`` or ``"dynamic"``; what evaluated the dynamic model's
        equations of motion (``None`` for the others).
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
    model: str
    method: str
    rtol: float
    atol: float
    rhs_evaluations: int
    joint_ids: tuple[str, ...] = ()
    joint_translation_m: dict[str, FloatArray] = field(default_factory=dict)
    joint_translation_deflection_m: dict[str, FloatArray] = field(default_factory=dict)
    joint_rotation_rad: dict[str, FloatArray] = field(default_factory=dict)
    joint_deflection_rad: dict[str, FloatArray] = field(default_factory=dict)
    fastest_joint_frequency_rad_s: float = 0.0
    kernel: str | None = None


def sample_times(t_end: float, sample_s: float, max_samples: int = MAX_SAMPLES) -> FloatArray:
    """Every multiple of ``sample_s`` up to ``t_end`` and ``t_end`` itself (a multiple within
    1e-12 relative of ``t_end`` is ``t_end``)."""
    n = math.floor(t_end / sample_s * (1.0 + 1e-12))
    if n + 2 > max_samples:
        raise ValueError(
            f"t_end_s / sample_s gives {n + 1} samples, more than the {max_samples} allowed"
        )
    t = np.arange(n + 1, dtype=float) * sample_s
    if t[-1] >= t_end * (1.0 - 1e-12):
        t[-1] = t_end
        return t
    return np.append(t, t_end)


def segment_columns(t: FloatArray, step_index: int, omega: float, q: FloatArray, c: FloatArray,
                    rates_rel: FloatArray, rates_inertial: FloatArray, mass: FloatArray,
                    inertia: FloatArray, h_rel: FloatArray, h_body: FloatArray,
                    jacobi: FloatArray, cg: FloatArray, cg_velocity: FloatArray,
                    torques: Mapping[str, FloatArray], constant_inertia: bool = False
                    ) -> dict[str, FloatArray]:
    """The sampled columns of one segment as every model outputs them (``m`` samples, SI):
    the attitude ``q``, ``c`` (:math:`C_{BL}`) and rates as given, the total angular momentum
    ``h_body`` also in inertial axes, the principal-axis offset of ``inertia``, the largest
    angle between a body axis and its LVLH axis, and the base's offset ``-cg`` from the system
    CG (paper eq. (18)); ``constant_inertia``: the same tensor at every sample (its principal
    axes found once)."""
    h_inertial = np.einsum("nji,nj->ni", lvlh_to_inertial_dcm(t, omega),
                           np.einsum("nji,nj->ni", c, h_body))
    if constant_inertia and t.shape[0] > 1:
        _, one = principal_axes(inertia[:1])
        axes = np.broadcast_to(one, inertia.shape)
    else:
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


def joint_columns(ids: Sequence[str], eta: FloatArray, ref: FloatArray
                  ) -> dict[str, FloatArray]:
    """The joint columns of the parts ``ids`` (bodies 1 … of the assembly) of one segment:
    ``eta, ref (m, nb, 4)`` the joint coordinates and their setpoints at the samples."""
    out: dict[str, FloatArray] = {}
    for i, key in enumerate(ids, start=1):
        e = eta[:, i]
        defl = e - ref[:, i]
        out[f"joint:translation:{key}"] = e[:, :1]
        out[f"joint:translation_deflection:{key}"] = defl[:, :1]
        out[f"joint:rotation:{key}"] = e[:, 1:]
        out[f"joint:deflection:{key}"] = defl[:, 1:]
    return out


def concatenate(parts: Sequence[Mapping[str, FloatArray]], torque_names: Sequence[str],
                joint_ids: Sequence[str]) -> dict[str, object]:
    """The fields of :class:`History` with sampled columns from the segments' ``parts`` (a
    joint column is NaN where its part is absent)."""
    common = [k for k in parts[0] if not k.startswith("joint:")]
    cat = {key: np.concatenate([p[key] for p in parts]) for key in common}
    out: dict[str, object] = {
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
        "torques_n_m": {name: cat["torque:" + name] for name in torque_names},
        "total_momentum_body_kg_m2_s": cat["total_momentum_body_kg_m2_s"],
        "total_momentum_inertial_kg_m2_s": cat["total_momentum_inertial_kg_m2_s"],
        "total_momentum_magnitude_kg_m2_s": cat["total_momentum_magnitude_kg_m2_s"],
        "jacobi_kg_m2_s2": cat["jacobi_kg_m2_s2"],
        "base_offset_m": cat["base_offset_m"],
        "base_velocity_m_s": cat["base_velocity_m_s"],
    }
    n = cat["t_s"].shape[0]
    for what, width in JOINT_COLUMNS:
        cols: dict[str, FloatArray] = {}
        for key in joint_ids:
            blocks = [p.get(f"joint:{what}:{key}", np.full((p["t_s"].shape[0], width), np.nan))
                      for p in parts]
            col = np.concatenate(blocks) if blocks else np.full((n, width), np.nan)
            cols[key] = col[:, 0] if width == 1 else col
        out[f"joint_{what}_m" if what.startswith("translation") else f"joint_{what}_rad"] = cols
    return out
