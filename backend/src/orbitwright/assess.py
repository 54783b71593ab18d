"""The verdict table of a plan: one row per row of the paper's Table 2, and the assessment.

Service layer shared by ``/analyze``, ``POST /api/v1/assess`` (a job on the Dask executor),
the advice and the report:

``verdict_table(plan, *, samples_per_step=50, simulated=None, dynamic=None, unsimulated=None,
result=None) -> list[dict]``
    One dict per row, in Table 2 order, each of the shape
    ``{id, row, title, status, value, limit, unit, worst_step, worst_t_s, evidence, why, cite}``:

    - ``id``: ``mass_distribution``, ``initial_offset``, ``initial_rate``,
      ``moi_magnitude_change``, ``product_of_inertia``, ``moi_speed``, ``local_momentum``,
      ``energy_dissipation``, ``ktc_warning``, ``disturbance``, ``forced_resonance``;
    - ``row``: the Table 2 row (1-9; the two warnings carry the row they qualify: KTC 8,
      forced resonance 9);
    - ``status``: ``pass`` / ``warn`` / ``fail`` / ``not_judged`` (a dynamic row without a
      simulation is never a pass: its ``why`` says what would judge it);
    - ``value``, ``limit`` (numbers or null) in ``unit``; ``worst_step`` (-1 the structure at
      t = 0, null when no instant is worst) and ``worst_t_s``;
    - ``evidence``: ``static``, ``simulated``, ``both`` or ``none``; ``why``: one sentence;
      ``cite``: the paper's section, equation or figure.

    ``simulated`` is the kinematic simulation of this plan and its result, ``dynamic`` the
    dynamic model's (:func:`prepared`, :func:`simulate`); without them the dynamic rows are
    ``not_judged``. Rows 4-6 and 8 read the dynamic run when the plan has compliant joints
    (:func:`compliant_joints`: the kinematic model holds those parts rigid), and stay
    ``not_judged`` without it (``unsimulated``: the dynamic model's refusal). The limits are
    the plan's ``limits`` (defaults: :class:`orbitwright.physics.criteria.Limits`).

``assess(prepared(plan), ...) -> dict``
    Runs the simulations the rows need (:func:`prepared`: the kinematic model with a small
    seeded :class:`orbitwright.simulation.Perturbation`, and the dynamic model too for a plan
    with compliant joints; the plan's ``environment.control`` in both) and returns the
    complete table: ``{plan_hash, verdict, verdicts, simulation, dynamic, unsimulated}``.

``plan_hash(plan)`` keys a finished assessment (:func:`store_key`), so that ``/analyze`` can say
that the plan version is judged.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson
from numpy.typing import NDArray

from orbitwright import analysis, disturbance_steps, simulation
from orbitwright.physics import criteria, criteria_history, stability
from orbitwright.physics.construction import ConstructionSequence, SequenceError
from orbitwright.physics.mass_properties import principal_axes
from orbitwright.physics.rotations import dcm_from_euler321
from orbitwright.plan import convert
from orbitwright.plan.schema import (
    AddAction,
    ExtendAction,
    Joint,
    MoveAction,
    Plan,
    RotateAction,
)

PERTURBATION = simulation.Perturbation(angle_deg=0.01, rate_deg_s=1e-5, seed=0)
"""The seeded offset of the assessment's simulation: small against every limit, large enough
that an unstable mode the map predicts grows (simulation.Perturbation)."""
MODEL: simulation.ModelName = "kinematic"


def control_of(plan: Plan) -> simulation.Control | None:
    """The magnetic control the plan carries (``environment.control``), as the simulation
    takes it, or None: the assessment and the advice simulate it with gravity gradient."""
    c = None if plan.environment is None else plan.environment.control
    if c is None:
        return None
    return simulation.Control(c.law, c.kp_n_m_rad, c.kd_n_m_s_rad, c.dipole_limit_A_m2,
                              c.window_deg)


TORQUE_NAMES = {"gravity_gradient": "gravity gradient", "solar_pressure": "solar pressure",
                "aerodynamic": "drag", "magnetic_residual": "residual magnetism"}
"""How the evidence names the torques of a run."""


def torques_of(plan: Plan) -> tuple[str, ...]:
    """The torques the assessment and the advice simulate: gravity gradient and, when the plan
    has an ``environment``, every disturbance of paper Table 1 the plan states — solar
    pressure and drag where a part has a surface (``plan.convert.part_surfaces``; drag only
    with an atmosphere), the residual dipole's M × B when it is not zero."""
    names = ["gravity_gradient"]
    env = plan.environment
    if env is None:
        return tuple(names)
    if convert.part_surfaces(plan):
        names.append("solar_pressure")
        if env.atmosphere.model != "none":
            names.append("aerodynamic")
    if any(v != 0.0 for v in env.residual_dipole_A_m2):
        names.append("magnetic_residual")
    return tuple(names)


