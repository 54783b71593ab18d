r"""The SPS2000 preset plans (seed paper §I-II, Figs. 1, 3-5; PHYSICS.md §9).

A pure generator: documented parameters (:class:`Sps2000Params`) → plan documents
(:class:`~orbitwright.plan.schema.Plan`). No I/O: ``python -m orbitwright.plan.export presets
DIR`` writes the JSON files.

Geometry (structure frame, PHYSICS.md §1; origin at the apex hinge, mid-length)::

      zenith (-z)
          A  apex hinge (0, 0, 0): struts, apex longerons, hub
         / \
        /   \      side faces: solar arrays
       /     \
      W-------E    Earth face (z = h): antenna support chord, antenna
      nadir (+z)   W, E = (∓a/2, 0, h), a = 2h/√3

The triangle lies in the x-z plane; the prism runs along y (pitch, N-S; +y is south in a prograde
equatorial orbit). The base body is built in three steps (paper Fig. 4):

``C1`` vertical extension of the frame
    the two side struts, stowed together pointing nadir, extend to the side length; the parts
    carried by their tips (bottom-corner half-longerons, stowed half-chords) ride along.
``C2`` opening of the frame to the triangle
    the struts turn ±30° about the apex hinge with everything on their tips (``C2a``), then the
    two half-chords deploy from the bottom corners toward each other and close the Earth face
    (``C2b``).
``C3`` extension of the beam N-S
    the six half-longerons (two per corner) deploy to the half-bay length, symmetric in ±y.

Each later flight is one step of ``add`` actions: a half-bay at each end with its longerons, end
rib and panels. :func:`final_structure` builds the finished prism at any length for the
final-configuration rule (paper Fig. 3); :mod:`orbitwright.studies.sps2000_length` finds where
it leaves the stable region and :mod:`orbitwright.studies.sps2000_orders` compares the orders.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

from orbitwright.physics import mass_properties as mp
from orbitwright.plan import convert
from orbitwright.plan import schema as s

SQRT3 = math.sqrt(3.0)

ORDERS: dict[str, tuple[str, str, str]] = {
    "sps2000-c1-c2-c3": ("C1", "C2", "C3"),
    "sps2000-c1-c3-c2": ("C1", "C3", "C2"),
    "sps2000-c3-c1-c2": ("C3", "C1", "C2"),
}
"""Preset name → order of the base-body steps (paper Fig. 5, sequences 1-3)."""

SIDES = ("east", "west")
"""The two bottom corners: east at +x (along the velocity), west at -x."""

ENDS = ("south", "north")
"""The two ends of the prism: south at +y, north at -y (PHYSICS.md §1, prograde)."""


@dataclass(frozen=True)
class Sps2000Params:
    """Documented parameters of the SPS2000 preset (SI units in the names).

    Defaults are the preset's; the reasons for each value are in :func:`description` and
    ``docs/sps2000.md``.
    """

    height_m: float = 300.0
    """Height of the equilateral triangular cross-section (paper §I)."""
    flights: int = 10
    """Number of flights; flight 1 brings the base body, each later one a half-bay per end."""
    half_bay_m: float = 15.0
    """N-S length of one half-bay; the base bay is two of them, so the prism is
    2 · flights · half_bay long (300 m)."""
    truss_linear_density_kg_m: float = 0.8
    """Every truss beam: struts, chord, rib rods, longerons."""
    array_areal_density_kg_m2: float = 0.4
    """Solar-array blanket on the two side faces (full faces)."""
    antenna_areal_density_kg_m2: float = 5.0
    """Transmitting phased array on the Earth face."""
    antenna_width_m: float = 120.0
    """Antenna extent along x (E-W), centred on the Earth face."""
    antenna_half_bays: int = 4
    """Half-bays each side of mid-length that carry antenna panels (4 × 15 m: 120 m long)."""
    hub_mass_kg: float = 200.0
    """Apex hub: the hinge, the two strut deployers and the deployment electronics (a point
    mass at the apex; 0 leaves it out)."""
    stowed_length_m: float = 3.0
    """Stowed length of every deployable member (struts, half-chords, half-longerons)."""
    strut_speed_m_s: float = 0.1
    """C1: deployment speed of the side struts."""
    chord_speed_m_s: float = 0.1
    """C2b: deployment speed of the half-chords."""
    longeron_speed_m_s: float = 0.05
    """C3: deployment speed of the half-longerons."""
    hinge_rate_deg_s: float = 0.02
    """C2a: opening rate of the struts about the apex hinge."""
    altitude_km: float = 1000.0
    """Circular equatorial orbit (paper §I)."""

    def __post_init__(self) -> None:
        positive = {
            "height_m": self.height_m, "half_bay_m": self.half_bay_m,
            "truss_linear_density_kg_m": self.truss_linear_density_kg_m,
            "array_areal_density_kg_m2": self.array_areal_density_kg_m2,
            "antenna_areal_density_kg_m2": self.antenna_areal_density_kg_m2,
            "antenna_width_m": self.antenna_width_m,
            "stowed_length_m": self.stowed_length_m, "strut_speed_m_s": self.strut_speed_m_s,
            "chord_speed_m_s": self.chord_speed_m_s,
            "longeron_speed_m_s": self.longeron_speed_m_s,
            "hinge_rate_deg_s": self.hinge_rate_deg_s, "altitude_km": self.altitude_km,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be positive and finite, got {value!r}")
        if not (math.isfinite(self.hub_mass_kg) and self.hub_mass_kg >= 0.0):
            raise ValueError(f"hub_mass_kg must be zero or positive, got {self.hub_mass_kg!r}")
        if self.flights < 1:
            raise ValueError(f"flights must be at least 1, got {self.flights}")
        if not 0 <= self.antenna_half_bays <= self.flights:
            raise ValueError("antenna_half_bays must lie in [0, flights]")
        if self.antenna_width_m > self.side_m:
            raise ValueError("the antenna is wider than the Earth face")
        if self.stowed_length_m >= min(self.half_bay_m, self.side_m / 2.0):
            raise ValueError("stowed_length_m must be shorter than every deployed member")

    @property
    def side_m(self) -> float:
        """Side of the equilateral triangle, a = 2h/√3."""
        return 2.0 * self.height_m / SQRT3

    @property
    def length_m(self) -> float:
        """Total N-S length of the finished prism."""
        return 2.0 * self.flights * self.half_bay_m

    @property
    def antenna_length_m(self) -> float:
        """N-S length of the antenna."""
        return 2.0 * self.antenna_half_bays * self.half_bay_m


# -- geometry --------------------------------------------------------------------------------


def apex(y_m: float = 0.0) -> s.Vec3:
    """The apex corner (zenith side) at station ``y_m``."""
    return (0.0, y_m, 0.0)


def corner(side: str, y_m: float, height_m: float) -> s.Vec3:
    """A bottom (Earth-face) corner, ``side`` ``"east"`` (+x) or ``"west"`` (-x)."""
    half = height_m / SQRT3
    return (half if side == "east" else -half, y_m, height_m)


def _sign(end: str) -> float:
    return 1.0 if end == "south" else -1.0


def _add(y: s.Vec3, d: s.Vec3, k: float) -> s.Vec3:
    return (y[0] + k * d[0], y[1] + k * d[1], y[2] + k * d[2])


def face_normal(side: str) -> s.Vec3:
    """Outward unit normal of the side face through the apex and corner ``side``."""
    return (SQRT3 / 2.0 if side == "east" else -SQRT3 / 2.0, 0.0, -0.5)


def _stowed_chord_direction(side: str) -> s.Vec3:
    # The half-chord rides on the strut tip and turns with the strut by ±30° in C2a; stowed,
    # it points so that after the turn it lies along the Earth face toward mid-face:
    # R_y(∓30°) applied to ∓x.
    return (-SQRT3 / 2.0 if side == "east" else SQRT3 / 2.0, 0.0, -0.5)


def _strut_angle_deg(side: str) -> float:
    return 30.0 if side == "east" else -30.0


def triangular_truss(
    id_prefix: str,
    y_start_m: float,
    y_end_m: float | None,
    height_m: float,
    linear_density_kg_m: float,
    rib_stations_m: Sequence[float] = (),
) -> list[s.RodComponent]:
    """Rods of a triangular truss: corner longerons from ``y_start_m`` to ``y_end_m`` (none when
    ``y_end_m`` is None) and a rib frame (two side rods and the Earth-face chord) at each station.

    Ids: ``<prefix>.longeron.{apex,east,west}``, ``<prefix>.rib[<i>].{east,west,chord}``.
    """
    rods: list[s.RodComponent] = []
    if y_end_m is not None:
        length = abs(y_end_m - y_start_m)
        ends = {"apex": (apex(y_start_m), apex(y_end_m))}
        for side in SIDES:
            ends[side] = (corner(side, y_start_m, height_m), corner(side, y_end_m, height_m))
        for where, (p0, p1) in ends.items():
            rods.append(s.RodComponent(
                id=f"{id_prefix}.longeron.{where}", mass_kg=linear_density_kg_m * length,
                start_m=p0, end_m=p1, label=f"longeron at the {where} corner",
            ))
    side_m = 2.0 * height_m / SQRT3
    for i, y in enumerate(rib_stations_m):
        tag = f"{id_prefix}.rib" if len(rib_stations_m) == 1 else f"{id_prefix}.rib{i}"
        east, west = corner("east", y, height_m), corner("west", y, height_m)
        for name, p0, p1, what in (
            ("east", apex(y), east, "east side of an end rib"),
            ("west", apex(y), west, "west side of an end rib"),
            ("chord", west, east, "Earth-face chord of an end rib (antenna support)"),
        ):
            rods.append(s.RodComponent(
                id=f"{tag}.{name}", mass_kg=linear_density_kg_m * side_m,
                start_m=p0, end_m=p1, label=what,
            ))
    return rods


# -- flight 1: the base body ------------------------------------------------------------------


def _hub(p: Sps2000Params, label: str | None) -> list[s.Component]:
    if p.hub_mass_kg == 0.0:
        return []
    return [s.PointComponent(id="hub", mass_kg=p.hub_mass_kg, position_m=apex(), label=label)]


def base_body_stowed(p: Sps2000Params) -> list[s.Component]:
    """Flight 1 as delivered: everything folded within a few metres of the apex hinge."""
    lam, l0, a = p.truss_linear_density_kg_m, p.stowed_length_m, p.side_m
    tip = (0.0, 0.0, l0)  # tip of the stowed struts
    out = _hub(p, "apex hub: hinge, strut deployers, deployment electronics")
    for side in SIDES:
        out.append(s.RodComponent(
            id=f"strut.{side}", mass_kg=lam * a, start_m=apex(), end_m=tip,
            label=f"{side} side strut, stowed, pointing nadir",
        ))
    for side in SIDES:
        out.append(s.RodComponent(
            id=f"halfchord.{side}", mass_kg=lam * a / 2.0, start_m=tip,
            end_m=_add(tip, _stowed_chord_direction(side), l0),
            label=f"{side} half of the Earth-face chord, stowed on the strut tip",
        ))
    for where in ("apex", *SIDES):
        root = apex() if where == "apex" else tip
        for end in ENDS:
            out.append(s.RodComponent(
                id=f"longeron.{where}.{end}", mass_kg=lam * p.half_bay_m, start_m=root,
                end_m=_add(root, (0.0, _sign(end), 0.0), l0),
                label=f"{where}-corner half-longeron toward the {end}, stowed",
            ))
    return out


def base_body_final(p: Sps2000Params) -> list[s.Component]:
    """The base body after C1-C3, built directly in its final shape (same ids and masses)."""
    lam, a, h, hb = p.truss_linear_density_kg_m, p.side_m, p.height_m, p.half_bay_m
    mid_face = (0.0, 0.0, h)
    out = _hub(p, None)
    for side in SIDES:
        out.append(s.RodComponent(id=f"strut.{side}", mass_kg=lam * a, start_m=apex(),
                                  end_m=corner(side, 0.0, h), label=None))
    for side in SIDES:
        out.append(s.RodComponent(id=f"halfchord.{side}", mass_kg=lam * a / 2.0,
                                  start_m=corner(side, 0.0, h), end_m=mid_face, label=None))
    for where in ("apex", *SIDES):
        root = apex() if where == "apex" else corner(where, 0.0, h)
        for end in ENDS:
            out.append(s.RodComponent(
                id=f"longeron.{where}.{end}", mass_kg=lam * hb, start_m=root,
                end_m=_add(root, (0.0, _sign(end), 0.0), hb), label=None,
            ))
    return out


def step_c1(p: Sps2000Params) -> s.Step:
    """C1: the struts extend nadir to the side length; their tip loads ride along."""
    a, l0, v = p.side_m, p.stowed_length_m, p.strut_speed_m_s
    tip0, tip1 = (0.0, 0.0, l0), (0.0, 0.0, a)
    actions: list[s.Action] = [
        s.ExtendAction(component_id=f"strut.{side}", to_length_m=a, speed_m_s=v)
        for side in SIDES
    ]
    riders = [f"halfchord.{side}" for side in SIDES]
    riders += [f"longeron.{side}.{end}" for side in SIDES for end in ENDS]
    actions += [s.MoveAction(component_id=c, path_m=[tip0, tip1], speed_m_s=v) for c in riders]
    return s.Step(name="Flight 1 · C1 vertical extension of the frame", actions=actions)


def step_c2_open(p: Sps2000Params) -> s.Step:
    """C2a: the struts and everything on their tips turn ±30° about the apex hinge."""
    actions: list[s.Action] = []
    for side in SIDES:
        for c in (f"strut.{side}", f"halfchord.{side}",
                  *(f"longeron.{side}.{end}" for end in ENDS)):
            actions.append(s.RotateAction(
                component_id=c, axis="y", pivot_m=apex(), angle_deg=_strut_angle_deg(side),
                rate_deg_s=p.hinge_rate_deg_s,
            ))
    return s.Step(name="Flight 1 · C2a opening of the frame about the apex hinge",
                  actions=actions)


def step_c2_close(p: Sps2000Params) -> s.Step:
    """C2b: the half-chords deploy from the bottom corners and meet at mid-face."""
    actions: list[s.Action] = [
        s.ExtendAction(component_id=f"halfchord.{side}", to_length_m=p.side_m / 2.0,
                       speed_m_s=p.chord_speed_m_s)
        for side in SIDES
    ]
    return s.Step(name="Flight 1 · C2b closing of the triangle (half-chords deploy)",
                  actions=actions)


def step_c3(p: Sps2000Params) -> s.Step:
    """C3: the six half-longerons deploy N-S to the half-bay length."""
    actions: list[s.Action] = [
        s.ExtendAction(component_id=f"longeron.{where}.{end}", to_length_m=p.half_bay_m,
                       speed_m_s=p.longeron_speed_m_s)
        for where in ("apex", *SIDES) for end in ENDS
    ]
    return s.Step(name="Flight 1 · C3 extension of the beam N-S (base bay)", actions=actions)


def base_body_steps(order: Sequence[str], p: Sps2000Params) -> list[s.Step]:
    """The base-body steps in ``order`` (a permutation of ``"C1"``, ``"C2"``, ``"C3"``)."""
    if sorted(order) != ["C1", "C2", "C3"]:
        raise ValueError(f"order must be a permutation of C1, C2, C3, got {list(order)}")
    blocks = {"C1": [step_c1(p)], "C2": [step_c2_open(p), step_c2_close(p)], "C3": [step_c3(p)]}
    return [st for key in order for st in blocks[key]]


# -- later flights: half-bays -----------------------------------------------------------------


def half_bay(n: int, end: str, p: Sps2000Params) -> list[s.Component]:
    """Half-bay ``n`` (1 = next to mid-length) at ``end``: its longerons (not for n = 1, which
    uses the base body's), its outer rib frame, the two array panels and, within the antenna
    span, an antenna panel."""
    sg, hb, h, a = _sign(end), p.half_bay_m, p.height_m, p.side_m
    y_in, y_out = sg * (n - 1) * hb, sg * n * hb
    y_mid = 0.5 * (y_in + y_out)
    prefix = f"hb{n:02d}.{end}"
    out: list[s.Component] = list(triangular_truss(
        prefix, y_in, y_out if n > 1 else None, h, p.truss_linear_density_kg_m, (y_out,),
    ))
    for side in SIDES:
        c = corner(side, y_mid, h)
        out.append(s.PlateComponent(
            id=f"{prefix}.array.{side}", mass_kg=p.array_areal_density_kg_m2 * a * hb,
            position_m=(c[0] / 2.0, y_mid, h / 2.0), size_m=(a, hb), normal=face_normal(side),
            label=f"solar-array blanket on the {side} face",
        ))
    if n <= p.antenna_half_bays:
        w = p.antenna_width_m
        out.append(s.PlateComponent(
            id=f"{prefix}.antenna", mass_kg=p.antenna_areal_density_kg_m2 * w * hb,
            position_m=(0.0, y_mid, h), size_m=(w, hb), normal="z",
            label="transmitting phased-array panel on the Earth face",
        ))
    return out


def step_outfit_base_bay(p: Sps2000Params) -> s.Step:
    """Flight 1, last step: the base bay's end ribs and panels (half-bay 1 at each end)."""
    comps = [c for end in ENDS for c in half_bay(1, end, p)]
    return s.Step(name="Flight 1 · base-bay end ribs and panels",
                  actions=[s.AddAction(component=c) for c in comps])


def step_flight(k: int, p: Sps2000Params) -> s.Step:
    """Flight ``k`` ≥ 2: one step of adds, half-bay ``k`` at each end."""
    hb = p.half_bay_m
    comps = [c for end in ENDS for c in half_bay(k, end, p)]
    return s.Step(
        name=f"Flight {k} · half-bays {(k - 1) * hb:g}-{k * hb:g} m north and south",
        actions=[s.AddAction(component=c) for c in comps],
    )


# -- plans ------------------------------------------------------------------------------------


def plan(order: Sequence[str], p: Sps2000Params | None = None, *, name_suffix: str = "",
         note: str | None = None) -> s.Plan:
    """The full SPS2000 plan: base body in ``order``, its outfitting, then flights 2…N
    (``note``: a paragraph added after the description's summary)."""
    p = p or Sps2000Params()
    steps = [*base_body_steps(order, p), step_outfit_base_bay(p)]
    steps += [step_flight(k, p) for k in range(2, p.flights + 1)]
    arrow = " → ".join(order)
    text = description(order, p)
    if note is not None:
        head, _, rest = text.partition("\n\n")
        text = f"{head}\n\n{note}\n\n{rest}"
    return s.Plan(
        name=f"SPS2000, base body {arrow}{name_suffix}",
        description=text,
        orbit=s.Orbit(altitude_km=p.altitude_km, inclination_deg=0.0),
        initial_attitude=s.InitialAttitude(angles_deg=(0.0, 0.0, 0.0),
                                            rates_deg_s=(0.0, 0.0, 0.0)),
        components=base_body_stowed(p),
        steps=steps,
    )


def presets(p: Sps2000Params | None = None) -> dict[str, s.Plan]:
    """The three orders at the same speeds, by name (paper Fig. 5, sequences 1-3): what the
    order study compares (:mod:`orbitwright.studies.sps2000_orders`)."""
    return {name: plan(order, p) for name, order in ORDERS.items()}


RECOMMENDED = "sps2000-c1-c2-c3"
"""The recommended order, bundled at its safe speeds."""
COUNTER_EXAMPLE = "sps2000-c1-c2-c3-fast"
"""The recommended order at the generator's default speeds: it tumbles (kept to show why)."""
SAFE_STRUT_SPEED_M_S = 0.05
"""C1's safe speed (struts and riders), from the safe-speed search (:mod:`orbitwright.advice`,
limit 60°, kinematic model, seeded perturbation): the search gives 0.5465× the default
0.1 m/s; rounded down to 0.05 m/s. C2a, C2b and C3 may go faster than their defaults under the
same limit (C2a up to 1.99×, C2b and C3 past 100×), so they keep them (docs/sps2000.md)."""


FLAGSHIP_EPOCH_UTC = "2026-03-20T14:46:00Z"
"""The flagship's epoch: the March equinox of 2026, when the Sun lies in the equatorial orbit
plane (the longest eclipse, and the sunlight in the plane of the side faces' normals: the
case of paper Fig. 15)."""
FLAGSHIP_CONTROL = {"law": "paper_pitch", "kp_n_m_rad": 0.005526, "kd_n_m_s_rad": 6.406,
                    "dipole_limit_A_m2": 1.6e5, "window_deg": 45.0}
"""The flagship's magnetic control, from the advice (:func:`orbitwright.advice.
smallest_dipole` on the flagship with its environment and no control, docs/sps2000.md):
solar pressure reaches 1.57× the GG restoring torque after the flights, so Table 2's row 9
requires control; the advice proposes the paper's law (eqs. 28-29) with its gains
k_p = 3Ω²I_y, k_d = 2√(k_p I_y) (I_y at t = 0; 0.005526 N·m/rad and 6.406 N·m·s/rad to four
digits) and the smallest dipole limit at which that law never saturates, 1.582e5 A·m²,
rounded up to 1.6e5 A·m² (rounding up keeps it unsaturated)."""


def flagship_environment() -> s.Environment:
    """The flagship's environment: :data:`FLAGSHIP_EPOCH_UTC`, the schema's defaults
    (conical eclipse, the paper's tilted dipole, NRLMSIS at F10.7 150, no residual dipole)
    and :data:`FLAGSHIP_CONTROL`."""
    return s.Environment.model_validate({"epoch_utc": FLAGSHIP_EPOCH_UTC,
                                         "control": FLAGSHIP_CONTROL})


def safe_params(p: Sps2000Params | None = None) -> Sps2000Params:
    """``p`` with C1 no faster than :data:`SAFE_STRUT_SPEED_M_S`."""
    p = p or Sps2000Params()
    return replace(p, strut_speed_m_s=min(p.strut_speed_m_s, SAFE_STRUT_SPEED_M_S))


def bundled(p: Sps2000Params | None = None) -> dict[str, s.Plan]:
    """The bundled presets (shared/presets): the three orders, the recommended one at its safe
    speeds, and :data:`COUNTER_EXAMPLE`, the recommended order at the default speeds."""
    p = p or Sps2000Params()
    out = presets(p)
    safe = safe_params(p)
    c = FLAGSHIP_CONTROL
    flagship = plan(ORDERS[RECOMMENDED], safe, note=(
        f"Speeds from the safe-speed search (POST /api/v1/advice, limit 60°): C1 at "
        f"{safe.strut_speed_m_s:g} m/s instead of {p.strut_speed_m_s:g} m/s (the same order "
        f"at {p.strut_speed_m_s:g} m/s, preset {COUNTER_EXAMPLE}, reaches 179° after the "
        "flights). Environment: the March equinox of 2026 (the Sun in the orbit plane). Solar "
        "pressure on the arrays reaches 1.57× the gravity-gradient restoring torque after the "
        "flights, so Table 2 requires control torque: the plan carries the paper's magnetic "
        f"pitch law (eqs. 28-29, kp {c['kp_n_m_rad']:g} N·m/rad, kd {c['kd_n_m_s_rad']:g} "
        f"N·m·s/rad) with the dipole limit the advice finds ({c['dipole_limit_A_m2']:.3g} "
        "A·m², the smallest at which the law never saturates). The assessment (POST "
        "/api/v1/assess) simulates it with solar pressure and drag on: docs/sps2000.md gives "
        "every row. Energy dissipation (Table 2 row 8) still warns: a damper is judged only by "
        "the dynamic model, which cannot yet drive this plan's deployments (docs/sps2000.md)."))
    out[RECOMMENDED] = flagship.model_copy(update={"environment": flagship_environment()})
    out[COUNTER_EXAMPLE] = plan(ORDERS[RECOMMENDED], p, name_suffix=" (default speeds)", note=(
        "Counter-example: the recommended order at the default speeds. Its static verdicts "
        "all pass, but simulated (kinematic model, seeded perturbation) C1 swings the "
        "attitude to 62° and the structure tumbles (179°) after the flights; "
        f"{RECOMMENDED} is the same order at the safe speeds."))
    return out


def final_structure(length_m: float, p: Sps2000Params | None = None) -> list[s.Component]:
    """The finished prism at total length ``length_m``: the preset's parts with every N-S
    dimension scaled by ``length_m / p.length_m`` (same flights and half-bays, each
    ``length_m / (2·flights)`` long, so the same 2·flights + 1 rib frames, an antenna over
    the same share of the length; masses from the same linear and areal densities).
    At ``length_m = p.length_m`` it is the preset's structure after the last flight."""
    p = p or Sps2000Params()
    if not (math.isfinite(length_m) and length_m > 0.0):
        raise ValueError(f"length_m must be positive, got {length_m!r}")
    q = replace(p, half_bay_m=length_m / (2.0 * p.flights),
                stowed_length_m=min(p.stowed_length_m, 0.5 * length_m / (2.0 * p.flights)))
    comps = base_body_final(q)
    for n in range(1, q.flights + 1):
        for end in ENDS:
            comps += half_bay(n, end, q)
    return comps


def final_mass_properties(length_m: float, p: Sps2000Params | None = None
                          ) -> mp.MassProperties:
    """Mass, CG and inertia of :func:`final_structure`."""
    return mp.composite(convert.body(c) for c in final_structure(length_m, p))


# -- the preset file's documentation ---------------------------------------------------------


def mass_budget(p: Sps2000Params | None = None) -> dict[str, float]:
    """Mass of the finished preset by kind of part, kg."""
    p = p or Sps2000Params()
    out = {"hub": 0.0, "truss": 0.0, "arrays": 0.0, "antenna": 0.0}
    for c in final_structure(p.length_m, p):
        if c.id == "hub":
            out["hub"] += c.mass_kg
        elif ".array." in c.id:
            out["arrays"] += c.mass_kg
        elif c.id.endswith(".antenna"):
            out["antenna"] += c.mass_kg
        else:
            out["truss"] += c.mass_kg
    return out


def description(order: Sequence[str], p: Sps2000Params | None = None) -> str:
    """The preset file's documentation: what the plan is and every assumption behind it.

    Paragraphs are separated by blank lines; the first is the summary shown in preset lists.
    """
    p = p or Sps2000Params()
    a, h, hb, lam = p.side_m, p.height_m, p.half_bay_m, p.truss_linear_density_kg_m
    l0, w = p.stowed_length_m, p.antenna_width_m
    budget = mass_budget(p)
    total = sum(budget.values())
    frame = lam * (3 * a + 6 * hb)
    arr_hb = p.array_areal_density_kg_m2 * a * hb
    ant_hb = p.antenna_areal_density_kg_m2 * w * hb
    arrow = " → ".join(order)
    d_c1 = (a - l0) / p.strut_speed_m_s
    d_c2a = 30.0 / p.hinge_rate_deg_s
    d_c2b = (a / 2 - l0) / p.chord_speed_m_s
    d_c3 = (hb - l0) / p.longeron_speed_m_s
    wavelength = 299_792_458.0 / 2.45e9
    footprint_km = 2.0 * wavelength * p.altitude_km * 1e3 / w / 1e3
    paragraphs = [
        f"SPS2000 (seed paper §I-II): an equilateral triangular prism {h:g} m high (side "
        f"{a:.1f} m), built along the N-S pitch axis to {p.length_m:g} m in {p.flights} flights "
        f"at {p.altitude_km:g} km in an equatorial orbit, the antenna face toward the Earth and "
        f"solar arrays on the two other faces. Base-body order {arrow} (paper Fig. 5). Total "
        f"mass {total / 1e3:.1f} t.",

        "Frame and origin. Structure frame of PHYSICS.md §1: x along the velocity (east), y the "
        "pitch axis (N-S, +y south), z nadir. Origin at the apex hinge at mid-length. The "
        f"triangle lies in the x-z plane: apex (zenith side) at z = 0, Earth face at z = {h:g} m "
        f"with its corners at x = ±{a / 2:.1f} m.",

        f"Flight 1, the base body, arrives folded within {l0:g} m of the apex: the apex hub, two "
        "side struts (stowed together, pointing nadir), two half-chords stowed on the strut "
        "tips, and six half-longerons (two per corner, one toward each end). Three steps, in "
        f"the order {arrow}:\n"
        f"- C1 vertical extension of the frame: the struts extend nadir to {a:.1f} m at "
        f"{p.strut_speed_m_s:g} m/s; the half-chords and the bottom-corner half-longerons ride "
        f"with the strut tips (move actions at the same speed). {d_c1:.0f} s.\n"
        "- C2 opening of the frame to the triangle, two steps: C2a the struts and everything on "
        "their tips turn ±30° about the apex hinge (rotate about y through the apex, "
        f"{p.hinge_rate_deg_s:g} °/s, {d_c2a:.0f} s); C2b the two half-chords deploy from the "
        "bottom corners to meet at mid-face and close the Earth face "
        f"({p.chord_speed_m_s:g} m/s, {d_c2b:.0f} s). The chord is deployed, not added, so all "
        "of flight 1's mass is on board from t = 0.\n"
        f"- C3 extension of the beam N-S: the six half-longerons deploy to ±{hb:g} m "
        f"({p.longeron_speed_m_s:g} m/s, {d_c3:.0f} s), giving the {2 * hb:g} m base bay.\n"
        "The three orders hold the same parts and the same motions, only in a different "
        f"order: at these speeds each lasts {d_c1 + d_c2a + d_c2b + d_c3:.0f} s. Flight 1 "
        f"ends with an instantaneous step that adds the base bay's end ribs (y = ±{hb:g} m) and "
        "its panels.",

        f"Flights 2-{p.flights}: each is one step of add actions (an instant) bringing a {hb:g} m "
        "half-bay at each end: three longeron segments, an end rib frame (two side rods and the "
        "Earth-face chord) and two solar-array panels, plus an antenna panel while the half-bay "
        f"lies within ±{p.antenna_length_m / 2:g} m of mid-length (up to flight "
        f"{p.antenna_half_bays}). After flight {p.flights} the prism is {p.length_m:g} m long "
        f"with {2 * p.flights + 1} rib frames {hb:g} m apart.",

        "Mass assumptions. Neither the seed paper nor the 1993 SPS2000 baseline gives module "
        "masses: these are this preset's own, each with its source or reasoning.\n"
        f"- Truss beams (struts, chords, rib rods, longerons): {lam:g} kg/m. The 1993 SPS2000 "
        "baseline (Space Solar Power Review 12) builds its 800 m x 100 m prism from standard "
        "beams 100 m long with a 3 m triangular section of aluminium pipe (12 mm OD, 0.5 mm "
        "wall: 0.049 kg/m per pipe), 4 t in all. Its three 800 m longerons and, assuming a "
        "frame every 100 m, nine 3 x 100 m frames make about 5100 m of beam: 0.78 kg/m, rounded "
        f"to {lam:g}. The same beam is kept for the longer members here.\n"
        f"- Solar-array blanket: {p.array_areal_density_kg_m2:g} kg/m² over both side faces in "
        "full. Rockwell's 1976 SPS feasibility study (SD76SA0239-2) gives cells 29.4 mg/cm² "
        "plus packing 9.8 mg/cm²: 0.39 kg/m², rounded. No separate array substructure (the "
        f"truss carries it). {arr_hb:.0f} kg per face per half-bay.\n"
        f"- Transmitting antenna: a {w:g} m x {p.antenna_length_m:g} m phased array centred on "
        f"the Earth face, {p.antenna_areal_density_kg_m2:g} kg/m² "
        f"({budget['antenna'] / 1e3:.1f} t, {ant_hb:.0f} kg per half-bay). The paper says only "
        "that one face has a large transmitting antenna. Size: at 2.45 GHz from "
        f"{p.altitude_km:g} km a {w:g} m square aperture has a main beam about "
        f"{footprint_km:.1f} km wide between its first nulls (2·λ·R/D), the size of a rectenna "
        f"site; rounded to the {hb:g} m module grid. Areal density: an active phased array "
        "(radiating elements, solid-state amplifiers, phase control, harness, heat spreaders) "
        "is an order of magnitude heavier per m² than a blanket; "
        f"{p.antenna_areal_density_kg_m2:g} kg/m² is this preset's round value. The rest of the "
        "Earth face is open truss.\n"
        f"- Apex hub: {p.hub_mass_kg:g} kg at the apex hinge: the hinge, the two strut deployers "
        f"and the deployment electronics, about a fifth of the {frame:.0f} kg flight-1 frame it "
        "deploys. Without it the bare equilateral frame is exactly neutral in pitch (Ix = Iz, "
        "PHYSICS.md §9).\n"
        f"- Deployable members (struts {lam * a:.0f} kg, half-chords {lam * a / 2:.0f} kg, "
        f"half-longerons {lam * hb:.0f} kg, stowed {l0:g} m long): the product's extend model "
        "keeps a member's whole mass uniform over its current length (a telescoping mast); the "
        "half-chord and half-longeron deployers are counted in their members.\n"
        "- Not modelled: cabling and power conditioning, robots, carriers and docking hardware "
        "(they leave), propellant.",

        f"Budget of the finished structure: truss {budget['truss'] / 1e3:.1f} t, arrays "
        f"{budget['arrays'] / 1e3:.1f} t, antenna {budget['antenna'] / 1e3:.1f} t, hub "
        f"{budget['hub'] / 1e3:.2f} t. Results and the final-configuration rule: "
        "docs/sps2000.md.",
    ]
    return "\n\n".join(paragraphs) + "\n"
