"""Shared helpers of the physics tests: independent reference computations and hypothesis
strategies. Nothing here calls the code under test."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

MU = 3.986004418e14
"""Earth's gravitational parameter, m³/s² (PHYSICS.md §1), typed in independently."""
R_E = 6378.137e3
"""Earth's equatorial radius, m (PHYSICS.md §1)."""
OMEGA_1000_KM = math.sqrt(MU / (R_E + 1000e3) ** 3)
"""Ω at 1000 km, from Ω = √(μ/r³) written out here."""

PROPERTY = settings(
    max_examples=150,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
"""Settings of every property test: at most 150 examples, no deadline, no example database."""


# -- strategies -----------------------------------------------------------------------------


@st.composite
def physical_moments(draw: st.DrawFn) -> tuple[float, float, float]:
    """Principal moments (Ix, Iy, Iz) of a physical body.

    Built from the three second moments of a mass distribution, a = Σm x², b = Σm y²,
    c = Σm z² ≥ 0: Ix = b + c, Iy = a + c, Iz = a + b, so every physical triple (and only
    those) can be drawn, including the triangle-inequality edge (one second moment zero).
    a, b, c are integers times a power of two, so the sums are exact and the triple obeys the
    triangle inequality exactly in floating point.
    """
    unit = st.integers(min_value=0, max_value=2**30)
    a, b, c = draw(unit), draw(unit), draw(unit)
    scale = 2.0 ** draw(st.integers(min_value=-40, max_value=0))
    ix, iy, iz = (b + c) * scale, (a + c) * scale, (a + b) * scale
    assume(min(ix, iy, iz) > 1e-6 * max(ix, iy, iz))
    return ix, iy, iz


@st.composite
def rotations(draw: st.DrawFn) -> np.ndarray:
    """A rotation matrix (active, proper orthogonal) from a random unit quaternion (scipy)."""
    comp = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
    q = np.array([draw(comp) for _ in range(4)])
    assume(np.linalg.norm(q) > 1e-3)
    return np.asarray(Rotation.from_quat(q / np.linalg.norm(q)).as_matrix())


def vectors(lo: float = -10.0, hi: float = 10.0) -> st.SearchStrategy[np.ndarray]:
    """A 3-vector with components in [lo, hi]."""
    comp = st.floats(min_value=lo, max_value=hi, allow_nan=False)
    return st.tuples(comp, comp, comp).map(lambda t: np.array(t, dtype=float))


# -- independent reference computations ----------------------------------------------------


def ratios(ix: float, iy: float, iz: float) -> tuple[float, float, float]:
    """(k_roll, k_pitch, k_yaw) from the paper's Nomenclature, written out."""
    return (iy - iz) / ix, (ix - iz) / iy, (iy - ix) / iz


def roll_yaw_state_matrix(k_roll: float, k_yaw: float, omega: float) -> np.ndarray:
    """State matrix of paper eqs. (5) and (7), state [φ, ψ, φ', ψ']:

    φ'' = −4Ω²k_r φ + Ω(1 − k_r) ψ',   ψ'' = −Ω²k_y ψ − Ω(1 − k_y) φ'.
    """
    return np.array(
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-4.0 * omega**2 * k_roll, 0.0, 0.0, omega * (1.0 - k_roll)],
            [0.0, -(omega**2) * k_yaw, -omega * (1.0 - k_yaw), 0.0],
        ]
    )


def pitch_state_matrix(k_pitch: float, omega: float) -> np.ndarray:
    """State matrix of paper eq. (6), state [θ, θ']: θ'' = −3Ω²k_p θ."""
    return np.array([[0.0, 1.0], [-3.0 * omega**2 * k_pitch, 0.0]])


def direct_inertia_about_cg(
    masses: list[float], positions: list[np.ndarray], own: list[np.ndarray] | None = None
) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, CG and inertia about the CG by an explicit loop (no Steiner shortcut):
    I = Σ J_i + Σ m_i (|ρ_i|² E − ρ_i ρ_iᵀ), ρ_i from the CG."""
    total = 0.0
    first = np.zeros(3)
    for m, p in zip(masses, positions, strict=True):
        total += m
        first += m * np.asarray(p, dtype=float)
    cg = first / total
    inertia = np.zeros((3, 3))
    for i, (m, p) in enumerate(zip(masses, positions, strict=True)):
        rho = np.asarray(p, dtype=float) - cg
        for r in range(3):
            for c in range(3):
                inertia[r, c] += m * ((rho @ rho) * (r == c) - rho[r] * rho[c])
        if own is not None:
            inertia += own[i]
    return total, cg, inertia


def frame_rotation(axis: int, angle: float) -> np.ndarray:
    """Elementary frame rotation R_i(angle) (Wertz App. E), i = 1, 2, 3 for x, y, z."""
    c, s = math.cos(angle), math.sin(angle)
    if axis == 1:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    if axis == 2:
        return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