def limits(plan: Plan) -> criteria.Limits:
    """The plan's limits, or the defaults."""
    if plan.limits is None:
        return criteria.Limits()
    return criteria.Limits(**plan.limits.model_dump())


def plan_hash(plan: Plan) -> str:
    """SHA-256 of the plan's content (canonical JSON: sorted keys), hex."""
    text = orjson.dumps(plan.model_dump(mode="json"), option=orjson.OPT_SORT_KEYS)
    return hashlib.sha256(text).hexdigest()


def store_key(digest: str) -> str:
    """Key of a finished assessment in the job result store."""
    return f"assessment-{digest}"


def _history(a: analysis.PlanAnalysis) -> criteria_history.History:
    c = a.configuration
    return criteria_history.History(c.t_s, c.step_index, c.inertia_kg_m2,
                                    c.relative_momentum_kg_m2_s, a.assessment)


def motion_steps(plan: Plan) -> list[int]:
    """Steps that move, extend or rotate a part (the MOI changes at a speed)."""
    return [k for k, st in enumerate(plan.steps)
            if any(isinstance(x, MoveAction | ExtendAction | RotateAction) for x in st.actions)]


def _jointed(plan: Plan) -> list[Joint]:
    """The joints of the structure and of every added part."""
    comps = list(plan.components) + [x.component for st in plan.steps for x in st.actions
                                     if isinstance(x, AddAction)]
    return [c.joint for c in comps if c.joint is not None]


def _free(j: Joint) -> tuple[bool, bool, bool, bool]:
    """Which of the joint's coordinates (slide, hinges x, y, z) are unlocked (a spring)."""
    s = j.stiffness
    rx, ry, rz = s.rotation_n_m_rad
    return (s.translation_n_m is not None, rx is not None, ry is not None, rz is not None)


def compliant_joints(plan: Plan) -> int:
    """Joints with at least one unlocked coordinate: the parts that move on springs (and
    dampers) in the dynamic model, and that the kinematic model holds rigid."""
    return sum(any(_free(j)) for j in _jointed(plan))


def damped_joints(plan: Plan) -> int:
    """Joints with a positive damper on an unlocked coordinate (a locked coordinate follows
    its drive exactly: its damper dissipates nothing)."""
    n = 0
    for j in _jointed(plan):
        c = (j.damping.translation_n_s_m, *j.damping.rotation_n_m_s_rad)
        n += int(any(free and v > 0.0 for free, v in zip(_free(j), c, strict=True)))
    return n


def reading(p: simulation.Prepared, r: simulation.Result) -> criteria_history.Simulated:
    """What the rows read of a simulation: the axis deviation and the deviation of the
    principal axes (the motion about the new axes)."""
    _, axes = principal_axes(r.inertia_kg_m2)
    c_pl = np.swapaxes(axes, -1, -2) @ dcm_from_euler321(r.angles_rad)
    principal_dev = np.arccos(np.clip(np.min(np.diagonal(c_pl, axis1=-2, axis2=-1), axis=-1),
                                      -1.0, 1.0))
    pert = p.perturbation
    how = (f"{p.model} model, {p.t_end_s / p.period_s:.3g} orbits, torques: "
           + ", ".join(TORQUE_NAMES.get(n, n) for n in p.torques)
           + ("" if pert is None else f", perturbed {pert.angle_deg:g}° / "
              f"{pert.rate_deg_s:g} deg/s, seed {pert.seed}")
           + ("" if p.control is None else f", {p.control.law} magnetic control ≤ "
              f"{p.control.dipole_limit_A_m2:.4g} A·m²"))
    return criteria_history.Simulated(r.t_s, r.step_index, r.axis_deviation_rad, principal_dev, how)


