"""The SPS2000 presets: geometry, the three base-body orders (paper Fig. 5) and the
final-configuration rule (paper Fig. 3), checked against hand formulas written out here.

Hand formulas used (independent of ``orbitwright.physics``):

- second moments ``S = ∫ r rᵀ dm`` of a uniform rod p0→p1: ``m (p0p0ᵀ/3 + (p0p1ᵀ + p1p0ᵀ)/6
  + p1p1ᵀ/3)``; of a thin plate centred on c with edges a·u, b·v: ``m (ccᵀ + a²uuᵀ/12 +
  b²vvᵀ/12)``; of a point ``m ccᵀ``. About the CG, ``S − M·cg·cgᵀ``; then ``I = tr(S)·E − S``.
- With no products of inertia, ``Iy − Ix = Sxx − Syy`` and ``Iz = Sxx + Syy``, so
  ``k_yaw = (Sxx − Syy)/(Sxx + Syy)`` exactly.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from typing import Any

import numpy as np
import pytest
from orbitwright.analysis import analyze
from orbitwright.physics import mass_properties as mp
from orbitwright.physics import stability
from orbitwright.plan import convert, sps2000
from orbitwright.plan import schema as s

P = sps2000.Sps2000Params()
H = 300.0
A = 2.0 * H / math.sqrt(3.0)
LAM, L0, HB = 0.8, 3.0, 15.0  # documented truss density kg/m, stowed length, half-bay (m)
M_HALFCHORD = LAM * A / 2.0
M_HALFLONGERON = LAM * HB


# -- hand second moments ------------------------------------------------------------------------


def second_moment(c: s.Component) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, first moment and second moment ∫ r rᵀ dm about the structure origin."""
    if isinstance(c, s.RodComponent):
        p0, p1 = np.array(c.start_m), np.array(c.end_m)
        sm = c.mass_kg * (np.outer(p0, p0) / 3 + (np.outer(p0, p1) + np.outer(p1, p0)) / 6
                          + np.outer(p1, p1) / 3)
        return c.mass_kg, c.mass_kg * (p0 + p1) / 2, sm
    if isinstance(c, s.PlateComponent):
        # every SPS2000 plate has its b edge along y and its a edge across y in its plane
        n = np.array(s.axis_vector(c.normal))
        v = np.array([0.0, 1.0, 0.0])
        u = np.cross(v, n)
        ctr = np.array(c.position_m)
        a, b = c.size_m
        sm = c.mass_kg * (np.outer(ctr, ctr) + a * a * np.outer(u, u) / 12
                          + b * b * np.outer(v, v) / 12)
        return c.mass_kg, c.mass_kg * ctr, sm
    assert isinstance(c, s.PointComponent)
    ctr = np.array(c.position_m)
    return c.mass_kg, c.mass_kg * ctr, c.mass_kg * np.outer(ctr, ctr)


