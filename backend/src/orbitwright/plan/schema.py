"""The plan document: a structure at t = 0 and the ordered steps that build it.

These pydantic models are the single source of the plan's JSON Schema
(``shared/plan.schema.json``, written by ``make schema``). Degrees and kilometres appear here,
at the boundary; :mod:`orbitwright.plan.convert` turns a plan into SI/radian physics objects.

Validation happens on the way in: every error names the field (its location in the document)
and the reason. Checks that depend on the state of the structure at a step (unknown ids, a path
that does not start where the part is) are made while the sequence is prepared
(:class:`orbitwright.physics.construction.SequenceError`) and reported the same way.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from orbitwright.physics.mass_properties import inertia_defects

SCHEMA_VERSION = 1
"""Version of the plan document this code writes and reads."""

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]
AxisName = Literal["x", "y", "z", "-x", "-y", "-z"]
ComponentId = Annotated[
    str,
    Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.:\-]+$",
          description="Unique name of the component: letters, digits, '_', '.', ':', '-'."),
]

_AXES: dict[str, tuple[float, float, float]] = {
    "x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0),
    "-x": (-1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "-z": (0.0, 0.0, -1.0),
}


def axis_vector(axis: str | Vec3) -> tuple[float, float, float]:
    """Unit vector of an axis given by name (``"x"``, ``"-z"`` …) or as a vector."""
    if isinstance(axis, str):
        return _AXES[axis]
    v = np.asarray(axis, dtype=float)
    n = float(np.linalg.norm(v))
    return (float(v[0] / n), float(v[1] / n), float(v[2] / n))


def _nonzero(v: str | Vec3) -> str | Vec3:
    if not isinstance(v, str) and float(np.linalg.norm(v)) == 0.0:
        raise ValueError("must not be the zero vector")
    return v


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Orbit(_Strict):
    """A circular orbit."""

    altitude_km: Annotated[float, Field(gt=0.0, le=100_000.0, allow_inf_nan=False,
                                        description="Height above the equatorial radius, km.")]
    inclination_deg: Annotated[float, Field(ge=0.0, le=180.0, allow_inf_nan=False,
                                            description="Inclination, deg.")] = 0.0


class InitialAttitude(_Strict):
    """Attitude and rate of the structure relative to LVLH at t = 0."""

    angles_deg: Vec3 = Field(
        (0.0, 0.0, 0.0), description="[roll, pitch, yaw], 3-2-1 sequence relative to LVLH, deg."
    )
    rates_deg_s: Vec3 = Field(
        (0.0, 0.0, 0.0), description="Body rate relative to LVLH, body axes [x, y, z], deg/s."
    )


# -- components ------------------------------------------------------------------------------


class _ComponentBase(_Strict):
    id: ComponentId
    mass_kg: Positive = Field(description="Mass, kg (> 0).")
    label: str | None = Field(None, max_length=200, description="Free text for people.")


class PointComponent(_ComponentBase):
    """A point mass."""

    shape: Literal["point"] = "point"
    position_m: Vec3


class RodComponent(_ComponentBase):
    """A slender uniform rod from ``start_m`` to ``end_m``."""

    shape: Literal["rod"] = "rod"
    start_m: Vec3
    end_m: Vec3

    @field_validator("end_m")
    @classmethod
    def _length(cls, v: Vec3, info: ValidationInfo) -> Vec3:
        # a field validator, so that the error's location names end_m
        if info.data.get("start_m") == v:
            raise ValueError("a rod needs end_m different from start_m (zero length)")
        return v


class BoxComponent(_ComponentBase):
    """A solid uniform cuboid centred on ``position_m``."""

    shape: Literal["box"] = "box"
    position_m: Vec3
    size_m: tuple[Positive, Positive, Positive] = Field(description="Edges [x, y, z], m.")
    rotation_deg: Vec3 = Field(
        (0.0, 0.0, 0.0),
        description="Orientation of the box axes relative to the structure, [roll, pitch, yaw] "
        "3-2-1, deg.",
    )


class PlateComponent(_ComponentBase):
    """A thin uniform rectangle a×b centred on ``position_m``.

    Its local frame is the structure frame turned by the shortest rotation that takes +z onto
    ``normal``; ``a`` lies along the local x axis, ``b`` along local y; ``rotation_deg`` then
    turns the plate about its own axes (3-2-1).
    """

    shape: Literal["plate"] = "plate"
    position_m: Vec3
    size_m: tuple[Positive, Positive] = Field(description="Edges [a, b], m.")
    normal: AxisName | Vec3 = Field("z", description="Normal: an axis name or a vector.")
    rotation_deg: Vec3 = (0.0, 0.0, 0.0)

    _check_normal = field_validator("normal")(_nonzero)


class InertiaComponent(_ComponentBase):
    """A body given by its CG and its inertia tensor about that CG (structure axes)."""

    shape: Literal["inertia"] = "inertia"
    position_m: Vec3
    inertia_kg_m2: tuple[Vec3, Vec3, Vec3] = Field(description="3×3 tensor about the CG, kg·m².")

    @field_validator("inertia_kg_m2")
    @classmethod
    def _physical(cls, v: tuple[Vec3, Vec3, Vec3]) -> tuple[Vec3, Vec3, Vec3]:
        problems = inertia_defects(np.array(v, dtype=float))
        if problems:
            raise ValueError("; ".join(problems))
        return v


Component = Annotated[
    PointComponent | RodComponent | BoxComponent | PlateComponent | InertiaComponent,
    Field(discriminator="shape"),
]


# -- actions ---------------------------------------------------------------------------------


class AddAction(_Strict):
    """Attach a component at the start of the step."""

    kind: Literal["add"] = "add"
    component: Component


class RemoveAction(_Strict):
    """Detach a component at the start of the step."""

    kind: Literal["remove"] = "remove"
    component_id: ComponentId


class MoveAction(_Strict):
    """Carry a component along waypoints at constant speed (its ``position_m``, or a rod's
    ``start_m``, follows the path; the first waypoint is where it is)."""

    kind: Literal["move"] = "move"
    component_id: ComponentId
    path_m: list[Vec3] = Field(min_length=2, max_length=1000)
    speed_m_s: Positive

    @field_validator("path_m")
    @classmethod
    def _length(cls, v: list[Vec3]) -> list[Vec3]:
        if all(p == v[0] for p in v):
            raise ValueError("the path has zero length: every waypoint is the same point")
        return v


class ExtendAction(_Strict):
    """Deploy a rod along its axis from its fixed start to ``to_length_m``; its mass stays
    spread uniformly over its current length."""

    kind: Literal["extend"] = "extend"
    component_id: ComponentId
    to_length_m: Positive
    speed_m_s: Positive


class RotateAction(_Strict):
    """Turn a component rigidly about ``axis`` through ``pivot_m`` (right-hand rule)."""

    kind: Literal["rotate"] = "rotate"
    component_id: ComponentId
    axis: AxisName | Vec3
    pivot_m: Vec3
    angle_deg: Annotated[float, Field(allow_inf_nan=False, ge=-3600.0, le=3600.0)]
    rate_deg_s: Positive

    _check_axis = field_validator("axis")(_nonzero)

    @field_validator("angle_deg")
    @classmethod
    def _nonzero_angle(cls, v: float) -> float:
        if v == 0.0:
            raise ValueError("must not be zero")
        return v


class WaitAction(_Strict):
    """Let time pass."""

    kind: Literal["wait"] = "wait"
    duration_s: Positive


Action = Annotated[
    AddAction | RemoveAction | MoveAction | ExtendAction | RotateAction | WaitAction,
    Field(discriminator="kind"),
]


class Step(_Strict):
    """Actions that run at the same time; the step lasts as long as the longest."""

    name: str = Field(min_length=1, max_length=200)
    actions: list[Action] = Field(min_length=1, max_length=1000)


class Plan(_Strict):
    """A construction plan: the structure at t = 0 and the steps that build it."""

    schema_version: Literal[1] = 1
    name: str = Field(min_length=1, max_length=200)
    description: str = Field("", max_length=20_000,
                             description="What the plan is and the assumptions behind it.")
    orbit: Orbit
    initial_attitude: InitialAttitude = Field(default_factory=InitialAttitude)
    components: list[Component] = Field(min_length=1, max_length=5000,
                                        description="The structure at t = 0.")
    steps: list[Step] = Field(default_factory=list, max_length=10_000)

    @field_validator("components")
    @classmethod
    def _unique_ids(cls, v: list[Component]) -> list[Component]:
        seen: dict[str, int] = {}
        for i, c in enumerate(v):
            if c.id in seen:
                raise ValueError(f"component id '{c.id}' at index {i} repeats index {seen[c.id]}")
            seen[c.id] = i
        return v
