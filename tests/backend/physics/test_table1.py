"""The Table 1 calculator against closed forms of simple structures."""

import math
from datetime import datetime

import numpy as np
import pytest
from orbitwright.physics.disturbances import solar_pressure, table1
from orbitwright.physics.disturbances import surfaces as sf
from orbitwright.physics.environment import earth_orientation as eo
from orbitwright.physics.environment import eclipse
from orbitwright.physics.environment import sun as sun_mod

from tests.backend.physics.helpers import OMEGA_1000_KM as OMEGA
from tests.backend.physics.helpers import R_E

INERTIA = np.diag([1.0e8, 1.2e8, 0.5e8])  # PHYSICS.md §8
P = 4.5e-6
R_1000 = R_E + 1000e3
JD = eo.julian_date(datetime(2024, 6, 20, 20, 51))  # June solstice


def _orbit_through_the_sun() -> table1.OrbitGeometry:
    """The orbit whose plane holds the Sun at the epoch (inclination δ☉, node α☉ − 90°);
    the structure starts at local noon (u = 90°)."""
    s = sun_mod.sun_direction_eci(JD)
    ra, dec = math.atan2(s[1], s[0]), math.asin(s[2])
    return table1.OrbitGeometry(1000e3, dec, ra - math.pi / 2, math.pi / 2)


def test_gravity_gradient_restoring_torque_at_1_degree_is_eqs_3_and_4() -> None:
    gg = table1.gravity_gradient_restoring_n_m(INERTIA, OMEGA, math.radians(1.0))
    s2 = math.sin(math.radians(2.0))
    assert gg[0] == pytest.approx(1.5 * OMEGA**2 * (1.2e8 - 0.5e8) * s2, rel=1e-12)
    assert gg[1] == pytest.approx(1.5 * OMEGA**2 * (1.0e8 - 0.5e8) * s2, rel=1e-12)
    assert gg[2] == 0.0
    # Table 1's linear form 3Ω²(Ix − Iz)θ to within the sin 2θ / 2θ factor
    assert gg[1] == pytest.approx(3 * OMEGA**2 * 0.5e8 * math.radians(1.0), rel=1e-3)


def test_offset_absorbing_plate_in_sunlight_all_orbit() -> None:
    # a two-sided black plate facing along-track, 20 m toward nadir from the CG, the Sun in
    # the orbit plane, no eclipse: F = −P A |s_x| ŝ, pitch torque T_y = d·F_x = −d P A |s_x| s_x
    d, area = 20.0, 100.0
    plate = sf.plate([0.0, 0.0, d], [1.0, 0.0, 0.0], area, sf.MATERIALS["absorber"])
    env = table1.Environment(JD, eclipse="none", atmosphere="none")
    tab = table1.disturbance_table(INERTIA, [0.0, 0.0, 0.0], plate, _orbit_through_the_sun(),
                                   env, samples=360)
    lv = tab.levels["solar_pressure"]
    assert lv.peak_n_m[1] == pytest.approx(d * P * area, rel=1e-3)
    assert lv.mean_n_m[1] == pytest.approx(0.0, abs=1e-6 * d * P * area)
    # first harmonic of −|sin φ| sin φ: 8/(3π)
    assert lv.pitch_first_harmonic_n_m == pytest.approx(8 / (3 * math.pi) * d * P * area,
                                                        rel=1e-3)
    # the Sun drifts 0.07° off the plane over the orbit: roll and yaw stay negligible
    assert np.allclose(tab.torques_n_m["solar_pressure"][:, [0, 2]], 0.0, atol=1e-4 * d * P * area)
    assert tab.eclipse_fraction == 0.0
    # eq. (26) under that harmonic, k_pitch = 0.41667
    want = (lv.pitch_first_harmonic_n_m / 1.2e8) / (OMEGA**2 * (3 * 0.5e8 / 1.2e8 - 1))
    assert tab.forced_pitch_amplitude_rad == pytest.approx(abs(want), rel=1e-3)
    assert not tab.resonance_warning