def cg_second_moments(comps: list[s.Component]) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, CG and second-moment tensor about the CG."""
    m, f, sm = 0.0, np.zeros(3), np.zeros((3, 3))
    for c in comps:
        mi, fi, si = second_moment(c)
        m, f, sm = m + mi, f + fi, sm + si
    cg = f / m
    return m, cg, sm - m * np.outer(cg, cg)


def inertia_of(sm: np.ndarray) -> np.ndarray:
    return np.trace(sm) * np.eye(3) - sm


def hand_k(sm: np.ndarray) -> tuple[float, float, float]:
    """(k_roll, k_pitch, k_yaw) from a diagonal second-moment tensor."""
    sx, sy, sz = np.diag(sm)
    ix, iy, iz = sy + sz, sx + sz, sx + sy
    return (iy - iz) / ix, (ix - iz) / iy, (iy - ix) / iz


# -- fixtures -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def plans() -> dict[str, s.Plan]:
    return sps2000.presets()


@pytest.fixture(scope="module")
def results() -> dict[str, sps2000.OrderResult]:
    return {r.name: r for r in sps2000.compare_orders(samples_per_step=200)}


@pytest.fixture(scope="module")
def critical() -> sps2000.CriticalLength:
    return sps2000.critical_length_ratio()


def final_components(plan: s.Plan) -> list[s.Component]:
    """The plan's structure after its last step: added components as added, the base body's
    moved rods rebuilt from where the sequence left them."""
    seq = convert.sequence(plan)
    bodies = seq.bodies_at(len(plan.steps) - 1, math.inf)
    given = {c.id: c for c in plan.components}
    given.update({a.component.id: a.component for st in plan.steps for a in st.actions
                  if isinstance(a, s.AddAction)})
    out: list[s.Component] = []
    for cid, body in bodies.items():
        c = given[cid]
        if isinstance(body, mp.Rod):
            start = tuple(float(v) for v in body.start_m)
            end = tuple(float(v) for v in body.end_m)
            c = s.RodComponent(id=cid, mass_kg=body.mass_kg, start_m=(start[0], start[1], start[2]),
                               end_m=(end[0], end[1], end[2]), label=None)
        out.append(c)
    return out


# -- geometry -----------------------------------------------------------------------------------


def test_the_preset_defaults_are_the_documented_values() -> None:
    assert (P.height_m, P.flights, P.half_bay_m, P.length_m) == (300.0, 10, 15.0, 300.0)
    assert (P.truss_linear_density_kg_m, P.array_areal_density_kg_m2,
            P.antenna_areal_density_kg_m2, P.hub_mass_kg) == (LAM, 0.4, 5.0, 200.0)
    assert abs(P.side_m - 346.41016151377545) < 1e-9


def test_three_presets_with_the_paper_orders(plans: dict[str, s.Plan]) -> None:
    assert set(plans) == {"sps2000-c1-c2-c3", "sps2000-c1-c3-c2", "sps2000-c3-c1-c2"}
    for plan in plans.values():
        assert plan.orbit.altitude_km == 1000.0 and plan.orbit.inclination_deg == 0.0
        assert plan.initial_attitude.angles_deg == (0.0, 0.0, 0.0)
        assert plan.initial_attitude.rates_deg_s == (0.0, 0.0, 0.0)
    names = [st.name for st in plans["sps2000-c3-c1-c2"].steps[:4]]
    assert [n.split()[3] for n in names] == ["C3", "C1", "C2a", "C2b"]


def test_ten_flights_each_later_one_a_single_step_of_adds(plans: dict[str, s.Plan]) -> None:
    for plan in plans.values():
        flights = Counter(int(st.name.split()[1]) for st in plan.steps)
        assert sorted(flights) == list(range(1, 11))
        assert all(flights[k] == 1 for k in range(2, 11))
        for st in plan.steps:
            if not st.name.startswith("Flight 1 "):
                assert all(isinstance(a, s.AddAction) for a in st.actions)
                assert len(st.actions) > 1


def test_finished_prism_is_300_m_high_and_300_m_long(plans: dict[str, s.Plan]) -> None:
    comps = final_components(plans["sps2000-c1-c2-c3"])
    pts = []
    for c in comps:
        if isinstance(c, s.RodComponent):
            pts += [c.start_m, c.end_m]
    xyz = np.array(pts)
    assert abs(xyz[:, 2].min()) < 1e-9 and abs(xyz[:, 2].max() - 300.0) < 1e-9
    assert abs(xyz[:, 1].min() + 150.0) < 1e-9 and abs(xyz[:, 1].max() - 150.0) < 1e-9
    assert abs(xyz[:, 0].max() - A / 2) < 1e-9 and abs(xyz[:, 0].min() + A / 2) < 1e-9
    # the base body's members ended where the finished frame has them
    rods = {c.id: c for c in comps if isinstance(c, s.RodComponent)}
    for side, sign in (("east", 1.0), ("west", -1.0)):
        corner = (sign * A / 2, 0.0, H)
        np.testing.assert_allclose(rods[f"strut.{side}"].end_m, corner, atol=1e-9)
        np.testing.assert_allclose(rods[f"halfchord.{side}"].start_m, corner, atol=1e-9)
        np.testing.assert_allclose(rods[f"halfchord.{side}"].end_m, (0.0, 0.0, H), atol=1e-9)
        for end, ysign in (("south", 1.0), ("north", -1.0)):
            np.testing.assert_allclose(rods[f"longeron.{side}.{end}"].end_m,
                                       (corner[0], ysign * HB, H), atol=1e-9)
    # equilateral: the apex is a side's length from both bottom corners
    apex, east = np.array([0.0, 0.0, 0.0]), np.array([A / 2, 0.0, H])
    assert abs(np.linalg.norm(east - apex) - A) < 1e-9
    ribs = {round(c.start_m[1], 9) for c in comps
            if isinstance(c, s.RodComponent) and c.id.endswith(".rib.chord")}
    assert len(ribs) == 20  # plus the base frame at y = 0: 21 frames 15 m apart


def test_antenna_on_the_earth_face_arrays_on_the_other_two(plans: dict[str, s.Plan]) -> None:
    comps = final_components(plans["sps2000-c1-c2-c3"])
    antenna = [c for c in comps if c.id.endswith(".antenna")]
    arrays = [c for c in comps if ".array." in c.id]
    assert antenna and arrays
    _, cg, _ = cg_second_moments(comps)
    for c in antenna:
        assert isinstance(c, s.PlateComponent)
        assert c.position_m[2] == 300.0 and s.axis_vector(c.normal) == (0.0, 0.0, 1.0)
        assert abs(c.position_m[0]) < 1e-12
    assert cg[2] < 300.0  # +z is nadir: the antenna face is the Earth side of the CG
    assert sum(c.mass_kg for c in antenna) == pytest.approx(5.0 * 120.0 * 120.0)
    for c in arrays:
        assert isinstance(c, s.PlateComponent)
        x, _, z = c.position_m
        assert abs(z - math.sqrt(3.0) * abs(x)) < 1e-9  # on a side face (apex to corner)
        n = np.array(s.axis_vector(c.normal))
        assert n[2] < 0.0 and n[0] * x > 0.0  # outward, away from the Earth face
    assert sum(c.mass_kg for c in arrays) == pytest.approx(2 * 0.4 * A * 300.0)


def test_end_of_plan_is_the_final_structure_at_300_m(plans: dict[str, s.Plan]) -> None:
    want = sps2000.final_mass_properties(300.0)
    for plan in plans.values():
        conf = convert.sequence(plan).sample(2)
        assert conf.mass_kg[-1] == pytest.approx(want.mass_kg, rel=1e-12)
        np.testing.assert_allclose(conf.inertia_kg_m2[-1], want.inertia_kg_m2,
                                   rtol=1e-9, atol=1e-9 * want.inertia_kg_m2[0, 0])


def test_final_inertia_matches_hand_second_moments() -> None:
    comps = sps2000.final_structure(300.0)
    m, _, sm = cg_second_moments(comps)
    got = sps2000.final_mass_properties(300.0)
    assert got.mass_kg == pytest.approx(m, rel=1e-12)
    np.testing.assert_allclose(got.inertia_kg_m2, inertia_of(sm), rtol=1e-9,
                               atol=1e-9 * got.inertia_kg_m2[0, 0])
    # the documented budget: arrays, antenna, truss, hub
    truss = LAM * (3 * 300.0 + 21 * 3 * A)
    assert m == pytest.approx(2 * 0.4 * A * 300.0 + 5.0 * 120.0**2 + truss + 200.0, rel=1e-12)


def test_orders_hold_the_same_parts_and_motions(plans: dict[str, s.Plan]) -> None:
    def actions(plan: s.Plan) -> Counter[str]:
        return Counter(a.model_dump_json() for st in plan.steps for a in st.actions)

    first, *others = plans.values()
    durations = {float(convert.sequence(p).t_end_s) for p in plans.values()}
    assert len(durations) == 1
    for plan in others:
        assert plan.components == first.components
        assert actions(plan) == actions(first)
        assert plan.steps[4:] == first.steps[4:]  # outfitting and flights 2-10


def test_every_preset_analyses_without_error(plans: dict[str, s.Plan]) -> None:
    for plan in plans.values():
        r = analyze(plan)
        assert r.sequence.t_end_s > 0.0
        assert np.all(np.isfinite(r.assessment.margin))


# -- the three orders (paper Fig. 5) ------------------------------------------------------------
#
# Hand argument. While the struts point nadir (after C1, before C2) nothing but the stowed
# half-chords spreads mass along x and nothing but the half-longerons spreads it along y, and the
# products of inertia vanish by symmetry, so k_yaw = (Sxx − Syy)/(Sxx + Syy) with
#   Sxx = 2·m_hc·(l0·cos30°)²/3        (two rods of length l0 from x = 0, tilted 30° from x)
#   Syy = 6·m_hl·l²/3                  (six rods from y = 0 to ±l, mass spread over length l)
# k_yaw > 0 (Lagrange, since k_roll → 1) only while l < l* = l0·cos30°·sqrt(m_hc / (3·m_hl)).


SXX_STOWED = 2 * M_HALFCHORD * (L0 * math.cos(math.radians(30.0))) ** 2 / 3


def syy(length_m: float) -> float:
    return 6 * M_HALFLONGERON * length_m**2 / 3


L_STAR = L0 * math.cos(math.radians(30.0)) * math.sqrt(M_HALFCHORD / (3 * M_HALFLONGERON))


def step_samples(r: sps2000.OrderResult, key: str) -> np.ndarray:
    k = next(i for i, st in enumerate(r.analysis.plan.steps) if f"· {key} " in st.name)
    return np.flatnonzero(r.analysis.configuration.step_index == k)


def step_summary(r: sps2000.OrderResult, key: str) -> sps2000.StepSummary:
    return next(st for st in r.steps if f"· {key} " in st.name)


def test_k_yaw_during_c1_is_the_hand_value(results: dict[str, sps2000.OrderResult]) -> None:
    for name, length in (("sps2000-c1-c2-c3", L0), ("sps2000-c3-c1-c2", HB)):
        want = (SXX_STOWED - syy(length)) / (SXX_STOWED + syy(length))
        r = results[name]
        got = r.analysis.assessment.k_yaw[step_samples(r, "C1")]
        assert np.max(np.abs(got - want)) < 1e-9
    assert (SXX_STOWED - syy(L0)) > 0.0 > (SXX_STOWED - syy(HB))


def test_c1_stable_only_before_c3(results: dict[str, sps2000.OrderResult]) -> None:
    assert step_summary(results["sps2000-c1-c2-c3"], "C1").share_stable == 1.0
    assert step_summary(results["sps2000-c1-c3-c2"], "C1").share_stable == 1.0
    assert step_summary(results["sps2000-c3-c1-c2"], "C1").share_stable == 0.0


def test_c3_leaves_lagrange_at_the_hand_length_unless_the_frame_is_open(
        results: dict[str, sps2000.OrderResult]) -> None:
    want = (L_STAR - L0) / (HB - L0)  # share of C3 (constant speed) before l reaches l*
    assert 0.1 < want < 0.25
    for name in ("sps2000-c1-c3-c2", "sps2000-c3-c1-c2"):
        st = step_summary(results[name], "C3")
        assert abs(st.share_lagrange - want) < 2e-3, name
        assert st.share_stable >= st.share_lagrange
    # on the closed triangle the longerons' y-spread never catches up with its x-spread
    st = step_summary(results["sps2000-c1-c2-c3"], "C3")
    assert st.share_stable == 1.0 and st.share_lagrange == 1.0


def test_c2_is_the_same_once_c1_and_c3_are_done(results: dict[str, sps2000.OrderResult]) -> None:
    for key in ("C2a", "C2b"):
        a = step_summary(results["sps2000-c1-c3-c2"], key)
        b = step_summary(results["sps2000-c3-c1-c2"], key)
        assert a.share_stable == pytest.approx(b.share_stable, abs=1e-12)
        assert a.min_margin == pytest.approx(b.min_margin, abs=1e-12)


def test_opening_keeps_pitch_positive_and_k_yaw_goes_to_one(
        results: dict[str, sps2000.OrderResult]) -> None:
    r = results["sps2000-c1-c2-c3"]
    a = r.analysis.assessment
    sel = step_samples(r, "C2a")
    assert np.all(a.k_pitch[sel] > 0.0)
    assert a.k_pitch[sel[-1]] < 0.1 < a.k_pitch[sel[0]]  # the Λ is nearly as wide as tall
    assert a.k_yaw[sel[-1]] > 0.99  # a nearly planar frame in the x-z plane


def test_order_ranking_and_recommendation(results: dict[str, sps2000.OrderResult]) -> None:
    one, two, three = (results[n] for n in sps2000.ORDERS)
    total = one.analysis.sequence.t_end_s
    d_c1 = (A - L0) / 0.1
    d_c3 = (HB - L0) / 0.05
    # order 1 is stable throughout; order 2 loses at least the hand-predicted part of C3;
    # order 3 loses that and the whole of C1 as well
    assert one.share_stable == 1.0 and one.worst_margin > 0.0
    c3_loss = (1 - (L_STAR - L0) / (HB - L0)) * d_c3 / total
    assert 1.0 - two.share_lagrange >= c3_loss - 1e-3
    assert 1.0 - three.share_lagrange >= c3_loss + d_c1 / total - 1e-3
    assert one.share_stable > two.share_stable > three.share_stable
    assert one.share_lagrange > two.share_lagrange > three.share_lagrange
    assert sps2000.recommended(list(results.values())).name == "sps2000-c1-c2-c3"


def test_recommended_breaks_a_tie_on_the_least_negative_worst_margin(
        results: dict[str, sps2000.OrderResult]) -> None:
    rs = [dataclasses.replace(r, share_stable=0.5) for r in results.values()]
    best = max(rs, key=lambda r: r.worst_margin)
    assert sps2000.recommended(rs).name == best.name == "sps2000-c1-c2-c3"


def test_reported_numbers(results: dict[str, sps2000.OrderResult]) -> None:
    """The numbers quoted in docs/sps2000.md (printed by bench/sps2000_report.py)."""
    got = {n: (round(r.share_stable, 4), round(r.share_lagrange, 4), f"{r.worst_margin:.3g}")
           for n, r in results.items()}
    assert got == {
        "sps2000-c1-c2-c3": (1.0, 1.0, "0.0366"),
        "sps2000-c1-c3-c2": (0.9665, 0.9665, "-0.865"),
        "sps2000-c3-c1-c2": (0.4691, 0.4671, "-0.865"),
    }


# -- the final-configuration rule (paper Fig. 3) ------------------------------------------------


def hand_critical_ratio(p: sps2000.Sps2000Params) -> float:
    """Total length / height where Sxx = Syy for the finished prism stretched to length L,
    from the documented masses. Every N-S dimension scales with L (21 rib frames L/20 apart,
    the antenna over 40 % of the length): Sxx = αL + β, Syy = γL³ + δL²."""
    a, lam, w = p.side_m, p.truss_linear_density_kg_m, p.antenna_width_m
    share_ant = p.antenna_half_bays / p.flights  # antenna length / total length
    n = p.flights
    frames = 2 * n + 1
    m_frame = 3 * lam * a
    arr_per_m = 2 * p.array_areal_density_kg_m2 * a
    lon_per_m = 3 * lam
    ant_per_m = p.antenna_areal_density_kg_m2 * w * share_ant
    # in-plane x second moments per unit mass: a face spread uniformly a²/12, the three
    # corners a²/6, the antenna w²/12; the hub sits at x = y = 0 and counts in neither
    alpha = arr_per_m * a**2 / 12 + lon_per_m * a**2 / 6 + ant_per_m * w**2 / 12
    beta = frames * m_frame * a**2 / 12
    # N-S: uniform parts L²/12, the antenna (share·L)²/12, frames at k·L/(2n), k = -n…n
    gamma = (arr_per_m + lon_per_m) / 12 + ant_per_m * share_ant**2 / 12
    delta = m_frame * 2 * sum((k / (2 * n)) ** 2 for k in range(1, n + 1))
    roots = np.roots([gamma, delta, -alpha, -beta])
    real = [r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0]
    assert len(real) == 1
    return float(real[0]) / p.height_m


def uniform_estimate_ratio(p: sps2000.Sps2000Params, length_m: float) -> float:
    """PHYSICS.md §9 uniform-prism estimate: k_yaw ≈ (s − L²/12)/(s + L²/12) = 0 at
    L = sqrt(12 s), s = section's in-plane x second moment per unit mass at ``length_m``."""
    comps = sps2000.final_structure(length_m, p)
    m, _, sm = cg_second_moments(comps)
    return math.sqrt(12.0 * sm[0, 0] / m) / p.height_m


