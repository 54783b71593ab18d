"""Circular orbit: mean motion and period (PHYSICS.md §1).

The analysis assumes a circular orbit, so the orbit reference frame (LVLH) turns at the
constant rate Ω about its negative y axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from orbitwright.physics.constants import MU_EARTH_M3_S2, R_EARTH_M


def mean_motion_rad_s(radius_m: float, mu_m3_s2: float = MU_EARTH_M3_S2) -> float:
    r"""Orbital rate of a circular orbit.

    .. math:: \Omega = \sqrt{\mu / r^3}

    Parameters
    ----------
    radius_m
        Orbit radius from the Earth's centre, m (> 0).
    mu_m3_s2
        Gravitational parameter, m³/s².
    """
    if not radius_m > 0.0:
        raise ValueError(f"orbit radius must be positive, got {radius_m!r} m")
    return math.sqrt(mu_m3_s2 / radius_m**3)


@dataclass(frozen=True)
class CircularOrbit:
    """A circular orbit about the Earth.

    Attributes
    ----------
    altitude_m
        Height above the equatorial radius, m.
    inclination_rad
        Inclination of the orbit plane, rad (0 = equatorial, prograde).
    """

    altitude_m: float
    inclination_rad: float = 0.0

    @property
    def radius_m(self) -> float:
        """Orbit radius from the Earth's centre, m."""
        return R_EARTH_M + self.altitude_m

    @property
    def rate_rad_s(self) -> float:
        """Orbital rate Ω, rad/s."""
        return mean_motion_rad_s(self.radius_m)

    @property
    def period_s(self) -> float:
        """Orbital period 2π/Ω, s."""
        return 2.0 * math.pi / self.rate_rad_s
