"""Circular orbit rate and period (PHYSICS.md §1, §8)."""

import math

import pytest
from orbitwright.physics.orbit import CircularOrbit, mean_motion_rad_s

from tests.backend.physics.helpers import MU, R_E


def test_rate_at_1000_km_is_the_physics_md_reference_value() -> None:
    omega = CircularOrbit(altitude_m=1000e3).rate_rad_s
    assert omega == pytest.approx(9.9621e-4, rel=1e-4)


def test_rate_is_sqrt_mu_over_r_cubed_with_the_wgs84_constants() -> None:
    r = R_E + 1000e3
    assert CircularOrbit(1000e3).radius_m == pytest.approx(7378.137e3, rel=0, abs=1e-6)
    assert CircularOrbit(1000e3).rate_rad_s == pytest.approx(math.sqrt(MU / r**3), rel=1e-12)


def test_period_at_1000_km_is_105_12_minutes() -> None:
    period_min = CircularOrbit(1000e3).period_s / 60.0
    assert period_min == pytest.approx(105.12, abs=0.005)


def test_geostationary_radius_gives_one_sidereal_day() -> None:
    # Kepler's third law, independent reference: r_GEO = 42 164.17 km, T = 86 164.09 s.
    orbit = CircularOrbit(altitude_m=42164.17e3 - R_E)
    assert orbit.period_s == pytest.approx(86164.09, rel=2e-6)


def test_rate_scales_as_r_to_the_minus_three_halves() -> None:
    r = 7.0e6
    assert mean_motion_rad_s(4.0 * r) == pytest.approx(mean_motion_rad_s(r) / 8.0, rel=1e-13)


def test_explicit_mu_is_used() -> None:
    assert mean_motion_rad_s(2.0, mu_m3_s2=32.0) == pytest.approx(2.0, rel=1e-15)


@pytest.mark.parametrize("radius_m", [0.0, -1.0, -7.0e6, math.nan])
def test_non_positive_or_nan_radius_raises(radius_m: float) -> None:
    with pytest.raises(ValueError, match="radius"):
        mean_motion_rad_s(radius_m)


def test_orbit_below_the_earth_centre_raises_when_its_rate_is_asked() -> None:
    with pytest.raises(ValueError):
        _ = CircularOrbit(altitude_m=-R_E - 1.0).rate_rad_s
