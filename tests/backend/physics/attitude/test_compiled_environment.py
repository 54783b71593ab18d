"""The environment's compiled kernels (physics/attitude/compiled/environment.py) against the
Python torque models they stand for, state by state and over whole rigid and kinematic runs
(compiled == Python, as the gravity-gradient kernel is tested in test_compiled.py)."""

from __future__ import annotations

import itertools
import math
from datetime import datetime

import numpy as np
import pytest
from orbitwright.physics import construction as cs
from orbitwright.physics import mass_properties as mp
from orbitwright.physics.attitude import History, Kinematic, Rigid, simulate
from orbitwright.physics.attitude.compiled import load
from orbitwright.physics.attitude.rigid import _Compiled, _Piece, _Segment
from orbitwright.physics.disturbances import surfaces as sf
from orbitwright.physics.disturbances import torque_models as tm
from orbitwright.physics.disturbances.structure import PartSurface, StructureSurfaces
from orbitwright.physics.environment import along_orbit as ao
from orbitwright.physics.environment import earth_orientation as eo
from orbitwright.physics.rotations import dcm_from_quaternion
from orbitwright.physics.torques import GravityGradient, SegmentSpan, TorqueContext, TorqueModel

from tests.backend.physics.helpers import OMEGA_1000_KM as OM
from tests.utils.histories import assert_same_history

PERIOD = 2.0 * math.pi / OM
JD = eo.julian_date(datetime(2025, 3, 20, 9, 0))  # the Sun in the orbit plane


def _sequence() -> cs.ConstructionSequence:
    """A core, a solar array offset from it, a truss rod, a box; then a rest, a move of the
    box and a rest (static and interpolated segments)."""
    return cs.ConstructionSequence(
        {"core": mp.explicit_inertia(2e5, [0.0, 0.0, 0.0], np.diag([4e7, 5e7, 2e7])),
         "array": mp.plate(2e3, [5.0, 30.0, -4.0], [40.0, 20.0],
                           mp.axes_with_normal([0.3, 0.0, 1.0])),
         "truss": mp.Rod(500.0, np.array([-20.0, 0.0, 0.0]), np.array([20.0, 5.0, 10.0])),
         "box": mp.box(1e3, [0.0, -15.0, 3.0], [4.0, 3.0, 2.0])},
        [cs.Step("rest", (cs.Wait(1500.0),)),
         cs.Step("carry", (cs.Move("box", np.array([[0.0, -15.0, 3.0], [0.0, -15.0, 40.0]]),
                                   0.02),)),
         cs.Step("rest again", (cs.Wait(1200.0),))])


def _structure(seq: cs.ConstructionSequence) -> StructureSurfaces:
    return StructureSurfaces(seq, {
        "array": PartSurface("plate", sf.MATERIALS["solar_cell"], (40.0, 20.0)),
        "truss": PartSurface("rod", sf.MATERIALS["truss"], diameter_m=0.5),
        "box": PartSurface("box", sf.MATERIALS["antenna_panel"], (4.0, 3.0, 2.0))}, [1])


def _table(t_end: float) -> ao.Table:
    env = ao.Environment(JD, eclipse="conical", residual_dipole_a_m2=(50.0, -20.0, 800.0))
    return ao.Table(ao.OrbitGeometry(1000e3), env, t_end)


def _models(table: ao.Table, st: StructureSurfaces, law: tm.ControlLaw) -> list[TorqueModel]:
    return [GravityGradient(), tm.SolarPressure(table, st, {}),
            tm.Aerodynamic(table, st, {}), tm.MagneticResidual(table, (50.0, -20.0, 800.0)),
            tm.MagneticControl(table, law, 2.0, 3000.0, 500.0, math.radians(40.0), OM)]