def test_shadow_removes_the_force_for_the_eclipse_fraction() -> None:
    plate = sf.plate([0.0, 0.0, 20.0], [0.0, 0.0, 1.0], 100.0, sf.MATERIALS["absorber"])
    orbit = _orbit_through_the_sun()
    for model in ("cylindrical", "conical"):
        env = table1.Environment(JD, eclipse=model, atmosphere="none")
        tab = table1.disturbance_table(INERTIA, [0.0, 0.0, 0.0], plate, orbit, env,
                                       samples=720)
        assert tab.eclipse_fraction == pytest.approx(math.asin(R_E / R_1000) / math.pi,
                                                     abs=3e-3)
        f = tab.torques_n_m["solar_pressure"]
        assert np.all(f[tab.lit_fraction == 0.0] == 0.0)
    sun = sun_mod.sun_position_eci(JD)
    assert tab.eclipse_fraction == pytest.approx(
        eclipse.shadow_fraction("conical", R_1000, orbit.inclination_rad, orbit.raan_rad, sun),
        abs=3e-3)


def test_residual_dipole_in_the_tilted_dipole_of_an_equatorial_orbit_is_eq_29() -> None:
    mz = 1000.0
    env = table1.Environment(JD, eclipse="none", atmosphere="none",
                             residual_dipole_a_m2=(0.0, 0.0, mz))
    plate = sf.plate([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 1.0, sf.MATERIALS["absorber"])
    tab = table1.disturbance_table(INERTIA, [0.0, 0.0, 0.0], plate,
                                   table1.OrbitGeometry(1000e3), env, samples=360)
    b = 3.0e-5 * (R_E / R_1000) ** 3
    delta = math.radians(11.4)
    lv = tab.levels["magnetic_residual"]
    # T = B M_z [cos δ, sin δ sin η, 0]; the orbit lies in the J2000 equator, 0.13° from the
    # Earth's equator of date, so the tilt seen from the orbit is 11.4° ± 0.13°: sin δ ± 1.2 %
    assert lv.mean_n_m[0] == pytest.approx(b * mz * math.cos(delta), rel=1e-3)
    assert lv.peak_n_m[1] == pytest.approx(b * mz * math.sin(delta), rel=0.015)
    assert lv.peak_n_m[2] == pytest.approx(0.0, abs=1e-12)
    assert tab.paper_law_dipole_a_m2 == pytest.approx(
        tab.pitch_first_harmonic_n_m / np.max(np.abs(tab.field_t[:, 0])))


def test_drag_on_an_offset_plate_in_an_equatorial_orbit() -> None:
    # flow exactly along x at (Ω − ω⊕) r: T_y = d·F_x = −d ½ ρ v² C_D A
    d, area = 30.0, 200.0
    plate = sf.plate([0.0, 0.0, d], [1.0, 0.0, 0.0], area, sf.MATERIALS["solar_cell"])
    env = table1.Environment(JD, eclipse="none", atmosphere="nrlmsis")
    tab = table1.disturbance_table(INERTIA, [0.0, 0.0, 0.0], plate,
                                   table1.OrbitGeometry(1000e3), env, samples=90)
    v = (OMEGA - eo.EARTH_ROTATION_RAD_S) * R_1000
    want = -d * 0.5 * tab.density_kg_m3 * v**2 * 2.2 * area
    assert np.allclose(tab.torques_n_m["aerodynamic"][:, 1], want, rtol=1e-9)
    assert np.all(tab.density_kg_m3 > 1e-16) and np.all(tab.density_kg_m3 < 1e-13)


def test_control_required_where_a_disturbance_exceeds_gg_and_the_resonance_flag() -> None:
    big = sf.plate([0.0, 0.0, 100.0], [1.0, 0.0, 0.0], 1.0e5, sf.MATERIALS["absorber"])
    near = np.diag([1.0e8, 1.2e8, 1.0e8 - 0.34 * 1.2e8])  # k_pitch = 0.34
    env = table1.Environment(JD, eclipse="none", atmosphere="none")
    tab = table1.disturbance_table(near, [0.0, 0.0, 0.0], big, _orbit_through_the_sun(), env)
    assert tab.k_pitch == pytest.approx(0.34)
    assert tab.resonance_warning and tab.amplification == pytest.approx(50.0)
    assert tab.exceeds_gravity_gradient["solar_pressure"]
    assert not tab.exceeds_gravity_gradient["magnetic_residual"]  # no residual dipole


def test_bad_inputs_are_refused() -> None:
    plate = sf.plate([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 1.0, sf.MATERIALS["absorber"])
    env = table1.Environment(JD)
    orbit = table1.OrbitGeometry(1000e3)
    with pytest.raises(ValueError, match="samples"):
        table1.disturbance_table(INERTIA, [0, 0, 0], plate, orbit, env, samples=4)
    with pytest.raises(ValueError, match="deviation"):
        table1.disturbance_table(INERTIA, [0, 0, 0], plate, orbit, env, deviation_rad=2.0)
    with pytest.raises(ValueError, match="atmosphere"):
        table1.disturbance_table(INERTIA, [0, 0, 0], plate, orbit,
                                 table1.Environment(JD, atmosphere="jacchia"))


def test_the_ratio_to_the_gg_torque_compares_roll_and_pitch_only() -> None:
    from orbitwright.physics.disturbances.table1 import ratio_to_gravity_gradient

    gg = [2.0, 4.0, 0.0]  # no yaw restoring torque at zero attitude
    assert ratio_to_gravity_gradient([1.0, 1.0, 99.0], gg) == 0.5  # roll 1/2, pitch 1/4
    assert ratio_to_gravity_gradient([-1.0, 6.0, 0.0], gg) == 1.5  # pitch 6/4
    assert ratio_to_gravity_gradient([0.0, 0.0, 5.0], gg) == 0.0


def test_several_structures_at_once_are_each_structure_alone() -> None:
    # the batched table (one evaluation over every element of every structure) gives each
    # structure its own moment about its own CG: the same numbers as one at a time, with an
    # empty structure (no surfaces) among them
    env = table1.Environment(JD, residual_dipole_a_m2=(0.0, 0.0, 500.0))
    orbit = _orbit_through_the_sun()
    a = sf.concatenate([sf.plate([3.0, 0.0, 20.0], [1.0, 0.0, 0.0], 100.0,
                                 sf.MATERIALS["solar_cell"]),
                        sf.rod([0.0, -5.0, 0.0], [0.0, 5.0, 8.0], 0.3, sf.MATERIALS["truss"])])
    b = sf.box_faces([1.0, 2.0, -4.0], [4.0, 6.0, 2.0], sf.MATERIALS["antenna_panel"])
    structures = [(INERTIA, [0.5, 0.0, 1.0], a), (1.1 * INERTIA, [0.0, 0.0, 0.0], sf.EMPTY),
                  (0.9 * INERTIA, [-1.0, 2.0, 0.0], b)]
    batched = table1.disturbance_tables(structures, orbit, env, samples=90)
    for (inertia, cg, s), tab in zip(structures, batched, strict=True):
        alone = table1.disturbance_table(inertia, cg, s, orbit, env, samples=90)
        assert set(tab.torques_n_m) == set(alone.torques_n_m) == {
            "solar_pressure", "magnetic_residual", "aerodynamic"}
        for name, tq in alone.torques_n_m.items():
            np.testing.assert_allclose(tab.torques_n_m[name], tq, rtol=1e-12, atol=1e-18)
            assert tab.levels[name].pitch_first_harmonic_n_m == pytest.approx(
                alone.levels[name].pitch_first_harmonic_n_m, rel=1e-12, abs=1e-18)
        assert tab.pitch_first_harmonic_n_m == pytest.approx(alone.pitch_first_harmonic_n_m,
                                                             rel=1e-12)
        assert tab.k_pitch == alone.k_pitch
    # and the batched moment is the direct sum over the elements about each CG
    srp = batched[2].torques_n_m["solar_pressure"]
    sun = table1.orbit_samples(orbit, env, 90)
    forces = solar_pressure.forces(b, sun.sun_lvlh, sun.lit_fraction)
    direct = np.cross(b.centroid_m - np.array([-1.0, 2.0, 0.0]), forces).sum(axis=1)
    np.testing.assert_allclose(srp, direct, rtol=1e-12, atol=1e-18)
    assert np.all(batched[1].torques_n_m["solar_pressure"] == 0.0)


@pytest.mark.parametrize("samples", [180, 360])
def test_the_tables_density_from_nrlmsis_4_degrees_apart_is_nrlmsis_at_every_instant(
        samples: int) -> None:
    from orbitwright.physics.environment import along_orbit as ao

    orbit, env = table1.OrbitGeometry(1000e3, 0.5, 1.0), table1.Environment(JD)
    t = np.arange(samples) * orbit.period_s / samples
    full = ao.sample(orbit, env, t).density_kg_m3
    table = table1.orbit_samples(orbit, env, samples).density_kg_m3
    assert ao.density_stride(2.0 * math.pi / samples) == samples // 90  # NRLMSIS every 4°
    assert not np.array_equal(table, full)  # splined between the nodes
    assert np.max(np.abs(table / full - 1.0)) < 1e-4  # as the run's table (test_along_orbit)
