r"""The environment's torque models on the engine's seam (:mod:`orbitwright.physics.torques`).

Each model reads the environment of the run from an :class:`~orbitwright.physics.environment.
along_orbit.Table` (LVLH axes, interpolated in time), turns it into body axes with
:math:`C_{BL}`, and applies it to the structure as it is at the instant:

- :class:`SolarPressure` — PHYSICS.md §7 (paper eq. (24)) on every surface, scaled by the lit
  fraction of the solar disc (zero in the umbra, partial in the conical model's penumbra), its
  moment about the instantaneous system CG;
- :class:`Aerodynamic` — free-molecular drag on every surface in the flow through the
  co-rotating atmosphere (:mod:`~.aerodynamic`);
- :class:`MagneticResidual` — :math:`\mathbf M\times\mathbf B` of the structure's residual dipole
  (paper eq. (28));
- :class:`MagneticControl` — a magnetic torquer commanded by a control law
  (:mod:`orbitwright.physics.control.geomagnetic`: the paper's pitch law, eqs. (28)-(29), or the
  three-axis cross-product PD law), :math:`\mathbf M\times\mathbf B` of the commanded dipole.

In the rigid and kinematic models they are composite models (their torque about the system CG,
:meth:`torque`); in the dynamic model :meth:`loads` gives every body its force and torque: the
base body its parts' surfaces, a part on a joint its surfaces at rest carried with its pose
(an extending rod keeps its rest area there). None of them derives from a potential, so with
any of them on the Jacobi integral is not reported (NaN).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orbitwright.physics import mass_properties as mp
from orbitwright.physics.control import geomagnetic as control_laws
from orbitwright.physics.disturbances import aerodynamic, solar_pressure
from orbitwright.physics.disturbances import surfaces as sf
from orbitwright.physics.disturbances.structure import StructureSurfaces
from orbitwright.physics.environment.along_orbit import Table
from orbitwright.physics.torques import (
    KERNEL_AERODYNAMIC,
    KERNEL_MAGNETIC_CONTROL,
    KERNEL_MAGNETIC_RESIDUAL,
    KERNEL_SOLAR_PRESSURE,
    BodyLoads,
    CompiledTorque,
    SegmentSpan,
    TorqueContext,
    TorqueModel,
)

FloatArray = NDArray[np.float64]

SURFACE_HEAD = 6
"""Leading parameters of a surface kernel: the pressure (solar pressure), the element count,
the Chebyshev terms ``n``, the step's start and the step-local fit interval [a, b]."""
SURFACE_FIXED = 8
r"""Floats per element before its moment's coefficients: unit normal or axis (3), ρ_s, ρ_d,
C_D, two-sided (1/0), cylinder (1/0); then ``n`` × 3 Chebyshev coefficients of its first
moment about the system CG, :math:`A_k(\mathbf c_k - \mathbf g)` (constant: ``n`` = 1)."""
_FIT_SIZES = (8, 16, 32)
_FIT_TOL = 1e-13
CONTROL_HEAD = 6
"""Leading parameters of the control kernel: law (0 the paper's pitch law, 1 cross
product), k_p, k_d, the dipole limit, the window flag (1 inside), unused."""
_LAW_CODES = {"paper_pitch": 0.0, "cross_product": 1.0}


def surface_params(head: float, s: sf.Surfaces, moments: FloatArray, fit: tuple[float, float,
                   float], table: FloatArray, rows: FloatArray | None = None) -> FloatArray:
    """A surface kernel's parameters: the elements ``s`` (their normals and properties) with
    the Chebyshev coefficients ``moments (n, k, 3)`` of their first moments about the system
    CG on the step-local interval ``fit`` = (step start, a, b), then the packed table;
    ``rows``: :func:`surface_rows` of ``s`` and ``moments`` where already built."""
    return np.concatenate([[head, float(s.count), float(moments.shape[0]), *fit],
                           surface_rows(s, moments) if rows is None else rows, table])