def test_the_table_is_a_spline_through_its_rows_and_its_packed_form_reads_the_same() -> None:
    table = _table(3000.0)
    s = table.samples
    for i in (0, 7, 100):
        assert table.row(float(s.t_s[i]))[4:7] == pytest.approx(s.field_lvlh_t[i].tolist(),
                                                                 rel=1e-12)
    # between rows it is the cubic (not the chord) of a smooth channel: the field along a
    # circular orbit is close to sinusoidal, so the spline beats the straight line by far
    mid = 0.5 * float(s.t_s[50] + s.t_s[51])
    exact = ao.sample(ao.OrbitGeometry(1000e3), ao.Environment(JD, atmosphere="none"),
                      [mid]).field_lvlh_t[0]
    chord = 0.5 * (s.field_lvlh_t[50] + s.field_lvlh_t[51])
    spline = np.array(table.row(mid)[4:7])
    assert np.abs(spline - exact).max() < 1e-3 * np.abs(chord - exact).max()
    packed_row = load().env_kernels.packed_row
    p = table.packed(700.0, 900.0)
    for t in np.linspace(700.0, 900.0, 13):
        row = table.row(float(t))
        for ch in range(ao.CHANNELS):
            assert packed_row(p, 0, float(t), ch) == row[ch]


def test_shadow_boundaries_are_the_breakpoints_of_the_lit_fraction() -> None:
    table = _table(PERIOD)
    cuts = table.breakpoints(0.0, PERIOD)
    assert 2 <= cuts.size <= 8  # entry and exit of the umbra, each through a penumbra
    t = np.linspace(0.0, PERIOD, 20001)
    lit = table.rows(t)[:, 3]
    # between breakpoints the lit fraction is linear: its slope changes only at them
    edges = np.concatenate([[0.0], cuts, [PERIOD]])
    for a, b in itertools.pairwise(edges):
        inside = (t > a + 1e-6) & (t < b - 1e-6)
        slope = np.diff(lit[inside]) / np.diff(t[inside])
        assert np.ptp(slope) <= 1e-9 * max(1.0, float(np.abs(slope).max()))


def test_the_control_windows_edges_are_where_the_lvlh_field_crosses_the_window() -> None:
    table = _table(2 * PERIOD)
    law = tm.MagneticControl(table, "paper_pitch", 1.0, 1.0, 10.0, math.radians(40.0), OM)
    edges = law.breakpoints(0.0, 2 * PERIOD)
    assert 6 <= edges.size <= 10  # near η = 90° ± 40° and 270° ± 40°, each orbit
    for e in edges:
        assert law.inside_window(e - 1e-3)[0] != law.inside_window(e + 1e-3)[0]
    t = np.linspace(1.0, 2 * PERIOD - 1.0, 4001)
    flips = np.flatnonzero(np.diff(law.inside_window(t).astype(int)))
    assert flips.size == edges.size
    assert tm.MagneticControl(table, "cross_product", 1.0, 1.0, 10.0).breakpoints(
        0.0, 2 * PERIOD).size == 0


@pytest.mark.parametrize("law", ["paper_pitch", "cross_product"])
def test_every_kernel_is_its_python_model_at_random_states(law: tm.ControlLaw) -> None:
    seq = _sequence()
    st = _structure(seq)
    table = _table(seq.t_end_s)
    engine = load()
    conf = seq.evaluate(0, 100.0)
    cg, inertia = conf.cg_m[0], conf.inertia_kg_m2[0]
    rng = np.random.default_rng(11)
    for window_open in (True, False):
        t_mid = 700.0
        span = SegmentSpan(t_mid - 300.0, t_mid + 300.0, 0, 0.0, True, cg)
        for model in _models(table, st, law)[1:]:
            seg = model.for_segment(span)  # type: ignore[attr-defined]
            if isinstance(seg, tm.MagneticControl):
                seg = tm._SegmentControl(**{**seg.__dict__, "window_state": window_open})
            kernel = seg.compiled_torque()
            kinds = np.array([kernel.kernel], dtype=np.int64)
            kparams = np.asarray(kernel.params, dtype=float)[None]
            for _ in range(6):
                t = float(rng.uniform(span.t0_s, span.t1_s))
                c = dcm_from_quaternion(rng.normal(size=4))
                w = rng.normal(size=3) * 1e-3
                ctx = TorqueContext(OM, OM * t, inertia, float(conf.mass_kg[0]), cg, 0, t)
                ref = seg.torque(t, c, w, ctx)
                six = inertia.reshape(9)[[0, 4, 8, 1, 2, 5]]
                out, _ = engine.loads(kinds, kparams, np.array([t]), c.reshape(1, 9),
                                      w[None], six[None], OM, False)
                scale = max(float(np.abs(ref).max()), 1e-30)
                assert np.abs(out[0, 0] - ref).max() <= 1e-12 * scale, (model.name, t)


