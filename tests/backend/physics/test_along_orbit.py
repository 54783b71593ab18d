"""The environment along a circular orbit (physics/environment/along_orbit.py): one sampling
of every model, and the run's interpolated table."""

import math
from datetime import datetime

import numpy as np
import pytest
from orbitwright.physics.environment import along_orbit as ao
from orbitwright.physics.environment import atmosphere
from orbitwright.physics.environment import earth_orientation as eo
from orbitwright.physics.environment import sun as sun_mod

from tests.backend.physics.helpers import OMEGA_1000_KM as OMEGA
from tests.backend.physics.helpers import R_E

JD = eo.julian_date(datetime(2024, 6, 20, 20, 51))  # June solstice


def _orbit_through_the_sun() -> ao.OrbitGeometry:
    """The orbit whose plane holds the Sun (inclination δ☉, node α☉ − 90°)."""
    s = sun_mod.sun_direction_eci(JD)
    ra, dec = math.atan2(s[1], s[0]), math.asin(s[2])
    return ao.OrbitGeometry(1000e3, dec, ra - math.pi / 2, math.pi / 2)


def test_the_orbit_rate_is_that_of_the_radius() -> None:
    o = ao.OrbitGeometry(1000e3)
    assert o.radius_m == R_E + 1000e3
    assert o.rate_rad_s == pytest.approx(OMEGA, rel=1e-12)


def test_the_sun_in_lvlh_is_a_unit_vector_and_the_structure_starts_at_local_noon() -> None:
    s = ao.sample(_orbit_through_the_sun(), ao.Environment(JD, atmosphere="none"), [0.0])
    assert np.linalg.norm(s.sun_lvlh, axis=-1) == pytest.approx(1.0, abs=1e-12)
    # at u = 90° in the Sun's plane the Sun is at the zenith: −z of LVLH (z is the nadir)
    assert s.sun_lvlh[0] == pytest.approx([0.0, 0.0, -1.0], abs=2e-4)
    assert s.lit_fraction[0] == 1.0 and s.density_kg_m3[0] == 0.0


def test_the_cylindrical_shadow_of_the_table_is_asin_re_over_r_over_pi() -> None:
    period = 2 * math.pi / OMEGA
    t = ao.Table(_orbit_through_the_sun(), ao.Environment(JD, eclipse="cylindrical",
                                                          atmosphere="none"), period)
    lit = t.rows(np.linspace(0.0, period, 20000, endpoint=False))[:, 3]
    expected = math.asin(R_E / (R_E + 1000e3)) / math.pi  # 0.3323
    assert 1.0 - lit.mean() == pytest.approx(expected, abs=2.0 / ao.ROWS_PER_ORBIT)


def test_the_table_holds_the_samples_at_its_rows_and_the_lit_fraction_is_linear_between(
) -> None:
    env = ao.Environment(JD, eclipse="conical", atmosphere="nrlmsis")
    t = ao.Table(ao.OrbitGeometry(1000e3, 0.3, 1.0), env, 3000.0, rows_per_orbit=90)
    s = t.samples
    i = 7
    row = t.row(float(s.t_s[i]))
    assert row[0:3] == pytest.approx(s.sun_lvlh[i].tolist(), rel=1e-12)
    assert row[4:7] == pytest.approx(s.field_lvlh_t[i].tolist(), rel=1e-12)
    assert row[7] == pytest.approx(float(s.density_kg_m3[i]), rel=1e-12)
    assert row[8:11] == pytest.approx(s.wind_lvlh_m_s[i].tolist(), rel=1e-12)
    for j in range(len(s.t_s) - 1):
        mid = t.row(0.5 * float(s.t_s[j] + s.t_s[j + 1]))
        assert mid[3] == pytest.approx(0.5 * float(s.lit_fraction[j] + s.lit_fraction[j + 1]),
                                       abs=1e-12)
    assert t.rows([float(s.t_s[i])])[0] == pytest.approx(row, rel=1e-12)
    # held at the ends
    assert t.row(-5.0) == t.row(0.0) and t.row(1e9) == t.row(3000.0)


def test_the_density_from_every_eighth_row_is_the_density_at_every_row() -> None:
    orbit, env = ao.OrbitGeometry(1000e3, 0.5, 1.0), ao.Environment(JD)
    t = np.arange(721) * orbit.period_s / 720
    full = ao.sample(orbit, env, t).density_kg_m3
    strided = ao.sample(orbit, env, t, density_stride=ao.DENSITY_STRIDE).density_kg_m3
    # NRLMSIS itself is not smoother than a few parts in 1e5 (its uncertainty: ~10 %)
    assert np.max(np.abs(strided / full - 1.0)) < 1e-4


def test_the_wind_is_the_orbital_speed_less_the_air_that_turns_with_the_earth() -> None:
    s = ao.sample(ao.OrbitGeometry(1000e3), ao.Environment(JD, atmosphere="none"), [0.0, 10.0])
    v = OMEGA * (R_E + 1000e3)
    w = eo.EARTH_ROTATION_RAD_S * (R_E + 1000e3)
    # equatorial prograde: along +x of LVLH at v − ω⊕r
    assert s.wind_lvlh_m_s[0] == pytest.approx([v - w, 0.0, 0.0], abs=1e-6)


def test_a_bad_model_name_is_refused() -> None:
    with pytest.raises(ValueError, match="atmosphere"):
        ao.sample(ao.OrbitGeometry(1000e3), ao.Environment(JD, atmosphere="jacchia"), [0.0])
    with pytest.raises(ValueError, match="t_end_s"):
        ao.Table(ao.OrbitGeometry(1000e3), ao.Environment(JD), 0.0)


def test_the_splined_density_holds_across_00_00_ut_where_nrlmsis_jumps() -> None:
    """NRLMSIS (through pymsis) takes the day of the year as a whole number, so the density
    jumps at 00:00 UT; the spline is fitted within each UT day, not through the jump."""
    orbit = ao.OrbitGeometry(1000e3, 0.5, 1.0)
    epoch = eo.julian_date(datetime(2025, 3, 20, 23, 0, 0))  # midnight an hour in
    env = ao.Environment(epoch)
    t = np.arange(1441) * 2.0 * orbit.period_s / 1440  # two orbits, 0.5° apart
    full = ao.sample(orbit, env, t).density_kg_m3
    strided = ao.sample(orbit, env, t, density_stride=ao.DENSITY_STRIDE).density_kg_m3
    assert np.max(np.abs(strided / full - 1.0)) < 1e-4
    # the jump is the model's: the same place 10 ms either side of 00:00 UT
    jd = eo.julian_date(datetime(2025, 3, 21)) + np.array([-0.01, 0.01]) / 86400.0
    r = np.array([[R_E + 1000e3, 0.0, 0.0]] * 2)
    rho = atmosphere.density_kg_m3(jd, r, 150.0, 150.0, 15.0)
    assert abs(rho[1] / rho[0] - 1.0) > 1e-3