def surface_rows(s: sf.Surfaces, moments: FloatArray) -> FloatArray:
    """The elements' part of :func:`surface_params`, flat: per element its normal and
    properties (:data:`SURFACE_FIXED`), then its moment's coefficients."""
    n, k = moments.shape[0], s.count
    return np.column_stack([s.normal, s.specular, s.diffuse, s.drag_coefficient,
                            s.two_sided.astype(float), s.cylinder.astype(float),
                            moments.transpose(1, 0, 2).reshape(k, 3 * n)]).ravel()


def _same_elements(a: sf.Surfaces, b: sf.Surfaces) -> bool:
    return (a.count == b.count and np.allclose(a.normal, b.normal, rtol=0.0, atol=1e-12)
            and np.array_equal(a.specular, b.specular) and np.array_equal(a.diffuse, b.diffuse)
            and np.array_equal(a.drag_coefficient, b.drag_coefficient)
            and np.array_equal(a.two_sided, b.two_sided)
            and np.array_equal(a.cylinder, b.cylinder))


def moment_fit(structure: StructureSurfaces, span: SegmentSpan
               ) -> tuple[sf.Surfaces, FloatArray, tuple[float, float]] | None:
    r"""The merged elements of a segment where parts move, with Chebyshev interpolants of each
    element's first moment about the system CG, :math:`A_k(\tau)(\mathbf c_k(\tau) -
    \mathbf g(\tau))`, on its step-local interval: exact for the surface torques
    (:math:`\sum_k (\mathbf c_k - \mathbf g)\times A_k\mathbf f_k`, ``f`` the force per unit
    area, a function of the normal alone). ``None`` where the elements change (a rotation
    turns normals) or the fit does not reach 1e-13 of its scale: the Python path."""
    k, start = span.step_index, span.step_start_s
    a, b = span.t0_s - start, span.t1_s - start
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    for n in _FIT_SIZES:
        j = np.arange(n) + 0.5
        tau = mid + half * np.cos(np.pi * j / n)
        parts = [structure.at(k, float(t)) for t in tau]
        first = parts[0]
        if not all(_same_elements(first, p) for p in parts[1:]):
            return None
        if first.count == 0:  # nothing with a surface yet: no torque
            return first, np.zeros((1, 0, 3)), (a, b)
        cg = structure.sequence.evaluate(k, tau).cg_m
        f = np.stack([p.area_m2[:, None] * (p.centroid_m - g) for p, g in zip(parts, cg,
                                                                              strict=True)])
        basis = np.cos(np.pi * np.outer(np.arange(n), j) / n)
        coef = (2.0 / n) * np.einsum("mj,jkx->mkx", basis, f)
        coef[0] *= 0.5
        scale = max(float(np.max(np.abs(f))), 1e-300)
        if float(np.max(np.abs(coef[-4:]))) <= _FIT_TOL * scale:
            significant = np.flatnonzero(np.max(np.abs(coef), axis=(1, 2)) > 1e-3 * _FIT_TOL
                                         * scale)
            last = int(significant[-1]) if significant.size else 0
            return first, np.ascontiguousarray(coef[: last + 1]), (a, b)
    return None


def piece_moment_fit(structure: StructureSurfaces, span: SegmentSpan
                     ) -> tuple[sf.Surfaces, FloatArray, tuple[float, float]] | None:
    """:func:`moment_fit` over the integration piece the segment was cut from
    (:attr:`~orbitwright.physics.torques.SegmentSpan.piece_s`; valid on every segment of it,
    whose step-local times lie in its interval), fitted once per piece for every surface model
    (``structure.fits``); over the segment alone where the piece's fit does not converge."""
    whole = span.piece_s or (span.t0_s, span.t1_s)
    spans = [span._replace(t0_s=whole[0], t1_s=whole[1])]
    if whole != (span.t0_s, span.t1_s):
        spans.append(span)
    for sp in spans:
        key = (sp.step_index, sp.t0_s - sp.step_start_s, sp.t1_s - sp.step_start_s)
        if key not in structure.fits:
            structure.fits[key] = moment_fit(structure, sp)
        fit = structure.fits[key]
        if fit is not None:
            return fit  # type: ignore[return-value]
    return None


def _to_body(c_bl: FloatArray, v: list[float]) -> FloatArray:
    return np.asarray(c_bl @ np.array(v))