def _run(model: Rigid | Kinematic, table: ao.Table, st: StructureSurfaces,
         law: tm.ControlLaw, t_end: float) -> History:
    return simulate(model, orbit_rate_rad_s=OM, t_end_s=t_end, sample_s=60.0,
                    initial_angles_rad=[0.05, -0.1, 0.03], initial_rates_rad_s=[0.0, 2e-4, 0.0],
                    torques=_models(table, st, law))


@pytest.mark.parametrize("law", ["paper_pitch", "cross_product"])
def test_a_rigid_run_with_every_disturbance_and_control_is_the_python_run(law: tm.ControlLaw
                                                                           ) -> None:
    seq = _sequence()
    st = _structure(seq)
    table = _table(1.5 * PERIOD)
    fast = _run(Rigid.frozen(seq), table, st, law, 1.5 * PERIOD)
    ref = _run(Rigid(sequence=seq, compiled=False), table, st, law, 1.5 * PERIOD)
    # the torques agree to rounding, not bit for bit (sums in another order), so a step may
    # be accepted in one and rejected in the other: the two take slightly different paths,
    # each within the integrator's tolerance (rtol 1e-10 a step), and agree to 1e-8 (a wrong
    # kernel term would show at 1e-6 or more); the counts agree within 10 %
    assert_same_history(fast, ref, rtol=1e-8, same_steps=False)
    assert abs(fast.rhs_evaluations - ref.rhs_evaluations) <= 0.1 * ref.rhs_evaluations
    assert len(fast.segments_s) > 4  # cut at the shadow and (paper's law) window edges
    for name in ("solar_pressure", "aerodynamic", "magnetic_residual", "control"):
        assert np.abs(fast.torques_n_m[name]).max() > 0.0, name


def test_a_kinematic_run_with_every_disturbance_and_control_is_the_python_run() -> None:
    seq = _sequence()
    st = _structure(seq)
    t_end = seq.t_end_s + 600.0
    table = _table(t_end)
    fast = _run(Kinematic(seq), table, st, "paper_pitch", t_end)
    ref = _run(Kinematic(seq, compiled=False), table, st, "paper_pitch", t_end)
    assert_same_history(fast, ref, rtol=1e-8, same_steps=False)
    assert abs(fast.rhs_evaluations - ref.rhs_evaluations) <= 0.1 * ref.rhs_evaluations


