"""Physical constants (PHYSICS.md §1)."""

from typing import Final

MU_EARTH_M3_S2: Final = 3.986004418e14
"""Earth's gravitational parameter, m³/s² (WGS-84 / IERS)."""

R_EARTH_M: Final = 6378.137e3
"""Earth's equatorial radius, m (WGS-84)."""
