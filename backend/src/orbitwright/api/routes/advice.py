"""Advice that fixes a failing plan (:mod:`orbitwright.advice`), as jobs on the Dask cluster:
``POST /api/v1/advice`` → 202 with an id, ``GET /api/v1/advice/{id}`` status, progress and the
result, ``DELETE`` cancels."""

from __future__ import annotations

import uuid
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Annotated, Any, Literal

import orjson
from fastapi import APIRouter, FastAPI, Request, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field
from starlette.concurrency import run_in_threadpool

from orbitwright import advice, simulation
from orbitwright.api.errors import PlanError, sequence_error
from orbitwright.api.routes.simulations import client_key, too_many
from orbitwright.api.schemas import JobState, PerturbationIn
from orbitwright.core.config import Settings
from orbitwright.jobs import Job, JobManager, QueueFull, ResultStore
from orbitwright.physics import criteria
from orbitwright.physics.construction import SequenceError
from orbitwright.plan.schema import Plan

router = APIRouter(prefix="/api/v1", tags=["advice"])


class AdviceRequest(BaseModel):
    """A plan and what to search for."""

    model_config = ConfigDict(extra="forbid")

    plan: Plan
    limit_deg: Annotated[float, Field(gt=0.0, le=90.0, allow_inf_nan=False)] = Field(
        criteria.EXCURSION_WARN_DEG, description="Peak attitude excursion every suggestion "
        "stays under, deg (default: the 60° warn threshold of the excursion verdict).")
    perturbation: PerturbationIn = Field(
        default_factory=PerturbationIn, description="Seeded offset of the initial state of "
        "every simulation, so that unstable modes show.")
    settle_orbits: Annotated[float, Field(gt=0.0, le=10.0, allow_inf_nan=False)] = Field(
        2.0, description="Orbits after a step's end over which its excursion counts.")
    speed_steps: list[Annotated[int, Field(ge=0)]] | None = Field(
        None, max_length=50, description="Steps whose safe speed is searched (default: every "
        "step with a move, extend or rotate).")
    max_factor: Annotated[float, Field(gt=1.0, le=1e4, allow_inf_nan=False)] = Field(
        100.0, description="Fastest speed searched, as a multiple of the step's own.")
    min_factor: Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)] = Field(
        1e-3, description="Slowest speed searched, as a multiple of the step's own.")
    rtol: Annotated[float, Field(ge=1e-4, le=0.5, allow_inf_nan=False)] = Field(
        0.01, description="Relative tolerance of a safe speed (and of the damping).")
    groups: dict[str, list[str]] | None = Field(
        None, description="Reorderable groups of steps (group → step names): every order of "
        f"them is judged and ranked; at most {advice.MAX_GROUPS} groups "
        f"({720} orders).")
    damping: bool = Field(True, description="Search the smallest hinge damper that brings "
                          "the dynamic-model excursion under the limit (plans with joints).")
    magnetic_control: bool = Field(
        True, description="Search the smallest dipole limit of a magnetic torquer that brings "
        "the excursion under the limit (plans with an environment): the plan's own "
        "environment.control law and gains, or control_law with proposed gains.")
    control_law: Literal["paper_pitch", "cross_product"] = Field(
        "paper_pitch", description="The law proposed to a plan without a control: "
        "paper_pitch (paper eqs. 28-29) or cross_product.")

    def settings(self) -> advice.Settings:
        return advice.Settings(
            limit_deg=self.limit_deg,
            perturbation=simulation.Perturbation(**self.perturbation.model_dump()),
            settle_orbits=self.settle_orbits,
            speed_steps=None if self.speed_steps is None else tuple(self.speed_steps),
            max_factor=self.max_factor, min_factor=self.min_factor, rtol=self.rtol,
            groups=self.groups, damping=self.damping,
            magnetic_control=self.magnetic_control, control_law=self.control_law)


class SpeedSuggestion(BaseModel):
    kind: Literal["speed"]
    step: int
    step_name: str
    factor: float | None = Field(description="Largest simulated speed factor (× the step's "
                                 "speeds and rates) that kept the excursion under the limit; "
                                 "null: none down to min_factor.")
    unsafe_factor: float | None = Field(description="Smallest simulated factor above it that "
                                        "did not; null: none up to max_factor.")
    excursion_deg: float | None
    unsafe_excursion_deg: float | None
    current_excursion_deg: float
    evaluations: list[list[float]] = Field(description="[factor, excursion_deg] of every "
                                           "simulation of the search.")
    simulations: int
    speeds: list[dict[str, Any]] = Field(description="{path (JSON pointer), current, safe} of "
                                         "each speed or rate of the step.")
    why: str
    patch: list[dict[str, Any]] | None = Field(description="RFC 6902 replace operations to "
                                               "the new plan (null: nothing to change).")
    plan: dict[str, Any] | None


class CombinedSuggestion(BaseModel):
    kind: Literal["speeds"]
    excursion_deg: float
    t_s: float
    passes: bool
    why: str
    patch: list[dict[str, Any]]
    plan: dict[str, Any]


class OrderRow(BaseModel):
    rank: int
    order: list[str]
    current: bool
    worst_margin: float | None
    excursion_deg: float | None
    excursion_t_s: float | None
    passes: bool
    error: str | None
    patch: list[dict[str, Any]]
    plan: dict[str, Any]


class DampingSuggestion(BaseModel):
    kind: Literal["damping"]
    applicable: bool
    damping_n_m_s_rad: float | None
    current_excursion_deg: float | None = None
    excursion_deg: float | None = None
    evaluations: list[list[float]] | None = None
    simulations: int
    why: str
    patch: list[dict[str, Any]] | None
    plan: dict[str, Any] | None