@dataclass
class _SurfaceLoads:
    """What the two surface-force models share: the structure's surfaces, per body."""

    table: Table
    structure: StructureSurfaces
    jointed: Mapping[str, tuple[FloatArray, sf.Surfaces]]
    """Dynamic model: each part on a joint → (its CG at rest, its surfaces at rest)."""
    name: str = ""
    rows: dict[int, tuple[FloatArray, FloatArray]] = field(default_factory=dict, repr=False,
                                                           compare=False)
    """The kernels' element rows (:func:`surface_rows`) by their first moments' array."""

    def _forces(self, s: sf.Surfaces, row: list[float], c_bl: FloatArray) -> FloatArray:
        raise NotImplementedError

    def torque(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
               ctx: TorqueContext) -> FloatArray:
        """Torque ``(3,)`` about the system CG, body axes, N·m."""
        s = self.structure.at(ctx.step_index, ctx.tau_s)
        if s.count == 0:
            return np.zeros(3)
        f = self._forces(s, self.table.row(t_s), c_bl)
        return np.asarray(sf.moment_about(s, f, ctx.cg_m)[0])

    def _body_surfaces(self, ctx: TorqueContext) -> list[sf.Surfaces]:
        b = ctx.bodies
        if b is None:
            raise ValueError("this model needs the bodies' poses (TorqueContext.bodies)")
        out = []
        for i, cid in enumerate(b.ids):
            if cid == "base":
                out.append(self.structure.at(ctx.step_index, ctx.tau_s, self._jointed_ids))
            elif cid == "structure":
                out.append(self.structure.at(ctx.step_index, ctx.tau_s))
            elif cid in self.jointed:
                p0, s0 = self.jointed[cid]
                out.append(sf.transformed(sf.transformed(s0, np.eye(3), -p0), b.rotation[i],
                                          ctx.cg_m + b.position_m[i]))
            else:
                bodies = self.structure.bodies(ctx.step_index, ctx.tau_s)
                out.append(self.structure.of([cid], bodies))
        return out

    def breakpoints(self, t0_s: float, t1_s: float) -> FloatArray:
        """The shadow boundaries in the span (:meth:`Table.breakpoints`)."""
        return self.table.breakpoints(t0_s, t1_s)

    def for_segment(self, span: SegmentSpan) -> TorqueModel:
        """With a compiled kernel: over constant elements where nothing moves, over fitted
        first moments where parts move without turning (:func:`moment_fit`); else (a part
        with surfaces turns) this model, on the Python path."""
        if span.static:
            whole = span.piece_s or (span.t0_s, span.t1_s)
            key = (span.step_index, whole[0] - span.step_start_s, whole[1] - span.step_start_s)
            if key not in self.structure.fits:  # once per piece, for every surface model
                tau = 0.5 * (span.t0_s + span.t1_s) - span.step_start_s
                s = self.structure.at(span.step_index, tau)
                moments = (s.area_m2[:, None] * (s.centroid_m - np.asarray(span.cg_m, float)))
                self.structure.fits[key] = (s, moments[None], (0.0, 1.0))
            elements, moments_now, fit_now = cast(
                tuple[sf.Surfaces, FloatArray, tuple[float, float]], self.structure.fits[key])
            return _SegmentSurfaces(self, elements, moments_now, fit_now, span)
        fit = piece_moment_fit(self.structure, span)
        if fit is None:
            return self
        return _SegmentSurfaces(self, fit[0], fit[1], fit[2], span)

    def _kernel_code(self) -> tuple[int, float]:
        raise NotImplementedError

    @property
    def _jointed_ids(self) -> frozenset[str]:
        return frozenset(self.jointed)

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """Force at each body's CG and torque about it, structure axes."""
        per = self._body_surfaces(ctx)
        assert ctx.bodies is not None
        row = self.table.row(t_s)
        nb = len(per)
        force, torque = np.zeros((nb, 3)), np.zeros((nb, 3))
        for i, s in enumerate(per):
            if s.count == 0:
                continue
            f = self._forces(s, row, c_bl)
            force[i] = f[0].sum(axis=0)
            torque[i] = sf.moment_about(s, f, ctx.cg_m + ctx.bodies.position_m[i])[0]
        return BodyLoads(force, torque)


