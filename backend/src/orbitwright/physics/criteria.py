r"""The static construction criteria of the paper's Table 2, judged on a sampled history.

Rows judged here (the dynamic rows need the simulation engine):

``moir_stable``
    *Mass distribution*: "MOIR should stay in the stable region" (paper §II.A, Figs. 2-3, 5).
    Judged on the signed stability margin
    (:func:`orbitwright.physics.stability.stability_margin`): the stability condition closest
    to failing, e.g. min(k_pitch, k_yaw) in the Lagrange region.
``initial_offset``
    *Initial condition*: "offset should be within 90 deg" (paper §II.B). The offset is that of
    the principal axes (about which the body librates, §III.C) from LVLH at t = 0.
``initial_rate``
    *Initial condition*: "initial rate should be within the limit" (paper eqs. 11-12). Pitch uses
    the exact bound with the initial pitch angle (PHYSICS.md §4); roll and yaw the paper's
    estimates, which neglect roll-yaw coupling.

Statuses: ``pass``, ``warn`` (on a boundary within :data:`BOUNDARY_BAND`, or in the DeBra-Delp
region, which energy dissipation destabilises - PHYSICS.md §3), ``fail``.

The rows of the verdict table (:class:`Row`, one function per row of Table 2 and the two
warnings, docs/criteria.md) read the histories of :mod:`orbitwright.physics.criteria_history`
(the sampled construction and the simulations) and what is computed there on them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from orbitwright.physics.criteria_history import (
    History,
    Simulated,
    at,
    pitch_inertia_changes,
)
from orbitwright.physics.rotations import dcm_from_euler321, euler321_from_dcm
from orbitwright.physics.stability import (
    OFFSET_LIMIT_DEG,
    Assessment,
    Region,
    offset_within_limit,
    pitch_rate_bound_rad_s,
)

Status = Literal["pass", "warn", "fail"]

BOUNDARY_BAND = 1e-6
"""Half-width of the band about a stability boundary (in units of the margin, a dimensionless
inertia ratio) inside which the MOIR is reported as *on the boundary* (warn) instead of
flipping between pass and fail on round-off, and counted as not stable in the share of time
stable. A uniform equilateral prism sits exactly on the pitch boundary (PHYSICS.md §3)."""


@dataclass(frozen=True)
class Verdict:
    """One criterion judged over a history."""

    criterion: str
    title: str
    status: Status
    value: float
    limit: float
    unit: str
    sample_index: int
    explanation: str


def verdict_json(verdict: Verdict, t_s: NDArray[np.float64], step_index: NDArray[np.int64]
                 ) -> dict[str, Any]:
    """A verdict as the API reports it: its fields, and for its sample the step and the time
    ``t_s`` (the history's sample times and step indices; -1 is the structure at t = 0)."""
    i = verdict.sample_index
    return {"criterion": verdict.criterion, "title": verdict.title, "status": verdict.status,
            "value": verdict.value, "limit": verdict.limit, "unit": verdict.unit,
            "step_index": int(step_index[i]), "t_s": float(t_s[i]),
            "explanation": verdict.explanation}


def on_boundary(margin: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which margins lie on a stability boundary: within :data:`BOUNDARY_BAND` of zero."""
    return np.asarray(np.abs(margin) <= BOUNDARY_BAND)


_STATUSES: tuple[Status, Status, Status] = ("pass", "warn", "fail")


def _instant_codes(assessment: Assessment) -> NDArray[np.int64]:
    """0 pass, 1 warn, 2 fail per instant: fail below ``-BOUNDARY_BAND``, warn on a boundary
    (:func:`on_boundary`) or in the DeBra-Delp region, pass otherwise."""
    m = assessment.margin
    warn = on_boundary(m) | (assessment.region == Region.DEBRA_DELP)
    return np.asarray(np.where(m < -BOUNDARY_BAND, 2, np.where(warn, 1, 0)), dtype=np.int64)


def moir_stable(assessment: Assessment) -> Verdict:
    """Table 2, row 1: the MOIR stays in the stable region at every sampled instant; the
    history's status is its worst instant's (:func:`instant_status`)."""
    margin = assessment.margin
    worst = int(np.argmin(margin))
    low = float(margin[worst])
    status = _STATUSES[int(np.max(_instant_codes(assessment)))]
    if status == "fail":
        why = (f"MOIR leaves the stable region (margin {low:.4g}); paper §II.A, Fig. 2, "
               "Table 2: the MOIR should stay in the stable region.")
    elif bool(on_boundary(margin[worst])):
        why = (f"MOIR touches a stability boundary (margin {low:.3g}, within ±"
               f"{BOUNDARY_BAND:g}): neutral, decided by the mass distribution; paper §II.A.")
    elif status == "warn":
        worst = int(np.argmax(assessment.region == Region.DEBRA_DELP))
        why = ("MOIR enters the DeBra-Delp region: stable only without energy dissipation, "
               "and the paper asks every structure to carry a damper (§III.E).")
    else:
        why = (f"MOIR stays in the Lagrange region, smallest margin {low:.4g} "
               "(min of k_pitch, k_yaw); paper §II.A, Fig. 2.")
    return Verdict("moir_stable", "MOIR stays in the stable region", status, low, 0.0,
                   "inertia ratio", worst, why)


def libration_offset_rad(assessment: Assessment, angles_rad: NDArray[np.float64],
                         sample: int = 0) -> NDArray[np.float64]:
    r"""Attitude of the principal axes relative to LVLH, ``[roll, pitch, yaw]``.

    With :math:`C_{BL}` the initial attitude and :math:`V` the principal axes in structure
    coordinates, the principal frame's attitude is :math:`C_{PL} = V^T C_{BL}`.
    """
    c_bl = dcm_from_euler321(angles_rad)
    v = assessment.principal_axes[sample]
    return np.asarray(euler321_from_dcm(v.T @ c_bl))


def initial_offset(assessment: Assessment, angles_rad: NDArray[np.float64]) -> Verdict:
    """Table 2, row 2: the initial offset from the libration centre is under 90° on every axis
    (:func:`orbitwright.physics.stability.offset_within_limit`)."""
    signed = libration_offset_rad(assessment, angles_rad)
    off = np.abs(signed)
    axis = int(np.argmax(off))
    value = math.degrees(float(off[axis]))
    name = ("roll", "pitch", "yaw")[axis]
    status: Status = "pass" if offset_within_limit(signed) else "fail"
    why = (f"largest initial offset of the principal axes from LVLH is {value:.3g}° in {name}; "
           f"GG restores only offsets under {OFFSET_LIMIT_DEG:g}° (paper §II.B).")
    return Verdict("initial_offset", f"Initial offset within {OFFSET_LIMIT_DEG:g}°", status,
                   value, OFFSET_LIMIT_DEG, "deg", 0, why)


def initial_rate_limits_rad_s(assessment: Assessment, angles_rad: NDArray[np.float64],
                              orbit_rate_rad_s: float) -> NDArray[np.float64]:
    """Limits ``[roll, pitch, yaw]`` of the initial rates (relative to LVLH) at t = 0: pitch
    the exact bound with the initial pitch angle
    (:func:`orbitwright.physics.stability.pitch_rate_bound_rad_s`, PHYSICS.md §4), roll and
    yaw the estimates of paper eq. (12) (:attr:`Assessment.rate_limits_rad_s`)."""
    lim = assessment.rate_limits_rad_s[0].copy()
    lim[1] = float(pitch_rate_bound_rad_s(assessment.k_pitch[0], angles_rad[1], orbit_rate_rad_s))
    return np.asarray(lim)


def rate_ratios(rates_rad_s: NDArray[np.float64], limits_rad_s: NDArray[np.float64]
                ) -> NDArray[np.float64]:
    """``|rate| / limit`` per axis: 0 for no rate, ∞ for a rate against a zero limit; an
    initial rate is within its limit when its ratio is under 1."""
    rates = np.abs(np.asarray(rates_rad_s, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(np.where(rates == 0.0, 0.0, rates / limits_rad_s))


def initial_rate(assessment: Assessment, angles_rad: NDArray[np.float64],
                 rates_rad_s: NDArray[np.float64], orbit_rate_rad_s: float) -> Verdict:
    """Table 2, row 3: each initial rate (relative to LVLH) is within its limit at t = 0
    (:func:`initial_rate_limits_rad_s`, :func:`rate_ratios`)."""
    lim = initial_rate_limits_rad_s(assessment, angles_rad, orbit_rate_rad_s)
    rates = np.abs(np.asarray(rates_rad_s, dtype=float))
    ratio = rate_ratios(rates, lim)
    axis = int(np.argmax(ratio)) if np.any(ratio > 0.0) else 1  # no rate: report pitch
    name = ("roll", "pitch", "yaw")[axis]
    value, limit = math.degrees(float(rates[axis])), math.degrees(float(lim[axis]))
    status: Status = "pass" if ratio[axis] < 1.0 else "fail"
    source = ("exact bound Ω√(3k_pitch)|cos θ₀| (PHYSICS.md §4, paper eq. 11)" if axis == 1
              else "paper eq. (12) estimate, which neglects roll-yaw coupling")
    why = (f"initial {name} rate {value:.4g} deg/s against its limit {limit:.4g} deg/s, "
           f"{source}.")
    return Verdict("initial_rate", "Initial rate within its limit", status, value, limit,
                   "deg/s", 0, why)


def share_stable(t_s: NDArray[np.float64], step_index: NDArray[np.int64],
                 margin: NDArray[np.float64]) -> tuple[float, dict[int, float]]:
    """Share of the duration spent in a stable region, overall and per step.

    An instant counts as stable when its margin exceeds :data:`BOUNDARY_BAND` (an instant on
    a boundary is neutral, not stable). Between consecutive samples of one step the margin is
    interpolated linearly, so a crossing is placed where it passes the band. A step of zero
    duration counts by its one sample (in the per-step share only).
    """
    t = np.asarray(t_s, dtype=float)
    k = np.asarray(step_index)
    m = np.asarray(margin, dtype=float) - BOUNDARY_BAND
    steps = np.unique(k[k >= 0])
    # intervals between consecutive samples of the same step
    same = (k[1:] == k[:-1]) & (k[1:] >= 0)
    dt = np.where(same, np.diff(t), 0.0)
    m0, m1 = m[:-1], m[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = np.where(m0 != m1, m0 / (m0 - m1), 0.0)
    frac = np.where((m0 > 0) & (m1 > 0), 1.0,
                    np.where((m0 <= 0) & (m1 <= 0), 0.0, np.where(m0 > 0, cross, 1.0 - cross)))
    owner = np.where(same, k[1:], -1)
    size = int(steps.max()) + 1 if steps.size else 0
    dur = np.bincount(owner[same], weights=dt[same], minlength=size)
    stable = np.bincount(owner[same], weights=(frac * dt)[same], minlength=size)
    first_sample = np.searchsorted(k, steps, side="left")  # samples are in step order
    per_step: dict[int, float] = {}
    for s, i in zip(steps.tolist(), first_sample.tolist(), strict=True):
        per_step[s] = float(stable[s] / dur[s]) if dur[s] > 0.0 else float(m[i] > 0.0)
    total = float(dur.sum())
    overall = float(stable.sum() / total) if total > 0.0 else float(np.mean(m > 0.0))
    return overall, per_step


EXCURSION_WARN_DEG = 60.0
"""Attitude excursion above which a simulated history is flagged (warn) before it reaches
the 90° at which gravity gradient no longer restores it."""


def attitude_excursion(axis_deviation_rad: NDArray[np.float64]) -> Verdict:
    r"""Table 2, rows *magnitude change of MOI* and *speed of MOI change*, judged on a simulated
    history: "change of speed should be controlled so that GG can be restored before attitude
    exceeds 90 deg" (paper §III.B-C).

    The excursion is the largest angle between a body axis and the LVLH axis of the same name,
    :math:`\arccos\min_i C_{ii}`; it passes 90° when the structure tumbles. *warn* above
    :data:`EXCURSION_WARN_DEG`, *fail* at 90°.
    """
    dev = np.degrees(np.asarray(axis_deviation_rad, dtype=float))
    worst = int(np.argmax(dev))
    value = float(dev[worst])
    status: Status
    if value >= 90.0:
        status = "fail"
        why = (f"the attitude leaves LVLH by {value:.1f}°, past the 90° beyond which gravity "
               "gradient no longer restores it: the structure tumbles (paper §III.B, Table 2: "
               "control the speed of the MOI change).")
    elif value >= EXCURSION_WARN_DEG:
        status = "warn"
        why = (f"the attitude leaves LVLH by up to {value:.1f}°, within "
               f"{90.0 - value:.0f}° of the 90° limit (paper §III.B, Table 2).")
    else:
        status = "pass"
        why = (f"the attitude stays within {value:.1f}° of LVLH, under the 90° limit "
               "(paper §III.B, Table 2).")
    return Verdict("attitude_excursion", "Attitude restored before it exceeds 90°", status,
                   value, 90.0, "deg", worst, why)


def instant_status(assessment: Assessment) -> list[Status]:
    """Pass / warn / fail of every sampled instant, by the rule of :func:`moir_stable`: fail
    below ``-BOUNDARY_BAND``, warn on a boundary (within the band) or in the DeBra-Delp region,
    pass otherwise. For the timeline of a plan."""
    return [_STATUSES[c] for c in _instant_codes(assessment).tolist()]


# == the verdict table: one row per row of Table 2 (issue 13) ==================================

RowStatus = Literal["pass", "warn", "fail", "not_judged"]
Evidence = Literal["static", "simulated", "both", "none"]

RUN_THE_ASSESSMENT = ("not yet judged: no simulation of this plan version exists; run the "
                      "assessment (POST /api/v1/assess) to judge it")


@dataclass(frozen=True)
class Limits:
    """The limits the rows are judged against (a plan may set its own: ``plan.limits``).
    Defaults and their sources: docs/criteria.md."""

    margin: float = 0.0
    """Row 1: smallest stability margin allowed (paper §II.A: the MOIR stays in the region)."""
    offset_deg: float = OFFSET_LIMIT_DEG
    """Row 2: largest initial offset of the principal axes (paper §II.B)."""
    energy_ratio: float = 1.0
    """Rows 2-3: share of the energy gap to the lowest saddle an initial state may use (1:
    the guaranteed bound itself; smaller is a safety factor)."""
    excursion_deg: float = 90.0
    """Rows 4-6: the simulated attitude excursion (paper §III.B: before attitude exceeds 90°)."""
    excursion_warn_deg: float = EXCURSION_WARN_DEG
    """Rows 4-6: excursion from which a simulated history is a warning."""
    principal_axis_shift_deg: float = 10.0
    """Row 5: largest offset of the principal axes from the structure axes (project choice)."""
    base_rotation_deg: float = 5.0
    """Row 7: largest base rotation a moving part may cause (project choice; paper: 'change
    must be comparatively small')."""
    resonance_amplification: float = 10.0
    """Forced-resonance warning: the amplification 1/|3k_pitch - 1| of paper eq. (26) from
    which it fires."""


@dataclass(frozen=True)
class Row:
    """One row of the verdict table (:meth:`json` is the shape the API and the advice use)."""

    id: str
    row: int
    """Row of the paper's Table 2 (1-9); the two warnings carry the row they qualify (forced
    resonance 9, Kelvin-Tait-Chetaev 8)."""
    title: str
    status: RowStatus
    value: float | None
    limit: float | None
    unit: str
    worst_step: int | None
    worst_t_s: float | None
    evidence: Evidence
    why: str
    cite: str

    def json(self) -> dict[str, Any]:
        return {"id": self.id, "row": self.row, "title": self.title, "status": self.status,
                "value": self.value, "limit": self.limit, "unit": self.unit,
                "worst_step": self.worst_step, "worst_t_s": self.worst_t_s,
                "evidence": self.evidence, "why": self.why, "cite": self.cite}


_ORDER: dict[RowStatus, int] = {"pass": 0, "warn": 1, "not_judged": 2, "fail": 3}


def combine(statuses: list[RowStatus]) -> RowStatus:
    """The plan's verdict: *fail* if a row fails, else *not_judged* if a row is not judged
    (never a pass for what was not judged), else *warn* if a row warns, else *pass*."""
    return max(statuses, key=lambda s: _ORDER[s], default="not_judged")


def mass_distribution(h: History, worst_margin: float, worst_step: int, worst_t_s: float,
                      lim: Limits) -> Row:
    """Row 1: the exact worst stability margin (:func:`exact_worst_margin`) against
    ``lim.margin``; a DeBra-Delp instant warns (PHYSICS.md §3), a margin within
    :data:`BOUNDARY_BAND` of the limit warns."""
    dd = h.assessment.region == Region.DEBRA_DELP
    status: RowStatus
    if worst_margin < lim.margin - BOUNDARY_BAND:
        status, why = "fail", (f"the MOIR leaves the stable region (worst margin "
                               f"{worst_margin:.6g} < {lim.margin:g}): the GG torque no longer "
                               "restores the attitude.")
    elif abs(worst_margin - lim.margin) <= BOUNDARY_BAND:
        status, why = "warn", (f"the MOIR touches the boundary (worst margin {worst_margin:.3g}"
                               "): neutral, decided by the mass distribution.")
    elif bool(np.any(dd)):
        status, why = "warn", ("the MOIR enters the DeBra-Delp region, stable only without "
                               "energy dissipation (paper §III.E asks for a damper).")
        i = int(np.argmax(dd))
        worst_step, worst_t_s = at(h, i)
    else:
        status, why = "pass", (f"the MOIR stays in the Lagrange region; worst margin "
                               f"{worst_margin:.6g} (min of k_pitch, k_yaw), found exactly.")
    return Row("mass_distribution", 1, "MOIR stays in the stable region", status,
               worst_margin, lim.margin, "inertia ratio", worst_step, worst_t_s, "static",
               why, "paper §II.A, Figs. 2-3, Table 2 row 1")


def _energy_context(assessment: Assessment, angles_rad: NDArray[np.float64],
                    rates_rad_s: NDArray[np.float64], rate_rad_s: float) -> tuple[float, float]:
    """(ratio of the offset alone, ratio of offset and rate) at t = 0 in principal axes."""
    from orbitwright.physics.stability import energy_ratio

    v = assessment.principal_axes[0]
    c_pl = v.T @ dcm_from_euler321(angles_rad)
    moments = assessment.principal_moments_kg_m2[0]
    w_p = v.T @ np.asarray(rates_rad_s, dtype=float)
    return (float(energy_ratio(moments, c_pl, np.zeros(3), rate_rad_s)),
            float(energy_ratio(moments, c_pl, w_p, rate_rad_s)))


def _planar_pitch(angles_rad: NDArray[np.float64], rates_rad_s: NDArray[np.float64]) -> bool:
    a, w = np.asarray(angles_rad, float), np.asarray(rates_rad_s, float)
    return bool(a[0] == 0.0 and a[2] == 0.0 and w[0] == 0.0 and w[2] == 0.0)


def _simulated_tumble(sim: Simulated | None, lim: Limits) -> tuple[bool, float, int] | None:
    if sim is None:
        return None
    dev = np.degrees(sim.axis_deviation_rad)
    i = int(np.argmax(dev))
    return bool(dev[i] >= lim.excursion_deg), float(dev[i]), i


def initial_offset_row(assessment: Assessment, angles_rad: NDArray[np.float64],
                       rate_rad_s: float, lim: Limits, sim: Simulated | None) -> Row:
    """Row 2: the offset of the principal axes from LVLH at t = 0. *fail* at ``offset_deg``
    (the 90° rule) or when the simulation tumbles; in the Lagrange region *pass* when the
    offset's potential alone is below the lowest saddle (:func:`orbitwright.physics.stability.
    energy_ratio`: no tumble from rest), else *warn*; in the DeBra-Delp region there is no
    energy bound: judged by simulation only."""
    signed = libration_offset_rad(assessment, angles_rad)
    off = np.degrees(np.abs(signed))
    axis = int(np.argmax(off))
    value = float(off[axis])
    name = ("roll", "pitch", "yaw")[axis]
    ratio, _ = _energy_context(assessment, angles_rad, np.zeros(3), rate_rad_s)
    tumble = _simulated_tumble(sim, lim)
    evidence: Evidence = "static" if sim is None else "both"
    status: RowStatus
    if value >= lim.offset_deg:
        status = "fail"
        why = f"the initial {name} offset {value:.3g}° is past {lim.offset_deg:g}°."
    elif tumble is not None and tumble[0]:
        status = "fail"
        why = (f"the simulation from this offset ({sim.description if sim else ''}) passes "
               f"{lim.excursion_deg:g}° ({tumble[1]:.1f}°).")
    elif math.isnan(ratio):
        status = "not_judged" if tumble is None else "pass"
        why = (f"largest offset {value:.3g}° in {name}; the equilibrium is not a minimum of "
               "the effective potential (not the Lagrange region): no energy bound exists, "
               "judged by simulation only; ")
        why += (RUN_THE_ASSESSMENT + "." if tumble is None or sim is None else
                f"the simulation ({sim.description}) stays within {tumble[1]:.1f}°.")
    elif ratio < lim.energy_ratio:
        status = "pass"
        why = (f"largest offset {value:.3g}° in {name}; its potential uses {ratio:.3g} of the "
               "energy gap to the lowest saddle of the effective potential: no tumble is "
               "possible from rest.")
    else:
        status = "warn"
        why = (f"largest offset {value:.3g}° in {name} is under {lim.offset_deg:g}° but its "
               f"potential alone is {ratio:.3g} of the gap to the lowest saddle: no guarantee "
               "that gravity gradient restores it.")
    return Row("initial_offset", 2, "Initial offset within the limit", status, value,
               lim.offset_deg, "deg", -1, 0.0, evidence, why,
               "paper §II.B, Table 2 row 2; energy bound docs/criteria.md")


def initial_rate_row(assessment: Assessment, angles_rad: NDArray[np.float64],
                     rates_rad_s: NDArray[np.float64], rate_rad_s: float, lim: Limits,
                     sim: Simulated | None) -> Row:
    """Row 3: the guaranteed bound. Value: the share of the energy gap to the lowest saddle
    that the initial state (offset and rate) uses. *pass* below ``energy_ratio``; *warn*
    between it and the paper's eq. (11)-(12) estimate; *fail* above the estimate or when the
    simulation tumbles. A planar pitch state (no roll, yaw or their rates) is judged by the
    exact separatrix (PHYSICS.md §4). DeBra-Delp: no energy bound, judged by simulation only."""
    _, ratio = _energy_context(assessment, angles_rad, rates_rad_s, rate_rad_s)
    lim_rad = initial_rate_limits_rad_s(assessment, angles_rad, rate_rad_s)
    over_estimate = bool(np.any(rate_ratios(rates_rad_s, lim_rad) >= 1.0))
    tumble = _simulated_tumble(sim, lim)
    evidence: Evidence = "static" if sim is None else "both"
    title = "Initial rate within the guaranteed bound"
    cite = "paper §II.B, eqs. (11)-(12), Table 2 row 3; PHYSICS.md §§4, 6; docs/criteria.md"
    status: RowStatus
    sim_note = "" if tumble is None else (f" The simulation ({sim.description if sim else ''})"
                                          f" reaches {tumble[1]:.1f}°.")
    if math.isnan(ratio):
        if tumble is None:
            status = "not_judged"
            why = ("the equilibrium is not a minimum of the effective potential (DeBra-Delp or "
                   "unstable region): no energy bound exists; judged by simulation only — "
                   + RUN_THE_ASSESSMENT + ".")
        else:
            status = "fail" if tumble[0] else "warn"
            why = ("no energy bound exists outside the Lagrange region; judged by simulation "
                   "only." + sim_note)
        return Row("initial_rate", 3, title, status, None, lim.energy_ratio,
                   "of the energy gap to the lowest saddle", -1, 0.0,
                   "none" if tumble is None else "simulated", why, cite)
    if _planar_pitch(angles_rad, rates_rad_s) and not over_estimate:
        status = "pass"
        why = ("planar pitch libration inside the exact separatrix "
               "Ω√(3k_pitch)|cos θ₀| (PHYSICS.md §4).")
    elif _planar_pitch(angles_rad, rates_rad_s):
        status = "fail"
        why = "planar pitch libration past the exact separatrix Ω√(3k_pitch)|cos θ₀|."
    elif ratio < lim.energy_ratio:
        status = "pass"
        why = (f"the Jacobi integral of the initial state uses {ratio:.3g} of the energy gap "
               "to the lowest saddle of the effective potential (gravity gradient + "
               "centrifugal): no tumble is possible below it.")
    elif not over_estimate:
        status = "warn"
        why = (f"each rate is within the paper's eq. (12) estimate, but the initial state uses "
               f"{ratio:.3g} of the energy gap to the lowest saddle: a tumble is not excluded "
               "(the estimate neglects roll-yaw coupling).")
    else:
        status = "fail"
        why = (f"a rate is past the paper's eq. (11)-(12) limit and the state uses {ratio:.3g} "
               "of the energy gap to the lowest saddle.")
    if tumble is not None and tumble[0]:
        status = "fail"
    return Row("initial_rate", 3, title, status, ratio, lim.energy_ratio,
               "of the energy gap to the lowest saddle", -1, 0.0, evidence, why + sim_note,
               cite)


def _excursion(sim: Simulated, lim: Limits, mask: NDArray[np.bool_] | None = None,
               deviation: NDArray[np.float64] | None = None
               ) -> tuple[RowStatus, float, int, float]:
    dev = np.degrees(sim.axis_deviation_rad if deviation is None else deviation)
    if mask is not None and np.any(mask):
        dev = np.where(mask, dev, -np.inf)
    i = int(np.argmax(dev))
    v = float(dev[i])
    status: RowStatus = ("fail" if v >= lim.excursion_deg else
                         "warn" if v >= lim.excursion_warn_deg else "pass")
    return status, v, int(sim.step_index[i]), float(sim.t_s[i])


DELTA_I_BAND = 1e-9
"""Relative ΔI below which a step counts as not changing the pitch inertia (round-off)."""


def magnitude_change(h: History, lim: Limits, sim: Simulated | None,
                     pending: str = RUN_THE_ASSESSMENT) -> Row:
    """Row 4: ΔI < 0 flagged (forward drift, paper §III.B); the simulated excursion judged
    against ``excursion_deg`` (warn from ``excursion_warn_deg``). Without a simulation: *warn*
    when a step has ΔI < 0, else *not_judged*; ``pending`` (rows 4-6) says what would judge
    the excursion (default: run the assessment)."""
    d = pitch_inertia_changes(h)
    neg = {k: v for k, v in d.items() if v < -DELTA_I_BAND}
    flag = ""
    if neg:
        k = min(neg, key=lambda s: neg[s])
        flag = (f"{len(neg)} step(s) shrink the pitch inertia (ΔI < 0, forward drift; worst "
                f"step {k}, {100 * neg[k]:.3g} %): careful attention. ")
    cite = "paper §III.B, eq. (23), Table 2 row 4"
    title = "Magnitude change of MOI: attitude restored before 90°"
    if sim is None:
        k0 = min(neg, key=lambda s: neg[s]) if neg else None
        return Row("moi_magnitude_change", 4, title, "warn" if neg else "not_judged",
                   neg[k0] if k0 is not None else None, 0.0, "relative ΔI", k0, None,
                   "static" if neg else "none", flag + "The excursion is " + pending + ".", cite)
    status, v, k, t = _excursion(sim, lim)
    why = (flag + f"the simulation ({sim.description}) leaves LVLH by at most {v:.1f}° "
           f"(limit {lim.excursion_deg:g}°, warning from {lim.excursion_warn_deg:g}°).")
    return Row("moi_magnitude_change", 4, title, status, v, lim.excursion_deg, "deg", k, t,
               "both" if neg else "simulated", why, cite)


def product_of_inertia(h: History, lim: Limits, sim: Simulated | None,
                       pending: str = RUN_THE_ASSESSMENT) -> Row:
    """Row 5: the principal-axis shift (offset of the principal axes from the structure axes,
    the largest angle of the three) at every instant against ``principal_axis_shift_deg``,
    and the simulated motion about the new axes (the principal frame's deviation from LVLH)
    against ``excursion_deg``."""
    off = np.degrees(np.max(np.abs(h.assessment.principal_axis_offset_rad), axis=-1))
    i = int(np.argmax(off))
    shift = float(off[i])
    step, t = at(h, i)
    static_fail = shift > lim.principal_axis_shift_deg
    cite = "paper §III.C, Table 2 row 5"
    title = "Product of inertia: principal-axis shift within the limit"
    why = (f"the principal axes shift up to {shift:.3g}° from the structure axes (limit "
           f"{lim.principal_axis_shift_deg:g}°; a symmetrical configuration is desirable). ")
    if sim is None:
        return Row("product_of_inertia", 5, title, "fail" if static_fail else "not_judged",
                   shift, lim.principal_axis_shift_deg, "deg", step, t, "static",
                   why + "The motion about the new axes is " + pending + ".", cite)
    status, v, k, _ = _excursion(sim, lim, deviation=sim.principal_deviation_rad)
    if static_fail:
        status = "fail"
    return Row("product_of_inertia", 5, title, status, shift, lim.principal_axis_shift_deg,
               "deg", step, t, "both",
               why + f"The simulated motion about the principal axes reaches {v:.1f}° "
               f"(step {k}, limit {lim.excursion_deg:g}°).", cite)


def speed_of_change(h: History, motion_steps: list[int], lim: Limits,
                    sim: Simulated | None, pending: str = RUN_THE_ASSESSMENT) -> Row:
    """Row 6: the excursion the motion steps cause — the largest simulated excursion during
    a step that moves, extends or rotates a part — against ``excursion_deg``."""
    cite = "paper §III.B-D, Fig. 12, Table 2 row 6"
    title = "Speed of MOI change within the limit"
    if not motion_steps:
        return Row("moi_speed", 6, title, "pass", 0.0, lim.excursion_deg, "deg", None, None,
                   "static", "no step moves a part: the MOI changes only by additions.", cite)
    if sim is None:
        return Row("moi_speed", 6, title, "not_judged", None, lim.excursion_deg, "deg", None,
                   None, "none", f"{len(motion_steps)} step(s) move parts; their effect is "
                   + pending + ".", cite)
    mask = np.isin(sim.step_index, np.asarray(motion_steps))
    status, v, k, t = _excursion(sim, lim, mask=mask)
    return Row("moi_speed", 6, title, status, v, lim.excursion_deg, "deg", k, t, "simulated",
               f"during the motion steps the attitude leaves LVLH by at most {v:.1f}° (worst "
               f"step {k}; limit {lim.excursion_deg:g}°); a faster motion gives a larger "
               "deviation.", cite)


def local_momentum(rotation_rad: NDArray[np.float64], lim: Limits) -> Row:
    """Row 7: the largest base rotation a step's moving parts cause (``rotation_rad`` per
    step, :func:`base_rotation_rad`; the angle of the rotation vector) against
    ``base_rotation_deg``."""
    rot = np.degrees(np.linalg.norm(rotation_rad, axis=-1))
    cite = "paper §III.D, Fig. 13, Table 2 row 7"
    title = "Local change of angular momentum comparatively small"
    if rot.size == 0 or not np.any(rot > 0.0):
        return Row("local_momentum", 7, title, "pass", 0.0, lim.base_rotation_deg, "deg", None,
                   None, "static", "no part moves relative to the base: no momentum exchange.",
                   cite)
    k = int(np.argmax(rot))
    v = float(rot[k])
    status: RowStatus = "fail" if v > lim.base_rotation_deg else "pass"
    return Row("local_momentum", 7, title, status, v, lim.base_rotation_deg, "deg", k,
               None, "static",
               f"the parts moving in step {k} turn the base by {v:.3g}° the other way to "
               f"conserve the total momentum (limit {lim.base_rotation_deg:g}°).", cite)


def energy_dissipation(damped_joints: int, lim: Limits, sim: Simulated | None = None,
                       pending: str = RUN_THE_ASSESSMENT) -> Row:
    """Row 8: the plan carries at least one damper (a joint with positive damping), and what
    it does is simulated. Without a damper: *warn* (nothing damps the librations out). With
    one, the row is judged only on ``sim``, a simulation of the model that has the dampers
    (the dynamic model: the kinematic and rigid ones hold every part rigidly attached): its
    peak excursion against ``excursion_deg`` (a damper that does not keep the attitude, as in
    the DeBra-Delp region where dissipation destabilises, PHYSICS.md §3, is no pass). Without
    it: *not_judged*, ``pending`` says what would judge it."""
    title, cite = "An energy dissipator on board", "paper §III.E, Table 2 row 8"
    if damped_joints == 0:
        return Row("energy_dissipation", 8, title, "warn", 0.0, 1.0, "damped joints", None,
                   None, "static", "no joint of the plan carries a damper: nothing damps the "
                   "librations out (add damping to a joint; the dynamic model simulates it).",
                   cite)
    have = f"{damped_joints} joint(s) carry a damper"
    if sim is None:
        return Row("energy_dissipation", 8, title, "not_judged", float(damped_joints), 1.0,
                   "damped joints", None, None, "static",
                   f"{have}; what they do is judged on a simulation of the dynamic model (the "
                   f"only one with the joints' springs and dampers): {pending}.", cite)
    status, v, k, t = _excursion(sim, lim)
    return Row("energy_dissipation", 8, title, status, float(damped_joints), 1.0,
               "damped joints", k, t, "both",
               f"{have}; with them the simulation ({sim.description}) leaves LVLH by at most "
               f"{v:.1f}° (limit {lim.excursion_deg:g}°, warning from "
               f"{lim.excursion_warn_deg:g}°).", cite)


def kelvin_tait_chetaev(h: History) -> Row:
    """Warning (row 8): a DeBra-Delp configuration is made unstable by energy dissipation
    (Kelvin-Tait-Chetaev; PHYSICS.md §3)."""
    dd = h.assessment.region == Region.DEBRA_DELP
    cite = "PHYSICS.md §3 (Kelvin-Tait-Chetaev); paper §III.E"
    title = "Kelvin-Tait-Chetaev: no DeBra-Delp instant with dissipation"
    if not np.any(dd):
        return Row("ktc_warning", 8, title, "pass", 0.0, 0.0, "instants in DeBra-Delp", None,
                   None, "static", "the MOIR never enters the DeBra-Delp region.", cite)
    i = int(np.argmax(dd))
    step, t = at(h, i)
    return Row("ktc_warning", 8, title, "warn", float(np.count_nonzero(dd)), 0.0,
               "instants in DeBra-Delp", step, t, "static",
               "the MOIR enters the DeBra-Delp region: stable only without energy dissipation; "
               "any damper (as the paper asks for) makes it slowly unstable.", cite)


DISTURBANCE_TITLE = "Disturbance below the gravity-gradient torque, or control applied"
DISTURBANCE_CITE = "paper §IV, Table 1, Table 2 row 9"


def disturbance(source: str | None) -> Row:
    """Row 9 not yet judged: ``source`` says why (None: the plan has no environment)."""
    return Row("disturbance", 9, DISTURBANCE_TITLE,
               "not_judged", None, 1.0, "disturbance / GG", None, None, "none",
               "not yet judged: " + (source or "the plan gives no environment, so the solar, "
                                     "magnetic and drag torques of Table 1 cannot be computed "
                                     "for it") + ".",
               DISTURBANCE_CITE)


def disturbance_row(step_index: NDArray[np.int64], t_s: NDArray[np.float64],
                    ratio: NDArray[np.float64], dipole_a_m2: NDArray[np.float64],
                    scope: str, lim: Limits, sim: Simulated, controlled: bool) -> Row:
    """Row 9 judged (paper Table 2: "control torque must be applied when the disturbance
    exceeds GG"). ``ratio`` per configuration (t = 0 and the end of each step: the largest of
    ``table1.DisturbanceTable.ratio_to_gravity_gradient``) says whether control is required;
    ``sim`` is the plan simulated with its disturbances on (and its control, ``controlled``:
    the plan states one), which says whether the attitude holds.

    - a ratio above 1 without a control: *fail* (control required; with the dipole the
      paper's law, eq. 29, needs there);
    - a ratio above 1 with the plan's control: the control's simulated excursion against
      ``excursion_deg`` (warn from ``excursion_warn_deg``): the control is applied, and it is
      sufficient when the simulation shows the attitude held;
    - no ratio above 1: the same simulated excursion (a disturbance below GG can still pump a
      libration, paper eq. 26)."""
    i = int(np.argmax(ratio))
    worst = float(ratio[i])
    k = int(step_index[i])
    where = "at t = 0" if k < 0 else f"at the end of step {k}"
    status, v, _, _ = _excursion(sim, lim)
    held = (f"simulated with them ({sim.description}) the attitude leaves LVLH by at most "
            f"{v:.1f}° (limit {lim.excursion_deg:g}°, warning from {lim.excursion_warn_deg:g}°)")
    if worst > 1.0:
        need = (f"a disturbance reaches {worst:.3g}× the GG restoring torque {where}: control "
                f"torque is required (the paper's law needs at least {dipole_a_m2[i]:.3g} A·m² "
                "to cancel it)")
        if controlled:
            why = f"{need}; the plan's control is applied, and {held}. "
        else:
            status = "fail"
            why = f"{need}, and the plan states none ({held}). "
    else:
        why = (f"every disturbance stays below the GG restoring torque (at most {worst:.3g}× "
               f"it, {where}); {held}. ")
    return Row("disturbance", 9, DISTURBANCE_TITLE, status, worst, 1.0, "disturbance / GG",
               k, float(t_s[i]), "both", why + scope, DISTURBANCE_CITE)


def resonance_build_up_s(k_pitch: float, rate_rad_s: float) -> float:
    r"""Time an orbit-rate pitch disturbance takes to build the forced response of paper
    eq. (26) up from rest: the first peak of the beat of the undamped pitch oscillator
    :math:`\ddot\theta + 3k_{pitch}\Omega^2\theta = (T_0/I_y)\sin\Omega t`, whose response
    from rest :math:`\theta \propto \sin\Omega t - (\Omega/\omega_n)\sin\omega_n t`,
    :math:`\omega_n = \Omega\sqrt{3k_{pitch}}`, has its envelope's first maximum at
    :math:`t = \pi/\lvert\Omega - \omega_n\rvert` (PHYSICS.md §7). Infinite at resonance
    (the response grows for ever) and for a pitch-unstable k_pitch ≤ 0."""
    if not rate_rad_s > 0.0:
        raise ValueError("the orbit rate must be positive")
    if not k_pitch > 0.0:
        return math.inf
    d = abs(1.0 - math.sqrt(3.0 * k_pitch)) * rate_rad_s
    return math.inf if d == 0.0 else math.pi / d


def forced_resonance(h: History, lim: Limits, sim: Simulated | None = None,
                     forcing: str | None = None, rate_rad_s: float | None = None) -> Row:
    """Warning (row 9): the forced pitch amplification 1/|3k_pitch - 1| of paper eq. (26)
    reaches ``resonance_amplification`` at some instant of the Lagrange history.

    ``sim``: a simulation with the orbit-rate disturbances on (``forcing`` names them; orbit
    rate ``rate_rad_s``) through the plan's own timeline, which lasts past the end of the
    history at least :func:`resonance_build_up_s` of the final structure: every
    configuration is then forced for as long as the plan holds it, and the last one until its
    forced response has built up. With it an amplified instant is judged on what the forcing
    does, the simulated excursion from that instant on against ``excursion_deg`` (warn from
    ``excursion_warn_deg``), instead of warned about."""
    kp = h.assessment.k_pitch
    d = np.abs(3.0 * kp - 1.0)
    stable = h.assessment.region == Region.LAGRANGE
    d = np.where(stable, d, np.inf)
    i = int(np.argmin(d))
    amp = float("inf") if d[i] == 0.0 else (0.0 if not np.isfinite(d[i]) else 1.0 / d[i])
    step, t = at(h, i)
    status: RowStatus = "warn" if amp >= lim.resonance_amplification else "pass"
    why = (f"the pitch response to an orbit-rate disturbance is amplified up to {amp:.3g}× "
           f"(k_pitch {float(kp[i]):.4g}; resonance at 1/3)")
    evidence: Evidence = "static"
    if status == "warn" and sim is not None and forcing and rate_rad_s is not None:
        build = resonance_build_up_s(float(kp[-1]), rate_rad_s)
        after = float(sim.t_s[-1]) - float(h.t_s[-1])
        if after >= build:
            status, v, _, _ = _excursion(sim, lim, mask=sim.t_s >= t)
            evidence = "both"
            why += (f"; simulated with the orbit-rate disturbances on ({forcing}) through the "
                    f"plan and {after / 3600.0:.3g} h past its end (the final structure's "
                    f"forced response, k_pitch {float(kp[-1]):.4g}, builds up in "
                    f"{build / 3600.0:.3g} h), the attitude leaves LVLH by at most {v:.1f}° "
                    f"from that instant on (limit {lim.excursion_deg:g}°, warning from "
                    f"{lim.excursion_warn_deg:g}°)")
        else:
            why += ("; the simulation ends before the final structure's forced response "
                    f"builds up ({build / 3600.0:.3g} h), so it does not judge it")
    return Row("forced_resonance", 9, "No forced pitch resonance (k_pitch near 1/3)", status,
               amp, lim.resonance_amplification, "amplification", step, t, evidence,
               why + ".", "paper §IV, eq. (26); PHYSICS.md §7")