class MagneticControlSuggestion(BaseModel):
    kind: Literal["magnetic_control"]
    applicable: bool = Field(description="False: the plan has no environment (no field).")
    law: Literal["paper_pitch", "cross_product"] | None
    kp_n_m_rad: float | None
    kd_n_m_s_rad: float | None
    window_deg: float | None = None
    model: str | None = Field(None, description="The model simulated: dynamic when parts "
                              "hang on compliant joints, else kinematic (as the assessment).")
    dipole_limit_A_m2: float | None = Field(description="Smallest simulated dipole limit "
                                            "that kept the excursion under the limit; when "
                                            "the plan is already under it but a disturbance "
                                            "exceeds gravity gradient (Table 2 row 9 requires "
                                            "control), the smallest limit at which the law "
                                            "never saturates.")
    current_excursion_deg: float | None = None
    excursion_deg: float | None = None
    unsafe_dipole_a_m2: float | None = None
    unsafe_excursion_deg: float | None = None
    evaluations: list[list[float]] | None = Field(None, description="[dipole limit A·m², "
                                                  "excursion_deg] of every simulation.")
    simulations: int
    why: str
    patch: list[dict[str, Any]] | None
    plan: dict[str, Any] | None


class Current(BaseModel):
    excursion_deg: float
    t_s: float
    passes: bool


class AdviceResult(BaseModel):
    plan_sha256: str = Field(description="SHA-256 of the plan's canonical JSON (the report "
                             "checks an advice against the plan version).")
    limit_deg: float
    perturbation: PerturbationIn
    settle_orbits: float
    model: str
    current: Current
    speeds: list[SpeedSuggestion]
    combined: CombinedSuggestion | None
    orders: list[OrderRow] | None
    damping: DampingSuggestion | None
    magnetic_control: MagneticControlSuggestion | None
    simulations: int


class AdviceJob(JobState):
    result: AdviceResult | None


@asynccontextmanager
async def advice_jobs(app: FastAPI) -> AsyncIterator[None]:
    """The advice jobs' manager on the simulation cluster (``app.state.advice``); needs the
    executor (``app.state.jobs``) started first."""
    settings: Settings = app.state.settings
    results = ResultStore(settings.data_dir / "results" / f"advice-{uuid.uuid4().hex}",
                          settings.result_max_bytes, settings.result_ttl_s)
    manager = JobManager(app.state.jobs.cluster, results, max_active=settings.max_queued_jobs,
                         keep_s=settings.result_ttl_s)
    app.state.advice = manager
    try:
        yield
    finally:
        manager.stop()


def _manager(request: Request) -> JobManager:
    m: JobManager = request.app.state.advice
    return m


def _check(req: AdviceRequest) -> tuple[Plan, advice.Settings]:
    s = req.settings()
    try:
        advice.check(req.plan, s)
    except advice.AdviceError as exc:
        raise PlanError(("body", *exc.loc), exc.message) from exc
    except SequenceError as exc:
        raise sequence_error(exc, ("body", "plan")) from exc
    except simulation.LimitError as exc:
        where: tuple[str | int, ...] = (
            ("body", *exc.field.split(".")) if exc.field.split(".")[0] == "plan"
            else ("body", "plan"))
        raise PlanError(where, exc.message, "limit_error") from exc
    return req.plan, s


def _out(job: Job) -> dict[str, Any]:
    return {"id": job.id, "status": job.status, "progress": job.progress, "error": job.error,
            "submitted": job.submitted, "started": job.started, "finished": job.finished}


def _not_found(job_id: str) -> JSONResponse:
    return JSONResponse(status_code=404, content={"detail": f"no advice job '{job_id}'"})


@router.post("/advice", status_code=202, response_model=AdviceJob,
             responses={429: {"description": "This client has its limit of jobs queued or "
                              "running (Retry-After says when to try again)."}})
async def submit(req: AdviceRequest, request: Request) -> Response:
    """Search the safe speed of every motion step, rank the orders of reorderable groups and
    find the smallest damper and the smallest magnetic-control dipole, by simulations on the
    cluster; poll with GET, cancel with
    DELETE. Each suggestion carries the new plan and the JSON patch to it."""
    work = await run_in_threadpool(_check, req)
    try:
        job = _manager(request).submit(work, client_key(request),  # type: ignore[arg-type]
                                       task=advice.run_task, kind="advice")
    except QueueFull as exc:
        return too_many(exc)
    return JSONResponse(status_code=202, content=_out(job) | {"result": None},
                        headers={"Location": f"/api/v1/advice/{job.id}"})


def result_of(request: Request, job_id: str) -> dict[str, Any] | None:
    """The advice of a finished job (None when there is none); for the report."""
    m = _manager(request)
    job = m.get(job_id)
    if job is None or not job.has_result:
        return None
    out: dict[str, Any] = orjson.loads(m.results.read(job.id))
    return out


@router.get("/advice/{job_id}", response_model=AdviceJob)
def status(job_id: str, request: Request) -> Response:
    """Status, progress (0-1) and, when done, the advice."""
    m = _manager(request)
    job = m.get(job_id)
    if job is None:
        return _not_found(job_id)
    head = orjson.dumps(_out(job))
    body = m.results.read(job.id) if job.has_result else b"null"
    return Response(head[:-1] + b',"result":' + body + b"}", media_type="application/json")


@router.delete("/advice/{job_id}", response_model=AdviceJob)
def cancel(job_id: str, request: Request) -> Response:
    """Cancel a queued or running advice job (it stops at its next simulation segment)."""
    job = _manager(request).cancel(job_id)
    if job is None:
        return _not_found(job_id)
    return JSONResponse(content=_out(job) | {"result": None})
