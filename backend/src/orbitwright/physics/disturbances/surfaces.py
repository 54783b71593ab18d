r"""Surfaces of a structure for the surface forces (solar pressure, drag).

A structure is a set of :math:`k` elements, each either a **flat** face (a plate, one face of a
box) or a **cylinder** (a rod). All geometry is in the structure frame.

- A flat face has a centroid, a unit normal (the outward normal of its front), an area and a
  flag ``two_sided``: a plate's back is lit (or struck by the flow) only when it is two-sided;
  a box face is one-sided.
- A rod of diameter :math:`d` and length :math:`L` is treated by its projected area: seen from
  a direction :math:`\hat{\mathbf d}` making the angle α with its axis it presents
  :math:`dL\sin\alpha`, which is what a flat strip of area :math:`dL` whose normal is the part
  of :math:`\hat{\mathbf d}` across the axis presents (:func:`facing`). The momentum of an
  absorbed photon or of a molecule is then exact; the reflected part is that of the strip
  (a cylinder scatters it around its axis).

Self-shadowing between parts is out of scope: every element sees the Sun and the flow.

Default materials (:data:`MATERIALS`): optical properties are the fractions of the incident
light reflected specularly (ρ_s) and diffusely (ρ_d), the rest absorbed; ``fill`` is the share
of the outline that is solid (a mesh lets the rest through); the drag coefficient is the
free-molecular flat-plate value 2.2 used across the field (Cook, *Planet. Space Sci.* 13, 1965;
the same for every material).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

DRAG_COEFFICIENT = 2.2
"""Default free-molecular drag coefficient of a flat surface (Cook 1965)."""


@dataclass(frozen=True)
class Material:
    """Optical and aerodynamic properties of a surface; ``source`` says where they come from."""

    specular: float
    diffuse: float
    fill: float = 1.0
    drag_coefficient: float = DRAG_COEFFICIENT
    source: str = ""

    def __post_init__(self) -> None:
        if not (0.0 <= self.specular and 0.0 <= self.diffuse
                and self.specular + self.diffuse <= 1.0):
            raise ValueError("reflectivities must be ≥ 0 with ρ_s + ρ_d ≤ 1")
        if not 0.0 < self.fill <= 1.0:
            raise ValueError("fill must lie in (0, 1]")
        if not self.drag_coefficient > 0.0:
            raise ValueError("the drag coefficient must be positive")


MATERIALS: dict[str, Material] = {
    "solar_cell": Material(
        0.20, 0.03,
        source="Fliegel, Gallini and Swift, J. Geophys. Res. 97(B1), 1992 (GPS solar panels: "
        "reflectivity 0.23, 85 % of it specular)"),
    "antenna_panel": Material(
        0.0, 0.70,
        source="assumption: a white-painted radiating face, solar absorptance ~0.3 (white "
        "paints 0.2-0.4, Gilmore, Spacecraft Thermal Control Handbook, 2002), reflection "
        "diffuse"),
    "antenna_mesh": Material(
        0.05, 0.25, fill=0.3,
        source="assumption: a knitted metal mesh, 30 % of its outline solid; the solid part "
        "reflects ~30 %, mostly diffusely. Replace with the supplier's data"),
    "truss": Material(
        0.15, 0.50,
        source="assumption: clear-anodised aluminium tube, solar absorptance ~0.35 (Gilmore "
        "2002: 0.25-0.45), reflection mostly diffuse"),
    "absorber": Material(0.0, 0.0, source="ideal black surface (for checks)"),
}
"""Default materials by name."""


@dataclass(frozen=True)
class Surfaces:
    """``k`` surface elements, structure frame (see the module docstring).

    ``normal`` is a flat face's unit front normal, or a cylinder's unit axis; ``area_m2`` is a
    face's solid area (outline × fill) or a cylinder's diameter × length × fill.
    """

    centroid_m: FloatArray
    normal: FloatArray
    area_m2: FloatArray
    specular: FloatArray
    diffuse: FloatArray
    drag_coefficient: FloatArray
    two_sided: BoolArray
    cylinder: BoolArray

    @property
    def count(self) -> int:
        return int(self.area_m2.shape[0])


def _unit(v: ArrayLike) -> FloatArray:
    a = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(a))
    if not n > 0.0:
        raise ValueError("a normal or axis must not be the zero vector")
    return a / n


def _one(centroid: ArrayLike, normal: ArrayLike, area: float, m: Material, two_sided: bool,
         cylinder: bool) -> Surfaces:
    if not area > 0.0:
        raise ValueError(f"a surface needs a positive area, not {area!r}")
    return Surfaces(np.asarray(centroid, dtype=float).reshape(1, 3), _unit(normal)[None],
                    np.array([area * m.fill]), np.array([m.specular]), np.array([m.diffuse]),
                    np.array([m.drag_coefficient]), np.array([two_sided]), np.array([cylinder]))


def plate(centroid_m: ArrayLike, normal: ArrayLike, area_m2: float, material: Material,
          two_sided: bool = True) -> Surfaces:
    """A flat plate (a solar array is two-sided by default: its back is lit when turned)."""
    return _one(centroid_m, normal, area_m2, material, two_sided, cylinder=False)


def rod(start_m: ArrayLike, end_m: ArrayLike, diameter_m: float, material: Material
        ) -> Surfaces:
    """A rod of the given diameter, by its projected area."""
    a, b = np.asarray(start_m, dtype=float), np.asarray(end_m, dtype=float)
    length = float(np.linalg.norm(b - a))
    if not diameter_m > 0.0:
        raise ValueError(f"a rod needs a positive diameter, not {diameter_m!r}")
    return _one(0.5 * (a + b), b - a, diameter_m * length, material, True, cylinder=True)


def box_faces(center_m: ArrayLike, size_m: ArrayLike, material: Material,
              axes: ArrayLike | None = None) -> Surfaces:
    """The six one-sided faces of a box with edges ``size_m`` along the columns of ``axes``."""
    ax = np.eye(3) if axes is None else np.asarray(axes, dtype=float)
    s = np.asarray(size_m, dtype=float)
    c = np.asarray(center_m, dtype=float)
    faces = []
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        for sign in (1.0, -1.0):
            faces.append(plate(c + sign * 0.5 * s[i] * ax[:, i], sign * ax[:, i],
                               float(s[j] * s[k]), material, two_sided=False))
    return concatenate(faces)


def concatenate(parts: Sequence[Surfaces]) -> Surfaces:
    """One :class:`Surfaces` of several."""
    if not parts:
        raise ValueError("no surfaces")
    return Surfaces(*(np.concatenate([getattr(p, f) for p in parts]) for f in (
        "centroid_m", "normal", "area_m2", "specular", "diffuse", "drag_coefficient",
        "two_sided", "cylinder")))


def facing(s: Surfaces, direction: ArrayLike) -> tuple[FloatArray, FloatArray]:
    r"""The face each element turns toward unit directions ``(n, 3)`` (structure axes).

    Returns the effective unit normals ``(n, k, 3)`` and :math:`\cos\theta =
    \hat{\mathbf n}\cdot\hat{\mathbf d}` ``(n, k)``, zero for a one-sided face turned away. A
    two-sided face turned away presents its back (normal −n̂); a cylinder presents the strip
    whose normal is the part of :math:`\hat{\mathbf d}` across its axis.
    """
    d = np.atleast_2d(np.asarray(direction, dtype=float))[:, None, :]  # (n, 1, 3)
    n = s.normal[None, :, :]  # (1, k, 3)
    cos = np.sum(n * d, axis=-1)  # (n, k)
    # flat faces
    sign = np.where(cos < 0.0, np.where(s.two_sided, -1.0, 0.0), 1.0)
    eff = sign[..., None] * n
    c_flat = sign * cos
    # cylinders: the across-axis part of d
    across = d - cos[..., None] * n
    size = np.linalg.norm(across, axis=-1)
    safe = np.where(size > 1e-15, size, 1.0)
    eff = np.where(s.cylinder[None, :, None], across / safe[..., None], eff)
    c = np.where(s.cylinder[None, :], size, c_flat)
    return np.asarray(eff), np.asarray(np.maximum(c, 0.0))


def moment_about(s: Surfaces, forces_n: ArrayLike, point_m: ArrayLike) -> FloatArray:
    r"""Torque ``(n, 3)`` about ``point_m`` of per-element forces ``(n, k, 3)`` applied at the
    centroids: :math:`\sum_k (\mathbf c_k - \mathbf p)\times\mathbf F_k`."""
    arm = s.centroid_m - np.asarray(point_m, dtype=float)
    return np.asarray(np.cross(arm[None], np.asarray(forces_n, dtype=float)).sum(axis=1))


def merged(s: Surfaces, decimals: int = 9) -> Surfaces:
    r"""The same surfaces with every group of elements that share a normal (to ``decimals``
    places), optical properties, drag coefficient, sidedness and kind made one element: its
    area the group's sum, its centroid the area-weighted mean.

    Exact for solar pressure and drag: each element's force is its area times a function of
    its normal and properties alone (:func:`facing`), so a group's forces sum to the merged
    element's, and :math:`\sum_k\mathbf c_k\times A_k\mathbf f = (\sum_k A_k\mathbf c_k)
    \times\mathbf f`. A truss of thousands of members in a few directions becomes a few
    elements (the torque models evaluate it at every step of the integrator).
    """
    if s.count == 0:
        return s
    key = np.column_stack([np.round(s.normal, decimals), s.specular, s.diffuse,
                           s.drag_coefficient, s.two_sided, s.cylinder])
    # a cylinder's axis and its reverse are the same cylinder
    flip = s.cylinder & ((key[:, 0] < 0) | ((key[:, 0] == 0) & ((key[:, 1] < 0) | (
        (key[:, 1] == 0) & (key[:, 2] < 0)))))
    key[flip, :3] *= -1.0
    key = key + 0.0  # no negative zeros
    _, first, group = np.unique(key, axis=0, return_index=True, return_inverse=True)
    group = np.asarray(group).reshape(-1)
    g = int(group.max()) + 1
    area = np.asarray(np.bincount(group, weights=s.area_m2, minlength=g), dtype=np.float64)
    centroid = np.stack([np.bincount(group, weights=s.area_m2 * s.centroid_m[:, j],
                                     minlength=g) for j in range(3)], -1) / area[:, None]
    normal = np.where(flip[first][:, None], -s.normal[first], s.normal[first])
    return Surfaces(centroid, normal, area, s.specular[first], s.diffuse[first],
                    s.drag_coefficient[first], s.two_sided[first], s.cylinder[first])


def transformed(s: Surfaces, rotation: ArrayLike, offset_m: ArrayLike) -> Surfaces:
    """The surfaces turned by ``rotation`` ``(3, 3)`` about the origin, then moved by
    ``offset_m``: centroids ``R c + o``, normals ``R n``."""
    r = np.asarray(rotation, dtype=float)
    return Surfaces(s.centroid_m @ r.T + np.asarray(offset_m, dtype=float), s.normal @ r.T,
                    s.area_m2, s.specular, s.diffuse, s.drag_coefficient, s.two_sided,
                    s.cylinder)


EMPTY = Surfaces(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, dtype=np.float64),
                 np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, dtype=bool),
                 np.zeros(0, dtype=bool))
"""No surface at all."""


def combined(parts: Sequence[Surfaces]) -> Surfaces:
    """:func:`concatenate` that accepts no part (:data:`EMPTY`)."""
    return concatenate(parts) if parts else EMPTY