@dataclass(frozen=True)
class _SegmentSurfaces:
    """A surface model inside one segment: its Python loads, and a compiled kernel over the
    segment's elements and their first moments about the CG."""

    model: _SurfaceLoads
    surfaces: sf.Surfaces
    moments: FloatArray
    """``(n, k, 3)`` Chebyshev coefficients of the elements' first moments (n = 1: constant)."""
    fit: tuple[float, float]
    span: SegmentSpan

    @property
    def name(self) -> str:
        return self.model.name

    def torque(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
               ctx: TorqueContext) -> FloatArray:
        """As the model's."""
        return self.model.torque(t_s, c_bl, omega_rad_s, ctx)

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """As the model's."""
        return self.model.loads(t_s, c_bl, omega_rad_s, ctx)

    def compiled_torque(self) -> CompiledTorque:
        """The kernel over the segment's elements and its rows of the table."""
        code, head = self.model._kernel_code()
        table = self.model.table.packed(self.span.t0_s, self.span.t1_s)
        rows = self.model.rows.get(id(self.moments))
        if rows is None or rows[0] is not self.moments:  # once per piece's elements
            rows = self.model.rows[id(self.moments)] = (
                self.moments, surface_rows(self.surfaces, self.moments))
        return CompiledTorque(code, np.concatenate([
            [head, float(self.surfaces.count), float(self.moments.shape[0]),
             self.span.step_start_s, *self.fit], rows[1], table]))


@dataclass
class SolarPressure(_SurfaceLoads):
    """Solar radiation pressure on every surface (module docstring)."""

    pressure_n_m2: float = solar_pressure.SOLAR_PRESSURE_N_M2
    name: str = "solar_pressure"

    def _forces(self, s: sf.Surfaces, row: list[float], c_bl: FloatArray) -> FloatArray:
        lit = row[3]
        if lit <= 0.0:
            return np.zeros((1, s.count, 3))
        sun = _to_body(c_bl, row[0:3])
        sun = sun / float(np.linalg.norm(sun))
        return solar_pressure.forces(s, sun, lit, self.pressure_n_m2)

    def _kernel_code(self) -> tuple[int, float]:
        return KERNEL_SOLAR_PRESSURE, self.pressure_n_m2


@dataclass
class Aerodynamic(_SurfaceLoads):
    """Free-molecular drag on every surface (module docstring)."""

    name: str = "aerodynamic"

    def _forces(self, s: sf.Surfaces, row: list[float], c_bl: FloatArray) -> FloatArray:
        rho = row[7]
        if rho <= 0.0:
            return np.zeros((1, s.count, 3))
        return aerodynamic.forces(s, _to_body(c_bl, row[8:11]), rho)

    def _kernel_code(self) -> tuple[int, float]:
        return KERNEL_AERODYNAMIC, 0.0


@dataclass
class MagneticResidual:
    r"""The residual dipole's torque :math:`\mathbf M\times\mathbf B` (paper eq. (28)), ``M``
    fixed in structure axes, A·m²."""

    table: Table
    dipole_a_m2: tuple[float, float, float]
    name: str = "magnetic_residual"

    def torque(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
               ctx: TorqueContext) -> FloatArray:
        """M × B in body axes, N·m."""
        b = _to_body(c_bl, self.table.row(t_s)[4:7])
        return np.asarray(np.cross(np.asarray(self.dipole_a_m2, dtype=float), b))

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """A pure torque on the first body (the base): a dipole feels no force in a uniform
        field, and the base carries the structure's residual dipole."""
        return _on_first_body(ctx, self.torque(t_s, c_bl, omega_rad_s, ctx))

    @staticmethod
    def breakpoints(t0_s: float, t1_s: float) -> FloatArray:
        """None: the field is smooth."""
        return np.zeros(0)

    def for_segment(self, span: SegmentSpan) -> TorqueModel:
        """With its compiled kernel over the segment's rows of the table."""
        return _SegmentResidual(self.table, self.dipole_a_m2, span=span)