def _initial_window(sim: criteria_history.Simulated, r: simulation.Result, period_s: float
                    ) -> criteria_history.Simulated | None:
    """The part of the simulation in which the structure is still the one of t = 0 (what
    judges the initial offset and rate), when it lasts at least an orbit."""
    j0 = r.inertia_kg_m2[0]
    same = np.all(np.abs(r.inertia_kg_m2 - j0) <= 1e-12 * np.abs(j0).max(), axis=(1, 2))
    n = int(np.argmin(same)) if not np.all(same) else len(same)
    if n == 0 or r.t_s[n - 1] < period_s:
        return None
    return criteria_history.Simulated(sim.t_s[:n], sim.step_index[:n], sim.axis_deviation_rad[:n],
                              sim.principal_deviation_rad[:n], sim.description)


Run = tuple[simulation.Prepared, simulation.Result]
"""A prepared simulation and its result."""


def verdict_table(plan: Plan, *, samples_per_step: int = analysis.DEFAULT_SAMPLES_PER_STEP,
                  simulated: Run | None = None, dynamic: Run | None = None,
                  unsimulated: str | None = None,
                  result: analysis.PlanAnalysis | None = None) -> list[dict[str, Any]]:
    """The verdict table (see the module docstring for the shape). ``simulated`` is the
    kinematic simulation of this plan and its result, ``dynamic`` the dynamic model's (the
    plan's compliant joints simulated; ``unsimulated``: why there is none);
    ``result`` an analysis of it already made."""
    return [row.json() for row in rows(plan, samples_per_step=samples_per_step,
                                       simulated=simulated, dynamic=dynamic,
                                       unsimulated=unsimulated, result=result)]


def _joint_rows_source(plan: Plan, simulated: Run | None, dynamic: Run | None,
                       unsimulated: str | None) -> tuple[criteria_history.Simulated | None, str]:
    """What rows 4-6 and 8 read: the dynamic model's run when the plan has compliant joints
    (the kinematic model holds them rigid: it would judge the plan without its springs and
    dampers), else the kinematic run; and, when there is none, what would judge them."""
    n = compliant_joints(plan)
    if n == 0:
        return (None if simulated is None else reading(*simulated)), criteria.RUN_THE_ASSESSMENT
    if dynamic is not None:
        return reading(*dynamic), criteria.RUN_THE_ASSESSMENT
    what = (f"{n} part(s) hang on compliant joints, which only the dynamic model simulates "
            "(the kinematic model holds them rigid)")
    if simulated is None:
        return None, f"{criteria.RUN_THE_ASSESSMENT}; {what}, and the assessment runs it"
    return None, (f"not yet judged: {what}, and the dynamic model refuses this plan ("
                  f"{unsimulated or 'not run'}); make the plan one the dynamic model runs to "
                  "judge it")


