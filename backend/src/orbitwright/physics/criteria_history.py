r"""The histories the rows of Table 2 read (:mod:`orbitwright.physics.criteria`), and what
is computed on them before a row judges it.

``History``
    A sampled construction history: times, steps, inertia, relative angular momentum and the
    stability assessment of every instant (PHYSICS.md §3).
``Simulated``
    A simulation of the plan: the axis deviation from LVLH and the deviation of the principal
    axes (paper §III.C), with how it was run.
``exact_worst_margin``
    The smallest stability margin independent of the sampling (Brent on the smooth pieces).
``pitch_inertia_changes``
    ΔI of every step, the relative change of the pitch moment (paper §III.B, PHYSICS.md §5).
``base_rotation_rad``
    The base rotation of a step's moving parts, :math:`-\int \mathbf I^{-1}\mathbf h\,dt`
    (paper Fig. 13).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from orbitwright.physics.stability import Assessment


@dataclass(frozen=True)
class Timeline:
    """Sample times (s) and the step each sample lies in (-1: the structure at t = 0): what a
    construction history and a simulation of it have in common."""

    t_s: NDArray[np.float64]
    step_index: NDArray[np.int64]


@dataclass(frozen=True)
class History(Timeline):
    """What the rows read of a sampled construction history (SI, radians)."""

    inertia_kg_m2: NDArray[np.float64]
    relative_momentum_kg_m2_s: NDArray[np.float64]
    assessment: Assessment


@dataclass(frozen=True)
class Simulated(Timeline):
    """What the rows read of a simulation of the plan (perturbed; the model is in
    ``description``)."""

    axis_deviation_rad: NDArray[np.float64]
    principal_deviation_rad: NDArray[np.float64]
    """Largest angle between a principal axis and the LVLH axis of its name (the motion about
    the new principal axes, Table 2 row 5)."""
    description: str
    """How it was run, for the sentences (model, perturbation, length)."""


def at(h: History, i: int) -> tuple[int, float]:
    return int(h.step_index[i]), float(h.t_s[i])


def exact_worst_margin(margin_at: Callable[[int, float], float], h: History,
                       durations_s: NDArray[np.float64], starts_s: NDArray[np.float64]
                       ) -> tuple[float, int, float]:
    """The smallest stability margin over the history, independent of the sampling.

    Every local minimum of the sampled margin within a step (a sample no higher than its
    neighbours) brackets a minimum of the smooth margin between those neighbours; it is
    refined by bounded Brent (``scipy.optimize.minimize_scalar``) on ``margin_at(step,
    tau_s)``. A bracket is refined only when the minimum could lie there: when its sample less
    the larger step to a neighbour is below the best margin found so far (between two samples a
    smooth margin dips below them by less than that). Returns ``(margin, step, t_s)``.
    """
    from scipy.optimize import minimize_scalar

    m = h.assessment.margin
    best = int(np.argmin(m))
    out = (float(m[best]), int(h.step_index[best]), float(h.t_s[best]))
    candidates: list[tuple[float, int, float, float]] = []
    for k in np.unique(h.step_index[h.step_index >= 0]).tolist():
        sel = np.flatnonzero(h.step_index == k)
        ms = m[sel]
        if len(sel) < 3 or durations_s[k] <= 0.0 or float(np.ptp(ms)) == 0.0:
            continue  # nothing in the step changes the margin: its samples are exact
        tau = h.t_s[sel] - starts_s[k]
        for j in range(len(sel)):
            left = ms[j - 1] if j > 0 else np.inf
            right = ms[j + 1] if j + 1 < len(sel) else np.inf
            if not (ms[j] <= left and ms[j] <= right and (ms[j] < left or ms[j] < right)):
                continue  # not a local minimum (a plateau is refined at its ends)
            rise = max(d for d in (left - ms[j], right - ms[j]) if np.isfinite(d))
            candidates.append((float(ms[j] - rise), k, float(tau[max(j - 1, 0)]),
                               float(tau[min(j + 1, len(sel) - 1)])))
    for low, k, a, b in sorted(candidates):
        if low >= out[0]:
            break
        res = minimize_scalar(lambda x, k=k: margin_at(k, float(x)), bounds=(a, b),
                              method="bounded", options={"xatol": 1e-9 * float(durations_s[k])})
        if float(res.fun) < out[0]:
            out = (float(res.fun), k, float(starts_s[k] + float(res.x)))
    return out


def pitch_inertia_changes(h: History) -> dict[int, float]:
    """ΔI of every step: the relative change of the pitch moment (about the orbit normal)
    from its start to its end, ``I_y(end)/I_y(start) - 1`` (paper §III.B; PHYSICS.md §5: a
    shrinking inertia turns faster than the orbit, a forward drift)."""
    iy = h.assessment.principal_moments_kg_m2[:, 1]
    out: dict[int, float] = {}
    for k in np.unique(h.step_index[h.step_index >= 0]).tolist():
        sel = np.flatnonzero(h.step_index == k)
        out[k] = float(iy[sel[-1]] / iy[sel[0]] - 1.0)
    return out


Evaluate = Callable[[int, NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64]]]
"""``(step, tau_s) -> (inertia (n, 3, 3), relative momentum h (n, 3))`` at step-local times."""


def base_rotation_rad(evaluate: Evaluate, h: History, starts_s: NDArray[np.float64]
                      ) -> NDArray[np.float64]:
    r"""Per step, the rotation the base body takes to keep the total angular momentum
    (paper Fig. 13, no external torque over the motion):
    :math:`\Delta\boldsymbol\theta = -\int \mathbf I^{-1}\mathbf h\,dt`, by the midpoint
    rule on the step's sampled intervals (exact for a constant :math:`\mathbf I^{-1}\mathbf h`:
    a slew at constant rate; a midpoint never falls on the instant a motion stops, where
    :math:`\mathbf h` jumps to zero). Returns ``(steps, 3)``."""
    steps = np.unique(h.step_index[h.step_index >= 0])
    size = int(steps.max()) + 1 if steps.size else 0
    out = np.zeros((size, 3))
    for k in steps.tolist():
        sel = np.flatnonzero(h.step_index == k)
        if len(sel) < 2 or not np.any(h.relative_momentum_kg_m2_s[sel]):
            continue
        tau = h.t_s[sel] - starts_s[k]
        inertia, mom = evaluate(k, 0.5 * (tau[1:] + tau[:-1]))
        rate = -np.linalg.solve(inertia, mom[..., None])[..., 0]
        out[k] = np.sum(rate * np.diff(tau)[:, None], axis=0)
    return out