def test_final_structure_k_values_match_hand_moments() -> None:
    _, _, sm = cg_second_moments(sps2000.final_structure(300.0))
    kr, kp, ky = hand_k(sm)
    a = sps2000.final_assessment(300.0)
    assert abs(a.k_roll[0] - kr) < 1e-9 and abs(a.k_pitch[0] - kp) < 1e-9
    assert abs(a.k_yaw[0] - ky) < 1e-9
    assert a.region[0] == stability.Region.LAGRANGE
    assert kp > 0.0 and ky > 0.0


def test_critical_ratio_changes_the_sign_of_the_margin(critical: sps2000.CriticalLength) -> None:
    assert critical.ratio is not None and critical.length_m is not None
    below = sps2000.final_assessment((critical.ratio - 1e-6) * H)
    above = sps2000.final_assessment((critical.ratio + 1e-6) * H)
    assert below.margin[0] > 0.0 > above.margin[0]
    assert below.region[0] == stability.Region.LAGRANGE
    assert critical.modes_beyond == ["roll_yaw_divergent"]
    assert critical.pitch_stable_everywhere and critical.stable_at_short_length
    assert critical.k_yaw_zero_ratio == pytest.approx(critical.ratio, abs=1e-8)


def test_critical_ratio_matches_the_hand_closed_form(critical: sps2000.CriticalLength) -> None:
    assert critical.ratio == pytest.approx(hand_critical_ratio(P), rel=1e-8)
    assert critical.ratio == pytest.approx(1.1355, abs=1e-4)
    # longer than the paper's rule (length ≤ height) allows: see docs/sps2000.md
    assert critical.ratio > 1.0