def rows(plan: Plan, *, samples_per_step: int = analysis.DEFAULT_SAMPLES_PER_STEP,
         simulated: Run | None = None, dynamic: Run | None = None,
         unsimulated: str | None = None,
         result: analysis.PlanAnalysis | None = None) -> list[criteria.Row]:
    """:func:`verdict_table` as :class:`orbitwright.physics.criteria.Row` objects."""
    a = result or analysis.analyze(plan, samples_per_step)
    lim = limits(plan)
    h = _history(a)
    seq, rate = a.sequence, a.orbit.rate_rad_s

    def margin_at(k: int, tau: float) -> float:
        # the margin of stability.assess (PHYSICS.md §3) and only it: Brent asks for it a few
        # dozen times per refined bracket, and the frequencies and limits are not needed
        moments, _ = principal_axes(seq.inertia_at(k, tau))
        return float(stability.stability_margin(*stability.moment_of_inertia_ratios(moments))[0])

    def inertia_momentum(k: int, tau: NDArray[np.float64]
                         ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        c = seq.evaluate(k, tau)
        return c.inertia_kg_m2, c.relative_momentum_kg_m2_s

    worst = criteria_history.exact_worst_margin(margin_at, h, seq.step_duration_s, seq.step_start_s)
    angles = np.radians(plan.initial_attitude.angles_deg)
    rates = np.radians(plan.initial_attitude.rates_deg_s)
    initial = None
    if simulated is not None:
        p, r = simulated
        initial = _initial_window(reading(p, r), r, p.period_s)
    sim, pending = _joint_rows_source(plan, simulated, dynamic, unsimulated)
    return [
        criteria.mass_distribution(h, *worst, lim),
        criteria.initial_offset_row(a.assessment, angles, rate, lim, initial),
        criteria.initial_rate_row(a.assessment, angles, rates, rate, lim, initial),
        criteria.magnitude_change(h, lim, sim, pending),
        criteria.product_of_inertia(h, lim, sim, pending),
        criteria.speed_of_change(h, motion_steps(plan), lim, sim, pending),
        criteria.local_momentum(
            criteria_history.base_rotation_rad(inertia_momentum, h, seq.step_start_s), lim),
        criteria.energy_dissipation(damped_joints(plan), lim,
                                    sim if dynamic is not None else None, pending),
        criteria.kelvin_tait_chetaev(h),
        _disturbance(plan, lim, None if simulated is None else reading(*simulated)),
        criteria.forced_resonance(h, lim, *_forcing(simulated), rate_rad_s=rate),
    ]


def worst_disturbance(plan: Plan) -> tuple[float, float]:
    """The largest ratio of a disturbance to the GG restoring torque over the plan's
    configurations (paper Table 1; above 1 Table 2's row 9 requires control) and the dipole
    the paper's law needs to cancel the pitch disturbance there (eq. 29), from
    :func:`orbitwright.disturbance_steps.step_tables` (the plan has an environment)."""
    tables = disturbance_steps.step_tables(plan)
    ratio = [max(st.table.ratio_to_gravity_gradient.values(), default=0.0) for st in tables]
    i = int(np.argmax(ratio))
    return float(ratio[i]), float(tables[i].table.paper_law_dipole_a_m2)


def _forcing(simulated: Run | None) -> tuple[criteria_history.Simulated | None, str | None]:
    """The simulation and the names of its orbit-rate disturbances (None: it has none), for
    the forced-resonance row."""
    if simulated is None:
        return None, None
    on = [TORQUE_NAMES.get(n, n) for n in simulated[0].torques if n != "gravity_gradient"]
    if simulated[0].control is not None:
        on.append(f"{simulated[0].control.law} magnetic control")
    return (reading(*simulated), ", ".join(on)) if on else (None, None)


def _disturbance(plan: Plan, lim: criteria.Limits, sim: criteria_history.Simulated | None
                 ) -> criteria.Row:
    """Row 9 from the paper's Table 1 at t = 0 and the end of every step
    (:func:`orbitwright.disturbance_steps.step_tables`: is control required?) and the
    assessment's simulation with the plan's disturbances and control on (``sim``: does the
    attitude hold?); computed in the assessment only (the table takes seconds for a large
    structure; ``/analyze`` answers every edit)."""
    if plan.environment is None:
        return criteria.disturbance(None)
    if sim is None:
        return criteria.disturbance("the disturbance table and the simulation with the "
                                    "disturbances on are computed by the assessment "
                                    "(POST /api/v1/assess)")
    try:
        tables = disturbance_steps.step_tables(plan)
    except ValueError as exc:
        return criteria.disturbance(f"the disturbance table could not be computed: {exc}")
    ratio = np.array([max(st.table.ratio_to_gravity_gradient.values(), default=0.0)
                      for st in tables])
    return criteria.disturbance_row(
        np.array([st.step_index for st in tables]), np.array([st.t_s for st in tables]), ratio,
        np.array([st.table.paper_law_dipole_a_m2 for st in tables]), disturbance_steps.SCOPE,
        lim, sim, plan.environment.control is not None)


def analyze_fields(plan: Plan, result: analysis.PlanAnalysis,
                   stored: Callable[[str], bytes | None]) -> dict[str, Any]:
    """What ``/analyze`` adds: ``verdict_table``, ``verdict``, ``judged`` and ``plan_hash``.
    ``stored(plan_hash)`` gives a finished assessment of this plan (JSON) or None; with one,
    the table is the assessment's (every row judged), else the statics' (dynamic rows
    not_judged)."""
    digest = plan_hash(plan)
    data = stored(digest)
    if data is not None:
        table: list[dict[str, Any]] = orjson.loads(data)["verdicts"]
    else:
        table = verdict_table(plan, result=result)
    return {"verdict_table": table, "verdict": verdict(table), "judged": data is not None,
            "plan_hash": digest}


def verdict(table: list[dict[str, Any]]) -> str:
    """The plan's combined verdict (:func:`orbitwright.physics.criteria.combine`)."""
    return criteria.combine([r["status"] for r in table])


@dataclass(frozen=True)
class Runs:
    """The simulations of one assessment: the kinematic model (rows 2-3, and rows 4-6 of a
    plan without compliant joints) and, for a plan with compliant joints, the dynamic model
    (rows 4-6 and 8: the springs and dampers simulated)."""

    kinematic: simulation.Prepared
    dynamic: simulation.Prepared | None = None
    unsimulated: str | None = None
    """Why a plan with compliant joints has no dynamic run (the dynamic model's refusal)."""

    @property
    def plan(self) -> Plan:
        return self.kinematic.plan


SETTLE_ORBITS = 2.0
"""Orbits the assessment simulates after the plan's last step."""
MAX_SETTLE_ORBITS = 200.0
"""Longest settling the assessment simulates for the forced response to build up."""


def settle_s(plan: Plan, seq: ConstructionSequence, torques: tuple[str, ...]) -> float:
    """How long the assessment simulates after the last step: :data:`SETTLE_ORBITS`, and with
    orbit-rate disturbances on (solar pressure, drag, residual magnetism) at least the time
    their forced pitch response takes to build up on the final structure
    (:func:`orbitwright.physics.criteria.resonance_build_up_s`, paper eq. 26), at most
    :data:`MAX_SETTLE_ORBITS`."""
    orbit = convert.orbit(plan.orbit)
    settle = SETTLE_ORBITS * orbit.period_s
    if set(torques) == {"gravity_gradient"}:
        return settle
    last = len(seq.step_duration_s) - 1
    inertia = (seq.initial_configuration() if last < 0
               else seq.evaluate(last, float(seq.step_duration_s[last]))).inertia_kg_m2
    moments, _ = principal_axes(np.asarray(inertia, dtype=float).reshape(3, 3))
    k_pitch = float(stability.moment_of_inertia_ratios(moments)[1])
    build = criteria.resonance_build_up_s(k_pitch, orbit.rate_rad_s)
    return min(max(settle, build * 1.05), MAX_SETTLE_ORBITS * orbit.period_s)


def prepared(plan: Plan) -> Runs:
    """The simulations the dynamic rows need: the kinematic model to the end of the plan plus
    :func:`settle_s` (two orbits, longer with disturbances on), with the torques of
    :func:`torques_of`, from the plan's initial state offset by :data:`PERTURBATION`, and
    the dynamic model the same way when the plan has compliant joints (:func:`compliant_joints`). A
    dynamic model that refuses the plan (a motion it cannot drive, past its limits) leaves
    the rows it would judge not yet judged, saying why (:attr:`Runs.unsimulated`).

    Raises what :func:`orbitwright.simulation.prepare` raises for the kinematic model."""
    control = control_of(plan)
    torques = torques_of(plan)
    seq = convert.sequence(plan)
    t_end = seq.t_end_s + settle_s(plan, seq, torques)
    kin = simulation.prepare(plan, model=MODEL, torques=torques, t_end_s=t_end, sequence=seq,
                             perturbation=PERTURBATION, control=control)
    if compliant_joints(plan) == 0:
        return Runs(kin)
    try:
        dyn = simulation.prepare(plan, model="dynamic", torques=torques,
                                 t_end_s=convert.multibody_sequence(plan).t_end_s
                                 + settle_s(plan, seq, torques),
                                 perturbation=PERTURBATION, control=control)
    except (simulation.LimitError, SequenceError) as exc:
        return Runs(kin, None, getattr(exc, "message", str(exc)))
    return Runs(kin, dyn)


def _summary(p: simulation.Prepared, r: simulation.Result, judges: list[str]
             ) -> dict[str, Any]:
    angles, rates = p.initial_state_deg()
    return {
        "model": p.model, "t_end_s": p.t_end_s, "sample_s": p.sample_s,
        "perturbation": None if p.perturbation is None else {
            "angle_deg": p.perturbation.angle_deg,
            "rate_deg_s": p.perturbation.rate_deg_s, "seed": p.perturbation.seed},
        "initial_angles_deg": angles.tolist(), "initial_rates_deg_s": rates.tolist(),
        "peak_excursion_deg": float(np.degrees(np.max(r.axis_deviation_rad))),
        "rows": judges,
    }


JOINT_ROWS = ["moi_magnitude_change", "product_of_inertia", "moi_speed", "energy_dissipation"]
"""Rows the dynamic model's run judges when the plan has compliant joints."""


def simulate(runs: Runs, progress: Callable[[float], None] | None = None,
             should_stop: Callable[[], bool] | None = None) -> tuple[Run, Run | None]:
    """Run the assessment's simulations (the kinematic one, then the dynamic one), with one
    progress from 0 to 1 over both (raises :class:`orbitwright.simulation.
    SimulationCancelled` on stop)."""
    share = 1.0 if runs.dynamic is None else 0.3  # the dynamic model costs far more

    def part(lo: float, width: float) -> Callable[[float], None] | None:
        return None if progress is None else (lambda f: progress(lo + width * f))

    p = runs.kinematic
    kin = (p, simulation.run(p, progress=part(0.0, share), should_stop=should_stop,
                             max_segment_s=p.period_s / 8.0))
    if runs.dynamic is None:
        return kin, None
    d = runs.dynamic
    return kin, (d, simulation.run(d, progress=part(share, 1.0 - share),
                                   should_stop=should_stop, max_segment_s=d.period_s / 8.0))


def assess(runs: Runs, progress: Callable[[float], None] | None = None,
           should_stop: Callable[[], bool] | None = None,
           samples_per_step: int = analysis.DEFAULT_SAMPLES_PER_STEP) -> dict[str, Any]:
    """Run the assessment's simulations and judge every row: ``{plan_hash, verdict, verdicts,
    simulation, dynamic, unsimulated}`` (raises :class:`orbitwright.simulation.
    SimulationCancelled` on stop)."""
    kin, dyn = simulate(runs, progress, should_stop)
    table = verdict_table(runs.plan, samples_per_step=samples_per_step, simulated=kin,
                          dynamic=dyn, unsimulated=runs.unsimulated)
    joint_rows = compliant_joints(runs.plan) > 0
    kin_rows = ["initial_offset", "initial_rate"] + ([] if joint_rows else JOINT_ROWS[:3])
    return {
        "plan_hash": plan_hash(runs.plan),
        "verdict": verdict(table),
        "verdicts": table,
        "simulation": _summary(*kin, kin_rows),
        "dynamic": None if dyn is None else _summary(*dyn, JOINT_ROWS),
        "unsimulated": runs.unsimulated,
    }


def run_job(job_id: str, runs: Runs, topic: str, cancel: str) -> bytes | None:
    """Dask task of an assessment job (as :func:`orbitwright.jobs.run_job`): the assessment
    as JSON, or None when it was cancelled."""
    from orbitwright import jobs

    progress = jobs.Progress(topic, job_id)
    progress.send("running")
    stop = jobs.Stopper(cancel)
    if stop():
        return None
    try:
        doc = assess(runs, progress=progress, should_stop=stop)
    except simulation.SimulationCancelled:
        return None
    return jobs.dumps(doc)
