r"""The surfaces of a structure as its construction goes on (solar pressure and drag).

Each part of a plan that has surfaces carries a :class:`PartSurface`: its kind (plate, box,
rod), material and sizes. Its surfaces at an instant come from the part's body as it is then
(:meth:`~orbitwright.physics.construction.ConstructionSequence.bodies_at`): a plate's centre
and normal (its third local axis), a box's six faces, a rod's current ends (an extending rod's
area grows with it). :class:`StructureSurfaces` gives every present part's surfaces in the
structure frame, merged (:func:`~.surfaces.merged`, exact), and caches them for as long as no
part moves (a step without motions, or past the end of its motions).

Self-shadowing between parts is out of scope: every surface sees the Sun and the flow.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from orbitwright.physics import mass_properties as mp
from orbitwright.physics.construction import ConstructionSequence
from orbitwright.physics.disturbances import surfaces as sf

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PartSurface:
    """What a part exposes: ``kind`` plate (``size_m`` [a, b], ``two_sided``), box (``size_m``
    [x, y, z], one-sided faces) or rod (``diameter_m``), with its material."""

    kind: Literal["plate", "box", "rod"]
    material: sf.Material
    size_m: tuple[float, ...] = ()
    two_sided: bool = True
    diameter_m: float = 0.0

    def at(self, body: mp.Body) -> sf.Surfaces:
        """The part's surfaces, structure frame, with its body as it is at the instant."""
        if self.kind == "rod":
            assert isinstance(body, mp.Rod)
            return sf.rod(body.start_m, body.end_m, self.diameter_m, self.material)
        assert isinstance(body, mp.OrientedBody)
        axes = np.asarray(body.axes, dtype=float)
        if self.kind == "plate":
            return sf.plate(body.cg_m, axes[:, 2], self.size_m[0] * self.size_m[1],
                            self.material, self.two_sided)
        return sf.box_faces(body.cg_m, self.size_m, self.material, axes)


class StructureSurfaces:
    """The present parts' surfaces at an instant of a construction sequence (module
    docstring). ``moving_steps`` are the indices of the steps with motions (move, extend,
    rotate): only there, and only before the step's motions end, are they rebuilt."""

    def __init__(self, sequence: ConstructionSequence, parts: Mapping[str, PartSurface],
                 moving_steps: Sequence[int] = ()) -> None:
        self.sequence = sequence
        self.parts = dict(parts)
        self.moving = frozenset(moving_steps)
        self._cache: dict[tuple[int, frozenset[str]], sf.Surfaces] = {}
        self._part_cache: dict[tuple[int, int], tuple[mp.Body, sf.Surfaces]] = {}
        self.fits: dict[tuple[int, float, float], object] = {}
        """What the surface torque models fit once per integration piece and share (their
        first moments where parts move: :func:`~.torque_models.moment_fit`), by step and
        step-local interval."""

    def _moving_now(self, step_index: int, tau_s: float) -> bool:
        if step_index < 0 or step_index not in self.moving:
            return False
        return tau_s < float(self.sequence.step_duration_s[step_index])

    def _part(self, cid: str, body: mp.Body) -> sf.Surfaces:
        key = (hash(cid), id(body))
        hit = self._part_cache.get(key)
        if hit is not None and hit[0] is body:
            return hit[1]
        out = self.parts[cid].at(body)
        if len(self._part_cache) > 4 * max(1, len(self.parts)):
            self._part_cache.clear()
        self._part_cache[key] = (body, out)
        return out

    def bodies(self, step_index: int, tau_s: float) -> dict[str, mp.Body]:
        """The parts present at the instant (those with and without surfaces)."""
        return self.sequence.bodies_at(step_index, tau_s)

    def of(self, ids: Sequence[str], bodies: Mapping[str, mp.Body]) -> sf.Surfaces:
        """The merged surfaces of the parts ``ids`` (those without surfaces add nothing)."""
        return sf.merged(sf.combined([self._part(c, bodies[c]) for c in ids
                                      if c in self.parts and c in bodies]))

    def at(self, step_index: int, tau_s: float, exclude: frozenset[str] = frozenset()
           ) -> sf.Surfaces:
        """Every present part's surfaces but those of ``exclude``, merged, structure frame."""
        def build() -> sf.Surfaces:
            bodies = self.bodies(step_index, tau_s)
            return self.of([c for c in bodies if c not in exclude], bodies)

        if self._moving_now(step_index, tau_s):
            return build()
        key = (step_index, exclude)
        hit = self._cache.get(key)
        if hit is None:
            hit = self._cache[key] = build()
        return hit