def test_uniform_estimate_holds_only_for_a_uniform_section(
        critical: sps2000.CriticalLength) -> None:
    # the preset's antenna spans 40 % of the length: the uniform estimate is far too low
    assert critical.ratio is not None
    assert uniform_estimate_ratio(P, critical.ratio * H) < 0.85 * critical.ratio
    # with the antenna along the whole length the section is uniform but for the discrete
    # ribs and the hub, and §9's estimate is within 1 %
    full = dataclasses.replace(P, antenna_half_bays=P.flights)
    got = sps2000.critical_length_ratio(full)
    assert got.ratio is not None
    assert got.ratio == pytest.approx(hand_critical_ratio(full), rel=1e-8)
    assert got.ratio == pytest.approx(uniform_estimate_ratio(full, got.ratio * H), rel=0.01)


def test_pitch_stable_at_every_swept_length(critical: sps2000.CriticalLength) -> None:
    sw = critical.sweep
    assert sw is not None
    assert np.all(sw.k_pitch > 0.0)
    assert np.all(np.diff(sw.k_yaw) < 0.0)  # the roll-yaw ratios fall as the length grows


def test_params_are_validated() -> None:
    bad: list[dict[str, Any]] = [
        {"height_m": 0.0}, {"half_bay_m": -1.0}, {"flights": 0}, {"hub_mass_kg": -1.0},
        {"antenna_width_m": 400.0}, {"stowed_length_m": 20.0}, {"antenna_half_bays": 11},
    ]
    for change in bad:
        with pytest.raises(ValueError):
            dataclasses.replace(P, **change)
    with pytest.raises(ValueError):
        sps2000.base_body_steps(("C1", "C1", "C3"), P)
    no_hub = sps2000.plan(("C1", "C2", "C3"), dataclasses.replace(P, hub_mass_kg=0.0))
    assert all(c.id != "hub" for c in no_hub.components)
