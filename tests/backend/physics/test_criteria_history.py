"""The histories the rows read (physics/criteria_history.py): ΔI per step and the base
rotation against closed forms on synthetic histories."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray
from orbitwright.physics.criteria_history import (
    History,
    at,
    base_rotation_rad,
    pitch_inertia_changes,
)
from orbitwright.physics.stability import assess

from tests.backend.physics.helpers import OMEGA_1000_KM


def _history(iy: NDArray[np.float64], h_y: NDArray[np.float64], t: NDArray[np.float64],
             steps: NDArray[np.int64]) -> History:
    inertia = np.zeros((len(t), 3, 3))
    inertia[:, 0, 0], inertia[:, 1, 1], inertia[:, 2, 2] = 0.8 * iy, iy, 0.3 * iy
    mom = np.zeros((len(t), 3))
    mom[:, 1] = h_y
    return History(t, steps, inertia, mom, assess(inertia, OMEGA_1000_KM))


def test_pitch_inertia_change_per_step_is_end_over_start() -> None:
    t = np.array([0.0, 0.0, 50.0, 100.0, 100.0, 200.0])
    steps = np.array([-1, 0, 0, 0, 1, 1])
    iy = np.array([1e6, 1e6, 1.5e6, 2e6, 2e6, 1.5e6])
    h = _history(iy, np.zeros(6), t, steps)
    d = pitch_inertia_changes(h)
    assert d == {0: pytest.approx(1.0), 1: pytest.approx(-0.25)}
    assert at(h, 3) == (0, 100.0)


def test_base_rotation_of_a_constant_relative_momentum_is_its_closed_form() -> None:
    """Constant I and h over a step of length T: Δθ_y = −h_y T / I_y exactly (midpoint
    rule), whatever the sampling."""
    iy, hy, dur = 2e6, 50.0, 400.0
    for n in (3, 11):
        t = np.linspace(0.0, dur, n)
        h = _history(np.full(n, iy), np.full(n, hy), t, np.zeros(n, dtype=np.int64))

        def evaluate(k: int, tau: NDArray[np.float64], h: History = h
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
            m = len(np.atleast_1d(tau))
            return (np.repeat(h.inertia_kg_m2[:1], m, axis=0),
                    np.repeat(h.relative_momentum_kg_m2_s[:1], m, axis=0))

        rot = base_rotation_rad(evaluate, h, np.array([0.0]))
        assert rot.shape == (1, 3)
        assert rot[0, 1] == pytest.approx(-hy * dur / iy, rel=1e-12)
        assert rot[0, 0] == rot[0, 2] == 0.0