@dataclass
class _SegmentResidual(MagneticResidual):
    span: SegmentSpan | None = None

    def compiled_torque(self) -> CompiledTorque:
        assert self.span is not None
        return CompiledTorque(KERNEL_MAGNETIC_RESIDUAL, np.concatenate([
            self.dipole_a_m2, self.table.packed(self.span.t0_s, self.span.t1_s)]))


def _on_first_body(ctx: TorqueContext, torque: FloatArray) -> BodyLoads:
    nb = 1 if ctx.bodies is None else len(ctx.bodies.ids)
    out = np.zeros((nb, 3))
    out[0] = torque
    return BodyLoads(np.zeros((nb, 3)), out)


ControlLaw = Literal["paper_pitch", "cross_product"]


@dataclass
class MagneticControl:
    r"""A magnetic torquer on the base body commanded by a control law
    (:mod:`orbitwright.physics.control.geomagnetic`); its torque is :math:`\mathbf M\times
    \mathbf B` of the commanded dipole.

    The errors are those of the base body relative to LVLH: the 3-2-1 angles of
    :math:`C_{BL}` (roll :math:`\operatorname{atan2}(C_{23}, C_{33})`, pitch
    :math:`-\arcsin C_{13}`, yaw :math:`\operatorname{atan2}(C_{12}, C_{11})`) and the relative
    rate :math:`\boldsymbol\omega + \Omega C_{BL}\hat{\mathbf y}`. ``paper_pitch`` uses the
    pitch and the body y rate; its window (η within ``window_rad`` of π/2 + nπ) is where the
    field **in LVLH** along the orbit, a known function of time, has
    :math:`|B_x| \ge \cos w\sqrt{B_x^2 + B_z^2}` (:meth:`inside_window`): its edges are
    :meth:`breakpoints`, so that the rigid and kinematic engines start a segment at each
    switch-on and switch-off instead of stepping across the jump (docs/environment.md).
    """

    table: Table
    law: ControlLaw
    kp_n_m_rad: float
    kd_n_m_s_rad: float
    limit_a_m2: float
    window_rad: float = control_laws.DEFAULT_WINDOW_RAD
    orbit_rate_rad_s: float = 0.0
    name: str = "control"
    window_state: bool | None = None
    """Inside one segment: whether the window is open (fixed for the segment); None: from
    the time (:meth:`inside_window`)."""
    _edges: FloatArray | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.law not in ("paper_pitch", "cross_product"):
            raise ValueError(f"unknown control law {self.law!r}")

    def _window_margin(self, t_s: ArrayLike) -> FloatArray:
        r""":math:`|B_x| - \cos w\sqrt{B_x^2 + B_z^2}` at ``t_s`` ``(m,)``: ≥ 0 inside the
        window."""
        b = self.table.rows(t_s)[:, 4:7]
        return np.asarray(np.abs(b[:, 0]) - math.cos(self.window_rad) * np.hypot(b[:, 0],
                                                                                  b[:, 2]))

    def inside_window(self, t_s: ArrayLike) -> NDArray[np.bool_]:
        """Whether the paper law's window is open at ``t_s`` (class docstring); ``(m,)``."""
        b = self.table.rows(np.atleast_1d(np.asarray(t_s, dtype=float)))[:, 4:7]
        bx, bz = b[:, 0], b[:, 2]
        return np.asarray((np.abs(bx) >= math.cos(self.window_rad) * np.hypot(bx, bz))
                          & (bx != 0.0))

    def breakpoints(self, t0_s: float, t1_s: float) -> FloatArray:
        """The window's edges in the span (the paper's law; none for the cross-product law,
        which is continuous)."""
        if self.law != "paper_pitch" or self.window_rad >= math.pi / 2:
            return np.zeros(0)
        if self._edges is None:
            grid = np.arange(self.table._n + 1) * self.table.dt_s
            g = self._window_margin(grid)
            flips = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0.0)
            # every sign change bisected at once to 1e-9 s (vectorised: a Python root finder
            # per edge cost as much as the integration of a short run)
            lo, hi, g_lo = grid[flips], grid[flips + 1], g[flips]
            for _ in range(max(1, math.ceil(math.log2(self.table.dt_s / 1e-9)))):
                mid = 0.5 * (lo + hi)
                g_mid = self._window_margin(mid)
                left = np.sign(g_mid) == np.sign(g_lo)
                lo, g_lo = np.where(left, mid, lo), np.where(left, g_mid, g_lo)
                hi = np.where(left, hi, mid)
            self._edges = 0.5 * (lo + hi)
        e = self._edges
        return np.asarray(e[(e > t0_s) & (e < t1_s)])

    def for_segment(self, span: SegmentSpan) -> TorqueModel:
        """The law with the window fixed as it is at the middle of the segment, and its
        compiled kernel."""
        mid = 0.5 * (span.t0_s + span.t1_s)
        return _SegmentControl(self.table, self.law, self.kp_n_m_rad, self.kd_n_m_s_rad,
                               self.limit_a_m2, self.window_rad, self.orbit_rate_rad_s,
                               self.name, bool(self.inside_window(mid)[0]), span=span)

    def dipole(self, angles_rad: ArrayLike, rates_rel_rad_s: ArrayLike, field_body_t: ArrayLike,
               inside: ArrayLike | None = None) -> FloatArray:
        """The commanded dipole ``(…, 3)``, A·m², from the base body's 3-2-1 angles, rate
        relative to LVLH and the field, body axes; ``inside`` the paper law's window
        (:meth:`inside_window`; None: from the body-axes field)."""
        a = np.asarray(angles_rad, dtype=float)
        w = np.asarray(rates_rel_rad_s, dtype=float)
        if self.law == "paper_pitch":
            return control_laws.paper_pitch_law(a[..., 1], w[..., 1], field_body_t,
                                                self.kp_n_m_rad, self.kd_n_m_s_rad,
                                                self.limit_a_m2, self.window_rad, inside)
        return control_laws.cross_product_law(a, w, field_body_t, self.kp_n_m_rad,
                                              self.kd_n_m_s_rad, self.limit_a_m2)

    def torque(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
               ctx: TorqueContext) -> FloatArray:
        """M × B of the commanded dipole, body axes, N·m."""
        b = _to_body(c_bl, self.table.row(t_s)[4:7])
        angles = np.array([math.atan2(c_bl[1, 2], c_bl[2, 2]),
                           -math.asin(max(-1.0, min(1.0, float(c_bl[0, 2])))),
                           math.atan2(c_bl[0, 1], c_bl[0, 0])])
        rel = omega_rad_s + ctx.orbit_rate_rad_s * c_bl[:, 1]
        inside = (self.window_state if self.window_state is not None
                  else bool(self.inside_window(t_s)[0]))
        return np.asarray(np.cross(self.dipole(angles, rel, b, inside), b))

    def loads(self, t_s: float, c_bl: FloatArray, omega_rad_s: FloatArray,
              ctx: TorqueContext) -> BodyLoads:
        """A pure torque on the base body, which carries the torquers."""
        return _on_first_body(ctx, self.torque(t_s, c_bl, omega_rad_s, ctx))


@dataclass
class _SegmentControl(MagneticControl):
    span: SegmentSpan | None = None

    def compiled_torque(self) -> CompiledTorque:
        assert self.span is not None
        head = (_LAW_CODES[self.law], self.kp_n_m_rad, self.kd_n_m_s_rad, self.limit_a_m2,
                1.0 if self.window_state else 0.0, 0.0)
        return CompiledTorque(KERNEL_MAGNETIC_CONTROL, np.concatenate([
            head, self.table.packed(self.span.t0_s, self.span.t1_s)]))


def jointed_rest_surfaces(parts: Mapping[str, tuple[mp.Body, sf.Surfaces]]
                          ) -> dict[str, tuple[FloatArray, sf.Surfaces]]:
    """Each part on a joint → (its CG at rest, its merged surfaces at rest)."""
    return {k: (np.asarray(b.cg_m, dtype=float), sf.merged(s)) for k, (b, s) in parts.items()}