def test_segments_compile_where_parts_move_without_turning_and_not_where_they_turn() -> None:
    seq = _sequence()
    st = _structure(seq)
    table = _table(seq.t_end_s)
    models = _models(table, st, "paper_pitch")
    run = Kinematic(seq).start(t_end_s=seq.t_end_s, orbit_rate_rad_s=OM,
                               angles_rad=np.zeros(3), rates_rad_s=np.zeros(3), torques=models)
    pieces = [it for it in run.items if isinstance(it, _Piece)]
    assert {p.kind for p in pieces} == {"static", "fit"}
    for p in pieces:  # the box moves: its faces' first moments are fitted in time
        assert isinstance(_Segment(p, seq, OM, models).integrate, _Compiled), p
    # the fitted first moments give the Python torque inside a moving segment
    moving = next(p for p in pieces if p.kind == "fit")
    span = SegmentSpan(moving.t0, moving.t1, moving.step_index, moving.step_start_s, False,
                       np.zeros(3))
    srp = models[1].for_segment(span)  # type: ignore[attr-defined]
    kernel = srp.compiled_torque()
    engine = load()
    rng = np.random.default_rng(5)
    for t in np.linspace(moving.t0, moving.t1, 7):
        tau = float(t) - moving.step_start_s
        conf = seq.evaluate(moving.step_index, tau)
        c = dcm_from_quaternion(rng.normal(size=4))
        ctx = TorqueContext(OM, OM * t, conf.inertia_kg_m2[0], float(conf.mass_kg[0]),
                            conf.cg_m[0], moving.step_index, tau)
        ref = models[1].torque(float(t), c, np.zeros(3), ctx)  # type: ignore[attr-defined]
        out, _ = engine.loads(np.array([kernel.kernel]), np.asarray(kernel.params)[None],
                              np.array([float(t)]), c.reshape(1, 9), np.zeros((1, 3)),
                              np.zeros((1, 6)), OM, False)
        assert np.abs(out[0, 0] - ref).max() <= 1e-10 * np.abs(ref).max()
    # a structure with no surfaces yet (its first steps) compiles too: no surface torque
    bare = [tm.SolarPressure(table, StructureSurfaces(seq, {}, [1]), {})]
    for p in pieces:
        assert isinstance(_Segment(p, seq, OM, bare).integrate, _Compiled), p
    # a part with surfaces that turns changes its normals: that segment stays on Python
    turning = cs.ConstructionSequence(
        {"core": mp.explicit_inertia(2e5, [0.0, 0.0, 0.0], np.diag([4e7, 5e7, 2e7])),
         "box": mp.box(1e3, [0.0, -15.0, 3.0], [4.0, 3.0, 2.0])},
        [cs.Step("slew", (cs.Rotate("box", np.array([0.0, 0.0, 1.0]), np.array([0.0, -15.0,
                                    3.0]), math.radians(30.0), math.radians(0.1)),))])
    st2 = StructureSurfaces(turning, {"box": PartSurface(
        "box", sf.MATERIALS["antenna_panel"], (4.0, 3.0, 2.0))}, [0])
    srp2 = tm.SolarPressure(_table(turning.t_end_s + 100.0), st2, {})
    run2 = Kinematic(turning).start(t_end_s=turning.t_end_s, orbit_rate_rad_s=OM,
                                    angles_rad=np.zeros(3), rates_rad_s=np.zeros(3),
                                    torques=[srp2])
    fits = [it for it in run2.items if isinstance(it, _Piece) and it.kind == "fit"]
    assert fits
    for p in fits:
        assert _Segment(p, turning, OM, [srp2]).integrate is None


def test_a_moving_piece_cut_at_breakpoints_shares_one_moment_fit_valid_in_every_cut() -> None:
    seq = _sequence()
    st = _structure(seq)
    table = _table(seq.t_end_s)
    models = _models(table, st, "paper_pitch")
    srp, aero = models[1], models[2]
    moving = next(it for it in Kinematic(seq).start(
        t_end_s=seq.t_end_s, orbit_rate_rad_s=OM, angles_rad=np.zeros(3),
        rates_rad_s=np.zeros(3), torques=models).items
        if isinstance(it, _Piece) and it.kind == "fit")
    whole = moving.whole or (moving.t0, moving.t1)
    cuts = np.linspace(whole[0], whole[1], 4)
    pieces = [moving.split(float(a), float(b)) for a, b in itertools.pairwise(cuts)]
    assert all(p.whole == whole for p in pieces)
    engine = load()
    rng = np.random.default_rng(9)
    kernels = []
    for p in pieces:
        span = SegmentSpan(p.t0, p.t1, p.step_index, p.step_start_s, False, np.zeros(3),
                           p.whole)
        one = srp.for_segment(span)  # type: ignore[attr-defined]
        other = aero.for_segment(span)  # type: ignore[attr-defined]
        kernels.append(one)
        assert one.moments is other.moments  # fitted once for both models
        for t in np.linspace(p.t0, p.t1, 5):  # and it is the Python torque in every cut
            tau = float(t) - p.step_start_s
            conf = seq.evaluate(p.step_index, tau)
            c = dcm_from_quaternion(rng.normal(size=4))
            ctx = TorqueContext(OM, OM * t, conf.inertia_kg_m2[0], float(conf.mass_kg[0]),
                                conf.cg_m[0], p.step_index, tau)
            ref = srp.torque(float(t), c, np.zeros(3), ctx)  # type: ignore[attr-defined]
            k = one.compiled_torque()
            out, _ = engine.loads(np.array([k.kernel]), np.asarray(k.params)[None],
                                  np.array([float(t)]), c.reshape(1, 9), np.zeros((1, 3)),
                                  np.zeros((1, 6)), OM, False)
            assert np.abs(out[0, 0] - ref).max() <= 1e-10 * np.abs(ref).max()
    assert all(k.moments is kernels[0].moments for k in kernels)  # one fit for the piece
