"""Advice that fixes a failing plan: safe speeds, the best order of reorderable groups of steps
the smallest joint damping and the smallest magnetic-control dipole (seed paper §III.C,
Fig. 12; §III.A, Fig. 5; §III.E, Fig. 14; §IV, eqs. 28-29;
Table 2 rows *speed of MOI change*, *mass distribution*, *energy dissipation*).

Service layer (no FastAPI): every answer comes from simulations of the plan, run here one after
the other; :func:`run_task` is the Dask task the API submits through the job manager
(:class:`orbitwright.jobs.JobManager`), so none of this runs on the server's event loop.

**Safe speed of a motion step** (move, extend, rotate). Every motion of step k has its speed
(or rate) multiplied by one factor f. The peak attitude excursion e(f) (the simulation's own
``attitude_excursion``, :func:`orbitwright.physics.criteria.attitude_excursion`) is taken over
the window from the start of step k to ``settle_orbits`` orbits after its end, the kinematic
model from the plan's initial state plus a seeded :class:`~orbitwright.simulation.Perturbation`
(so that an unstable mode shows). The root of g(u) = e(eᵘ) − limit in u = ln f is bracketed by
steps of ×:data:`BRACKET_STEP` from f = 1 (up to ``max_factor``, down to ``min_factor``) and
refined by :func:`scipy.optimize.brentq` to ``rtol`` in f. The speed reported is the largest
*simulated* factor that kept e ≤ limit (never the interpolated root, which was not run). The
steps are treated in plan order, each with the earlier ones already at min(current, safe)
speed: the combined plan is the one the advice proposes, and it is simulated whole.

**Orders** of named groups of steps (the sweeps' ``order`` parameter,
:func:`orbitwright.sweeps.apply`: the groups take the places their steps hold): every
permutation, at most :data:`MAX_GROUPS` groups (6! = 720 orders), each judged by the worst
stability margin of :func:`orbitwright.analysis.analyze` and the peak excursion of a whole-plan
simulation, ranked: excursion under the limit first, then the larger worst margin, then the
smaller excursion.

**Damping** (dynamic model, plans with joints): every hinge that is not locked gets the same
damper c (N·m·s/rad); the smallest c in [``min_damping``, ``max_damping``] that brings the
whole-plan excursion under the limit, bracketed by ×10 and refined like the speed.

**Magnetic control** (plans with an environment): the smallest dipole limit of the paper's
geomagnetic law (eqs. 28-29; or the cross-product law) that brings the whole-plan excursion
under the limit, searched like the damping (:func:`smallest_dipole`); the law and gains are the
plan's own ``environment.control``, or proposed (:func:`control_gains`). The plan carries the
control, so the assessment simulates exactly what was searched.

Every suggestion carries the new plan and the RFC 6902 JSON patch (``replace`` operations) that
turns the submitted plan, as the API normalises it (``Plan.model_dump(mode="json")``: defaults
filled in), into it.
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import orjson
from pydantic import ValidationError
from scipy.optimize import brentq

from orbitwright import analysis, simulation
from orbitwright.assess import (
    compliant_joints,
    control_of,
    plan_hash,
    torques_of,
    worst_disturbance,
)
from orbitwright.physics import criteria
from orbitwright.physics.construction import SequenceError
from orbitwright.plan import convert
from orbitwright.plan.schema import ExtendAction, MoveAction, Plan, RotateAction
from orbitwright.sweeps import Parameter, SweepError, Target, _target, apply

MAX_GROUPS = 6
"""Most reorderable groups: 6! = 720 orders, each one analysis and one simulation."""
BRACKET_STEP = 4.0
"""Factor between two bracketing speeds (and ten for the damping)."""
MOTIONS = (MoveAction, ExtendAction, RotateAction)
_SPEED_FIELDS = {"move": "speed_m_s", "extend": "speed_m_s", "rotate": "rate_deg_s"}
ControlLaw = Literal["paper_pitch", "cross_product"]
MAX_DIPOLE_A_M2 = 1e9
"""Largest dipole limit searched (the plan schema's bound)."""


class AdviceCancelled(Exception):
    """The job was cancelled between two simulations."""


@dataclass(frozen=True)
class Settings:
    """What the advice searches for and how (picklable: sent to a worker)."""

    limit_deg: float = criteria.EXCURSION_WARN_DEG
    """Excursion a suggestion must stay under (default: the warn threshold of
    :func:`~orbitwright.physics.criteria.attitude_excursion`, 60°, below its 90° fail)."""
    perturbation: simulation.Perturbation = field(default_factory=simulation.Perturbation)
    settle_orbits: float = 2.0
    """Orbits after the end of a step over which its excursion counts (and the plan's runs
    end this long after its last step)."""
    speed_steps: tuple[int, ...] | None = None
    """Steps whose safe speed is searched (None: every step with a motion)."""
    max_factor: float = 100.0
    min_factor: float = 1e-3
    rtol: float = 0.01
    """Relative tolerance of the safe speed factor (and of the damping)."""
    groups: dict[str, list[str]] | None = None
    """Reorderable groups of steps (group → step names), or None."""
    damping: bool = True
    min_damping: float = 1e-3
    max_damping: float = 1e12
    magnetic_control: bool = True
    """Search the smallest magnetic-control dipole (plans with an environment)."""
    control_law: ControlLaw = "paper_pitch"
    """The law proposed to a plan without one (a plan's own law is kept)."""
    min_dipole_a_m2: float = 1e-2
    max_dipole_a_m2: float = MAX_DIPOLE_A_M2


# -- the plan document -------------------------------------------------------------------------


def motion_steps(plan: Plan) -> list[int]:
    """Indices of the steps with at least one move, extend or rotate."""
    return [k for k, st in enumerate(plan.steps) if any(isinstance(a, MOTIONS)
                                                       for a in st.actions)]


def speed_paths(doc: dict[str, Any], step: int) -> list[tuple[str, float]]:
    """JSON pointers (RFC 6901) of the speeds and rates of a step's motions, with their
    values."""
    out = []
    for i, a in enumerate(doc["steps"][step]["actions"]):
        name = _SPEED_FIELDS.get(a.get("kind", ""))
        if name is not None:
            out.append((f"/steps/{step}/actions/{i}/{name}", float(a[name])))
    return out


def set_pointer(doc: dict[str, Any], pointer: str, value: Any) -> None:
    """Set the value at a JSON pointer of the form /key/index/… (no escapes are needed for
    the paths this module writes)."""
    keys = pointer.strip("/").split("/")
    node: Any = doc
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def patch_between(old: Any, new: Any, at: str = "") -> list[dict[str, Any]]:
    """The ``replace`` operations (RFC 6902) that turn ``old`` into ``new``, for documents of
    the same shape (lists of the same length, objects with the same keys); a part whose shape
    differs is replaced whole."""
    if isinstance(old, dict) and isinstance(new, dict) and old.keys() == new.keys():
        return [op for k in old for op in patch_between(old[k], new[k], f"{at}/{k}")]
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        return [op for i, (a, b) in enumerate(zip(old, new, strict=True))
                for op in patch_between(a, b, f"{at}/{i}")]
    if old == new:
        return []
    return [{"op": "replace", "path": at, "value": new}]


def apply_patch(doc: dict[str, Any], patch: list[dict[str, Any]]) -> dict[str, Any]:
    """A copy of ``doc`` with the ``replace`` operations of ``patch`` applied."""
    out = copy.deepcopy(doc)
    for op in patch:
        if op["op"] != "replace":
            raise ValueError(f"only replace operations are supported, got {op['op']!r}")
        set_pointer(out, op["path"], copy.deepcopy(op["value"]))
    return out


def scaled(doc: dict[str, Any], step: int, factor: float) -> dict[str, Any]:
    """The plan document with every speed and rate of ``step`` multiplied by ``factor``."""
    out = copy.deepcopy(doc)
    for pointer, value in speed_paths(doc, step):
        set_pointer(out, pointer, value * factor)
    return out


def truncated(doc: dict[str, Any], step: int) -> dict[str, Any]:
    """The plan document up to and with ``step``: what a step's excursion is judged on (the
    later steps would otherwise move the structure during its settling time)."""
    out = dict(doc)
    out["steps"] = doc["steps"][: step + 1]
    return out


# -- one evaluation ----------------------------------------------------------------------------


@dataclass
class Runner:
    """Runs the simulations of one advice, counting them, with cancel and progress."""

    settings: Settings
    should_stop: Callable[[], bool] | None = None
    simulations: int = 0

    def _check(self) -> None:
        if self.should_stop is not None and self.should_stop():
            raise AdviceCancelled

    def excursion(self, plan: Plan, *, from_step: int | None = None,
                  model: simulation.ModelName = "kinematic") -> tuple[float, float]:
        """Peak excursion (deg) and its time (s) of ``plan`` simulated from t = 0 to
        ``settle_orbits`` after the end of its last step, counted from the start of
        ``from_step`` (default: t = 0)."""
        _, r, t0 = self._run(plan, from_step=from_step, model=model)
        sel = r.t_s >= t0
        v = criteria.attitude_excursion(r.axis_deviation_rad[sel])
        return v.value, float(r.t_s[sel][v.sample_index])

    def peak_dipole(self, plan: Plan, *, model: simulation.ModelName = "kinematic"
                    ) -> tuple[float, float]:
        """Peak excursion (deg) of ``plan`` simulated as :meth:`excursion` does, and the
        largest dipole per axis its control law commanded at the samples (A·m²)."""
        p, r, _ = self._run(plan, model=model)
        dipole = simulation.environment_columns(p, r).get("control_dipole_a_m2")
        peak = 0.0 if dipole is None else float(np.max(np.abs(dipole)))
        return criteria.attitude_excursion(r.axis_deviation_rad).value, peak

    def _run(self, plan: Plan, *, from_step: int | None = None,
             model: simulation.ModelName = "kinematic"
             ) -> tuple[simulation.Prepared, simulation.Result, float]:
        self._check()
        seq = None if model == "dynamic" else convert.sequence(plan)
        orbit = convert.orbit(plan.orbit)
        t_plan = seq.t_end_s if seq is not None else convert.multibody_sequence(plan).t_end_s
        t_end = t_plan + self.settings.settle_orbits * orbit.period_s
        p = simulation.prepare(plan, model=model, torques=torques_of(plan), t_end_s=t_end,
                               sequence=seq, perturbation=self.settings.perturbation,
                               control=control_of(plan))
        r = simulation.run(p, should_stop=self.should_stop, max_segment_s=p.period_s / 8.0)
        self.simulations += 1
        t0 = 0.0 if from_step is None or seq is None else float(seq.step_start_s[from_step])
        return p, r, t0


# -- safe speeds -------------------------------------------------------------------------------


def _search_up(f: Callable[[float], float], lo: float, hi_limit: float, step: float
               ) -> tuple[float, float | None]:
    """From a safe ``lo`` (f(lo) ≤ 0) up by ×step to the first unsafe point, or to the limit:
    (largest safe, first unsafe or None)."""
    x = lo
    while x < hi_limit:
        nxt = min(x * step, hi_limit)
        if f(nxt) > 0.0:
            return x, nxt
        x = nxt
    return x, None


def _search_down(f: Callable[[float], float], hi: float, lo_limit: float, step: float
                 ) -> tuple[float | None, float]:
    """From an unsafe ``hi`` down by ÷step to the first safe point, or to the limit:
    (first safe or None, smallest unsafe)."""
    x = hi
    while x > lo_limit:
        nxt = max(x / step, lo_limit)
        if f(nxt) <= 0.0:
            return nxt, x
        x = nxt
    return None, x


def bracketed_root(g: Callable[[float], float], x0: float, lo_limit: float, hi_limit: float,
                   rtol: float, step: float = BRACKET_STEP
                   ) -> tuple[float | None, float | None, dict[float, float]]:
    """The boundary between the safe (g ≤ 0, below) and unsafe (g > 0, above) sides of a
    positive parameter x that g grows with, searched on ln x: bracketed by ×``step`` from
    ``x0`` within [``lo_limit``, ``hi_limit``], refined by :func:`scipy.optimize.brentq` to
    ``rtol`` (relative, in x).

    Returns (the largest evaluated safe x below the boundary, the smallest evaluated unsafe x
    above it, every evaluation x → g); a side is None when no evaluated x is on it (safe up to
    ``hi_limit``, or unsafe down to ``lo_limit``).
    """
    seen: dict[float, float] = {}

    def ev(x: float) -> float:
        if x not in seen:
            seen[x] = g(x)
        return seen[x]

    safe: float | None
    unsafe: float | None
    if ev(x0) <= 0.0:
        safe, unsafe = _search_up(ev, x0, hi_limit, step)
    else:
        safe, unsafe = _search_down(ev, x0, lo_limit, step)
    if safe is not None and unsafe is not None and unsafe / safe > 1.0 + rtol:
        lo_x, hi_x = safe, unsafe
        lo_u, hi_u = math.log(lo_x), math.log(hi_x)

        def on_log(u: float) -> float:  # the ends as evaluated (exp(log x) may not be x)
            return ev(lo_x if u == lo_u else hi_x if u == hi_u else math.exp(u))

        brentq(on_log, lo_u, hi_u, xtol=math.log1p(rtol) / 2.0, maxiter=60)
        safe = max(x for x, v in seen.items() if v <= 0.0 and x < unsafe)
        unsafe = min(x for x, v in seen.items() if v > 0.0 and x > safe)
    return safe, unsafe, dict(seen)


def _plan(doc: dict[str, Any]) -> Plan:
    return Plan.model_validate(doc)


def _factor_limit(doc: dict[str, Any], step: int, settings: Settings) -> float:
    """The largest speed factor of ``step`` that keeps every speed and rate of the step
    within the schema's bounds (and within ``max_factor``)."""
    from orbitwright.plan.schema import MAX_RATE_DEG_S, MAX_SPEED_M_S

    f = settings.max_factor
    for pointer, value in speed_paths(doc, step):
        top = MAX_RATE_DEG_S if pointer.endswith("rate_deg_s") else MAX_SPEED_M_S
        f = min(f, top / value)
    return f


def safe_speed(runner: Runner, doc: dict[str, Any], step: int) -> dict[str, Any]:
    """The safe speed factor of one motion step of the plan document ``doc`` (see the module
    docstring): a dict with the factor, the excursions on both sides and the simulations."""
    s = runner.settings
    before = runner.simulations

    def g(f: float) -> float:
        e, _ = runner.excursion(_plan(truncated(scaled(doc, step, f), step)), from_step=step)
        return e - s.limit_deg

    lo = max(s.min_factor, 1e-300)
    safe, unsafe, seen = bracketed_root(g, 1.0, lo, _factor_limit(doc, step, s), s.rtol)
    return {
        "factor": safe,
        "unsafe_factor": unsafe,
        "excursion_deg": None if safe is None else seen[safe] + s.limit_deg,
        "unsafe_excursion_deg": None if unsafe is None else seen[unsafe] + s.limit_deg,
        "current_excursion_deg": seen[1.0] + s.limit_deg,
        "evaluations": sorted(([f, v + s.limit_deg] for f, v in seen.items())),
        "simulations": runner.simulations - before,
    }


def _speed_suggestion(doc: dict[str, Any], step: int, found: dict[str, Any],
                      settings: Settings) -> dict[str, Any]:
    name = doc["steps"][step]["name"]
    f, cur = found["factor"], found["current_excursion_deg"]
    lim = settings.limit_deg
    if f is None:
        why = (f"even at {settings.min_factor:g}× its speeds the excursion from the start of "
               f"'{name}' stays above {lim:g}° ({found['unsafe_excursion_deg']:.1f}° there): it "
               "does not come from this step's speed (look at the mass distribution or the "
               "state the earlier steps leave).")
    elif found["unsafe_factor"] is None:
        why = (f"'{name}' keeps the excursion under {lim:g}° up to {f:.4g}× its speeds "
               f"({found['excursion_deg']:.1f}° there; {cur:.1f}° now): its speed is not what "
               "limits the plan (paper §III.C).")
    else:
        verb = "may go" if f >= 1.0 else "must slow to"
        why = (f"'{name}' {verb} {f:.4g}× its speeds: the excursion is "
               f"{found['excursion_deg']:.1f}° there, {found['unsafe_excursion_deg']:.1f}° at "
               f"{found['unsafe_factor']:.4g}× ({cur:.1f}° now; limit {lim:g}°). Slower moves "
               "give gravity gradient time to restore the attitude (paper §III.C, Fig. 12).")
    speeds = [{"path": p, "current": v, "safe": None if f is None else v * f}
              for p, v in speed_paths(doc, step)]
    out: dict[str, Any] = {"kind": "speed", "step": step, "step_name": name, **found,
                           "speeds": speeds, "why": why, "patch": None, "plan": None}
    if f is not None and found["unsafe_factor"] is not None:
        new = scaled(doc, step, f)
        out["patch"], out["plan"] = patch_between(doc, new), new
    return out


# -- orders --------------------------------------------------------------------------------------


def group_target(doc: dict[str, Any], groups: dict[str, list[str]]) -> Target:
    """The sweeps' order target of named groups (the sweeps's
    checks: every step named once, at least two groups), at most :data:`MAX_GROUPS`; an
    :class:`AdviceError` at ``groups`` (or the group) otherwise."""
    if len(groups) > MAX_GROUPS:
        raise AdviceError(("groups",), f"{len(groups)} groups make {math.factorial(len(groups))}"
                          f" orders; at most {MAX_GROUPS} groups "
                          f"({math.factorial(MAX_GROUPS)} orders) are searched")
    try:
        target, _, _ = _target(Parameter(order=groups), doc, 0)
    except SweepError as exc:  # located at ("parameters", 0, "order", …)
        raise AdviceError(("groups", *exc.loc[3:]), exc.message) from None
    return target


def orders(runner: Runner, doc: dict[str, Any], groups: dict[str, list[str]],
           progress: Callable[[float], None] | None = None) -> list[dict[str, Any]]:
    """Every order of the groups, judged and ranked (module docstring)."""
    target = group_target(doc, groups)
    lim = runner.settings.limit_deg
    perms = [list(o) for o in itertools.permutations(groups)]
    rows = []
    for i, order in enumerate(perms):
        new = apply(doc, [target], [order])
        row: dict[str, Any] = {"order": order, "current": order == list(groups)}
        try:
            plan = _plan(new)
            a = analysis.analyze(plan)
            row["worst_margin"] = float(np.min(a.assessment.margin))
            row["excursion_deg"], row["excursion_t_s"] = runner.excursion(plan)
            row["error"] = None
        except (ValidationError, SequenceError, ValueError) as exc:
            row.update(worst_margin=None, excursion_deg=None, excursion_t_s=None,
                       error=str(exc))
        row["passes"] = row["excursion_deg"] is not None and row["excursion_deg"] < lim
        row["patch"] = patch_between(doc, new)
        row["plan"] = new
        rows.append(row)
        if progress is not None:
            progress((i + 1) / len(perms))
    rows.sort(key=lambda r: (r["error"] is not None, not r["passes"],
                             -(r["worst_margin"] if r["worst_margin"] is not None else -math.inf),
                             r["excursion_deg"] if r["excursion_deg"] is not None else math.inf))
    for rank, r in enumerate(rows, 1):
        r["rank"] = rank
    return rows


# -- damping -----------------------------------------------------------------------------------


def hinge_pointers(doc: dict[str, Any]) -> list[tuple[str, str]]:
    """(JSON pointer of a component's joint, 'xyz' letters of its unlocked hinges) for every
    component with a joint, at t = 0 and in add actions."""
    out = []
    where: list[tuple[str, dict[str, Any]]] = [
        (f"/components/{i}", c) for i, c in enumerate(doc["components"])]
    for k, st in enumerate(doc["steps"]):
        for i, a in enumerate(st["actions"]):
            if a.get("kind") == "add":
                where.append((f"/steps/{k}/actions/{i}/component", a["component"]))
    for ptr, c in where:
        j = c.get("joint")
        if j is None:
            continue
        free = "".join(ax for ax, st in zip("xyz", j["stiffness"]["rotation_n_m_rad"],
                                            strict=True) if st is not None)
        if free:
            out.append((f"{ptr}/joint", free))
    return out


def damped(doc: dict[str, Any], c: float) -> dict[str, Any]:
    """The plan document with damper ``c`` (N·m·s/rad) on every unlocked hinge (a locked one
    keeps its value: it does not move)."""
    out = copy.deepcopy(doc)
    for ptr, free in hinge_pointers(doc):
        node: Any = out
        for k in ptr.strip("/").split("/"):
            node = node[int(k)] if isinstance(node, list) else node[k]
        d = node.setdefault("damping", {"translation_n_s_m": 0.0,
                                        "rotation_n_m_s_rad": [0.0, 0.0, 0.0]})
        rot = list(d.get("rotation_n_m_s_rad", [0.0, 0.0, 0.0]))
        for j, ax in enumerate("xyz"):
            if ax in free:
                rot[j] = c
        d["rotation_n_m_s_rad"] = rot
        d.setdefault("translation_n_s_m", 0.0)
    return out


def smallest_damping(runner: Runner, doc: dict[str, Any]) -> dict[str, Any]:
    """The smallest uniform hinge damper that brings the plan's dynamic-model excursion under
    the limit, searched on y = 1/c (the excursion grows with y)."""
    s = runner.settings
    base = {"kind": "damping", "patch": None, "plan": None, "simulations": 0}
    if not hinge_pointers(doc):
        return base | {"applicable": False, "damping_n_m_s_rad": None, "why": (
            "no component has an unlocked hinge: the dynamic model, where a damper acts, "
            "needs parts on compliant joints (paper §III.E); add a joint to judge a damper.")}
    before = runner.simulations
    current, _ = runner.excursion(_plan(doc), model="dynamic")
    if current < s.limit_deg:
        return base | {"applicable": True, "damping_n_m_s_rad": None,
                       "current_excursion_deg": current, "simulations": 1, "why": (
                           f"the dynamic model already stays under {s.limit_deg:g}° "
                           f"({current:.1f}°) with the plan's dampers.")}

    found = smallest_setting(runner, doc, lambda c: damped(doc, c), "dynamic",
                             s.min_damping, s.max_damping, s.min_damping)
    out = base | {"applicable": True, "current_excursion_deg": current,
                  "simulations": runner.simulations - before,
                  "evaluations": found["evaluations"]}
    return _outcome(out, found, "damping_n_m_s_rad", (
        f"even {s.max_damping:g} N·m·s/rad on every hinge leaves the excursion above "
        f"{s.limit_deg:g}°: a damper does not save this plan."), lambda c, e: (
        f"{c:.4g} N·m·s/rad on every unlocked hinge brings the excursion from {current:.1f}° "
        f"to {e:.1f}°, under {s.limit_deg:g}° (paper §III.E, Fig. 14: a structure must carry a "
        "damper)."))


def _outcome(out: dict[str, Any], found: dict[str, Any], key: str, none_why: str,
             found_why: Callable[[float, float], str]) -> dict[str, Any]:
    """A suggestion from :func:`smallest_setting`'s answer: the setting under ``key``, its
    excursion, plan and patch, and the sentence (``found_why(value, excursion)``)."""
    if found["value"] is None:
        return out | {key: None, "why": none_why}
    return out | {key: found["value"], "excursion_deg": found["excursion_deg"],
                  "patch": found["patch"], "plan": found["plan"],
                  "why": found_why(found["value"], found["excursion_deg"])}


def smallest_setting(runner: Runner, doc: dict[str, Any],
                     make: Callable[[float], dict[str, Any]], model: simulation.ModelName,
                     lo: float, hi: float, start: float) -> dict[str, Any]:
    """The smallest x in [``lo``, ``hi``] (a damper, a dipole limit) whose plan ``make(x)``
    keeps the whole-plan excursion under the limit: :func:`bracketed_root` on y = 1/x (the
    excursion grows with y), ×10 brackets from ``start``. Returns ``value`` (the smallest
    simulated safe x, None when even ``hi`` is not), ``excursion_deg`` there, the largest
    simulated unsafe x below it and its excursion (``unsafe_value``,
    ``unsafe_excursion_deg``), ``evaluations`` ([x, excursion] of every run) and the new
    ``plan`` with its ``patch``."""
    lim = runner.settings.limit_deg

    def g(y: float) -> float:
        e, _ = runner.excursion(_plan(make(1.0 / y)), model=model)
        return e - lim

    safe, unsafe, seen = bracketed_root(g, 1.0 / start, 1.0 / hi, 1.0 / lo,
                                        runner.settings.rtol, step=10.0)
    out: dict[str, Any] = {
        "value": None, "excursion_deg": None, "plan": None, "patch": None,
        "unsafe_value": None if unsafe is None else 1.0 / unsafe,
        "unsafe_excursion_deg": None if unsafe is None else seen[unsafe] + lim,
        "highest_excursion_deg": seen[min(seen)] + lim,
        "evaluations": sorted([1.0 / y, v + lim] for y, v in seen.items())}
    if safe is not None:
        new = make(1.0 / safe)
        out |= {"value": 1.0 / safe, "excursion_deg": seen[safe] + lim, "plan": new,
                "patch": patch_between(doc, new)}
    return out


# -- magnetic control --------------------------------------------------------------------------


def control_gains(plan: Plan) -> tuple[float, float]:
    r"""Gains proposed with a torquer when the plan has none: :math:`k_p = 3\Omega^2 I_y`,
    :math:`k_d = 2\sqrt{k_p I_y} = 2\sqrt3\,\Omega I_y` (N·m/rad, N·m·s/rad), with
    :math:`I_y` the pitch moment of the structure at t = 0: the torquer adds the pitch
    stiffness gravity gradient gives a k_pitch = 1 body (paper eq. (5), 3Ω²(I_x − I_z)) and
    damps that oscillator critically. Clamped to the plan schema's bounds."""
    iy = float(np.asarray(convert.sequence(plan).initial_configuration().inertia_kg_m2)
               .reshape(-1, 3, 3)[0, 1, 1])
    w = convert.orbit(plan.orbit).rate_rad_s
    kp = 3.0 * w * w * iy
    return min(kp, 1e12), min(2.0 * math.sqrt(kp * iy), 1e15)


def controlled(doc: dict[str, Any], law: ControlLaw, kp: float, kd: float, dipole: float,
               window_deg: float = 45.0) -> dict[str, Any]:
    """The plan document with the magnetic control ``environment.control`` set (the plan
    has an environment)."""
    out = copy.deepcopy(doc)
    out["environment"]["control"] = {"law": law, "kp_n_m_rad": kp, "kd_n_m_s_rad": kd,
                                     "dipole_limit_A_m2": dipole, "window_deg": window_deg}
    return out


def smallest_dipole(runner: Runner, doc: dict[str, Any]) -> dict[str, Any]:
    """The smallest dipole limit of the plan's control law (or of the proposed one,
    :func:`control_gains`) that brings the whole-plan excursion under the limit: the same
    simulated excursion as rows 4-6 of the assessment (gravity gradient and the control;
    the dynamic model when parts hang on compliant joints), searched on y = 1/m (the
    excursion grows with y) by :func:`bracketed_root` within [``min_dipole_a_m2``,
    ``max_dipole_a_m2``], ×10 brackets."""
    s = runner.settings
    base: dict[str, Any] = {"kind": "magnetic_control", "patch": None, "plan": None,
                            "simulations": 0, "law": None, "kp_n_m_rad": None,
                            "kd_n_m_s_rad": None, "dipole_limit_A_m2": None}
    if doc.get("environment") is None:
        return base | {"applicable": False, "why": (
            "the plan gives no environment: a magnetic torquer needs the geomagnetic field "
            "along the orbit (add plan.environment to search a dipole; paper §IV, eqs. "
            "27-29).")}
    plan = _plan(doc)
    model: simulation.ModelName = "dynamic" if compliant_joints(plan) else "kinematic"
    own = doc["environment"].get("control")
    if own is not None:
        law, kp, kd, window = (own["law"], own["kp_n_m_rad"], own["kd_n_m_s_rad"],
                               own["window_deg"])
    else:
        law, window = s.control_law, 45.0
        kp, kd = control_gains(plan)
    before = runner.simulations
    current, _ = runner.excursion(plan, model=model)
    out = base | {"applicable": True, "law": law, "kp_n_m_rad": kp, "kd_n_m_s_rad": kd,
                  "window_deg": window, "model": model, "current_excursion_deg": current}
    ratio, _ = worst_disturbance(plan)
    if current < s.limit_deg and own is None and ratio > 1.0:
        return out | _required_control(runner, doc, law, kp, kd, window, model, ratio,
                                       current, before)
    if current < s.limit_deg:
        return out | {"simulations": runner.simulations - before, "why": (
            f"the plan already stays under {s.limit_deg:g}° ({current:.1f}°"
            + (" with its control" if own is not None else "") + "): no dipole needed.")}

    found = smallest_setting(runner, doc, lambda m: controlled(doc, law, kp, kd, m, window),
                             model, s.min_dipole_a_m2, s.max_dipole_a_m2,
                             min(max(1e3, s.min_dipole_a_m2), s.max_dipole_a_m2))
    out |= {"simulations": runner.simulations - before, "evaluations": found["evaluations"],
            "unsafe_dipole_a_m2": found["unsafe_value"],
            "unsafe_excursion_deg": found["unsafe_excursion_deg"]}
    what = (f"the {'plan' + chr(39) + 's' if own is not None else 'proposed'} {law} law "
            f"(kp {kp:.4g} N·m/rad, kd {kd:.4g} N·m·s/rad)")
    return _outcome(out, found, "dipole_limit_A_m2", (
        f"even a {s.max_dipole_a_m2:g} A·m² dipole limit of {what} leaves the excursion above "
        f"{s.limit_deg:g}° ({found['highest_excursion_deg']:.1f}°): magnetic control does not "
        "save this plan."), lambda m, e: (
        f"a {m:.4g} A·m² dipole limit of {what} brings the excursion from {current:.4g}° to "
        f"{e:.4g}°, under {s.limit_deg:g}° (paper §IV, eqs. 28-29: control torque where the "
        "disturbance exceeds gravity gradient)."))


def _required_control(runner: Runner, doc: dict[str, Any], law: ControlLaw,
                      kp: float, kd: float, window: float, model: simulation.ModelName,
                      ratio: float, current: float, before: int) -> dict[str, Any]:
    """Row 9 when the plan stays under the limit but a disturbance exceeds gravity gradient
    (paper Table 2: control torque must be applied): the proposed law with the smallest
    dipole limit at which it never saturates — the largest dipole it commands, sampled, in a
    simulation with the schema's largest limit (so the proposal is the law as designed, not
    a clipped one) — and that simulation's excursion, the row's evidence."""
    s = runner.settings
    free = _plan(controlled(doc, law, kp, kd, s.max_dipole_a_m2, window))
    excursion, peak = runner.peak_dipole(free, model=model)
    what = f"the proposed {law} law (kp {kp:.4g} N·m/rad, kd {kd:.4g} N·m·s/rad)"
    fields = {"simulations": runner.simulations - before,
              "evaluations": [[s.max_dipole_a_m2, excursion]],
              "unsafe_dipole_a_m2": None, "unsafe_excursion_deg": None}
    if not (peak > 0.0) or excursion >= s.limit_deg:
        return fields | {"why": (
            f"a disturbance reaches {ratio:.3g}× the GG restoring torque, so control is "
            f"required (Table 2 row 9), but {what} "
            + ("commands no dipole" if not peak > 0.0 else
               f"leaves the excursion at {excursion:.4g}°, above {s.limit_deg:g}°")
            + ": no dipole is proposed.")}
    dipole = min(max(peak, s.min_dipole_a_m2), s.max_dipole_a_m2)
    new = controlled(doc, law, kp, kd, dipole, window)
    return fields | {"dipole_limit_A_m2": dipole, "excursion_deg": excursion,
                     "plan": new, "patch": patch_between(doc, new), "why": (
        f"a disturbance reaches {ratio:.3g}× the GG restoring torque, so control torque is "
        f"required (paper Table 2 row 9; the plan stays under {s.limit_deg:g}° without it, "
        f"{current:.4g}°): {what} commands at most {dipole:.4g} A·m², "
        f"the smallest dipole limit at which it never saturates; simulated with it the "
        f"excursion is {excursion:.4g}°.")}


# -- the whole advice --------------------------------------------------------------------------


class AdviceError(ValueError):
    """Advice that cannot be computed; ``loc`` is relative to the request body."""

    def __init__(self, loc: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.loc, self.message = loc, message


def check(plan: Plan, settings: Settings) -> None:
    """Refuse, before any simulation, what the advice cannot do (an :class:`AdviceError` at
    the field)."""
    doc = plan.model_dump(mode="json")
    moving = motion_steps(plan)
    if settings.speed_steps is not None:
        for i, k in enumerate(settings.speed_steps):
            if not 0 <= k < len(plan.steps):
                raise AdviceError(("speed_steps", i), f"no step {k}: the plan has "
                                  f"{len(plan.steps)}")
            if k not in moving:
                raise AdviceError(("speed_steps", i), f"step {k} ('{plan.steps[k].name}') has "
                                  "no move, extend or rotate: it has no speed")
    if settings.groups is not None:
        group_target(doc, settings.groups)
    simulation.prepare(plan, perturbation=settings.perturbation)  # the plan's own limits


def advise(plan: Plan, settings: Settings, progress: Callable[[float], None] | None = None,
           should_stop: Callable[[], bool] | None = None) -> dict[str, Any]:
    """Every suggestion for ``plan`` (raises :class:`AdviceCancelled` on stop)."""
    check(plan, settings)
    doc = plan.model_dump(mode="json")
    runner = Runner(settings, should_stop)
    steps = list(settings.speed_steps) if settings.speed_steps is not None else motion_steps(plan)
    parts = (len(steps) + (1 if settings.groups else 0) + (1 if settings.damping else 0)
             + (1 if settings.magnetic_control else 0) + 1)
    done = 0

    def tick(fraction: float = 1.0) -> None:
        if progress is not None:
            progress(min(1.0, (done + fraction) / parts))

    current, current_t = runner.excursion(plan)
    speeds, combined = [], copy.deepcopy(doc)
    for k in steps:
        found = safe_speed(runner, combined, k)
        sug = _speed_suggestion(doc, k, found, settings)
        speeds.append(sug)
        if found["factor"] is not None and found["factor"] < 1.0:
            combined = scaled(combined, k, found["factor"])
        done += 1
        tick(0.0)
    result: dict[str, Any] = {
        "plan_sha256": plan_hash(plan),
        "limit_deg": settings.limit_deg,
        "perturbation": {"angle_deg": settings.perturbation.angle_deg,
                         "rate_deg_s": settings.perturbation.rate_deg_s,
                         "seed": settings.perturbation.seed},
        "settle_orbits": settings.settle_orbits,
        "model": "kinematic",
        "current": {"excursion_deg": current, "t_s": current_t,
                    "passes": current < settings.limit_deg},
        "speeds": speeds,
    }
    if combined != doc:
        e, t = runner.excursion(_plan(combined))
        result["combined"] = {"kind": "speeds", "excursion_deg": e, "t_s": t,
                              "passes": e < settings.limit_deg,
                              "why": ("every step slowed to its safe speed, in plan order; the "
                                      f"whole plan then peaks at {e:.1f}° "
                                      f"(limit {settings.limit_deg:g}°)"),
                              "patch": patch_between(doc, combined), "plan": combined}
    else:
        result["combined"] = None
    done += 1
    tick(0.0)
    if settings.groups:
        result["orders"] = orders(runner, doc, settings.groups, progress=tick)
        done += 1
    else:
        result["orders"] = None
    if settings.damping:
        result["damping"] = smallest_damping(runner, doc)
        done += 1
    else:
        result["damping"] = None
    if settings.magnetic_control:
        result["magnetic_control"] = smallest_dipole(runner, doc)
        done += 1
    else:
        result["magnetic_control"] = None
    result["simulations"] = runner.simulations
    tick(0.0)
    return result


def run_task(job_id: str, request: tuple[Plan, Settings], topic: str, cancel: str
             ) -> bytes | None:
    """Dask task of an advice job (the job manager's task signature): the advice as JSON, or
    None when it was cancelled."""
    from orbitwright.jobs import Progress, Stopper

    progress = Progress(topic, job_id)
    progress.send("running")
    stop = Stopper(cancel)
    try:
        doc = advise(*request, progress=progress, should_stop=stop)
    except (AdviceCancelled, simulation.SimulationCancelled):
        return None
    return orjson.dumps(doc, option=orjson.OPT_SERIALIZE_NUMPY)
