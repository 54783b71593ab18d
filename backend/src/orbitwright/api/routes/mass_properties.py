"""Composite mass properties of a set of components."""

from __future__ import annotations

import numpy as np
from fastapi import APIRouter

from orbitwright.api.errors import PlanError
from orbitwright.api.schemas import MassPropertiesRequest, MassPropertiesResponse
from orbitwright.physics.mass_properties import (
    composite,
    principal_axes,
    principal_axis_offset_rad,
)
from orbitwright.plan import convert

router = APIRouter(prefix="/api/v1", tags=["mass properties"])


def _v(x: np.ndarray) -> list[float]:
    return [float(x[0]) + 0.0, float(x[1]) + 0.0, float(x[2]) + 0.0]


@router.post("/mass-properties", response_model=MassPropertiesResponse)
def mass_properties(req: MassPropertiesRequest) -> MassPropertiesResponse:
    """Total mass, CG, inertia about the CG and principal axes of the components."""
    seen: dict[str, int] = {}
    for i, c in enumerate(req.components):
        if c.id in seen:
            raise PlanError(("body", "components", i, "id"),
                            f"component id '{c.id}' repeats index {seen[c.id]}")
        seen[c.id] = i
    mp = composite(convert.body(c) for c in req.components)
    moments, axes = principal_axes(mp.inertia_kg_m2)
    rows = axes.T
    j = mp.inertia_kg_m2
    return MassPropertiesResponse(
        mass_kg=mp.mass_kg,
        cg_m=_v(mp.cg_m),
        inertia_kg_m2=[_v(j[0]), _v(j[1]), _v(j[2])],
        principal_moments_kg_m2=_v(moments),
        principal_axes=[_v(rows[0]), _v(rows[1]), _v(rows[2])],
        principal_axis_offset_deg=_v(np.degrees(principal_axis_offset_rad(axes))),
    )
