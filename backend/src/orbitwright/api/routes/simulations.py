"""Attitude simulation: synchronous within a budget, and as jobs, both on the Dask cluster."""

from __future__ import annotations

import hashlib
import itertools
from typing import Annotated, Any

import orjson
from fastapi import APIRouter, Query, Request, Response
from fastapi.responses import JSONResponse, StreamingResponse
from starlette.concurrency import run_in_threadpool

from orbitwright import jobs, simulation
from orbitwright.api.errors import PlanError, sequence_error
from orbitwright.api.schemas import (
    SimulateRequest,
    SimulationCheck,
    SimulationDocument,
    SimulationJob,
)
from orbitwright.assess import control_of
from orbitwright.jobs import Job, JobManager, QueueFull
from orbitwright.physics.construction import SequenceError
from orbitwright.physics.sampling import sample_count
from orbitwright.plan import convert

router = APIRouter(prefix="/api/v1", tags=["simulation"])


def prepare_request(req: SimulateRequest, synchronous: bool) -> simulation.Prepared:
    o = req.options
    try:
        return simulation.prepare(
            req.plan, model=o.model, torques=tuple(o.torques), t_end_s=o.t_end_s,
            sample_s=o.sample_s, kernel=o.kernel, synchronous=synchronous,
            perturbation=None if o.perturbation is None else simulation.Perturbation(
                **o.perturbation.model_dump()),
            control=control_of(req.plan) if o.control is None
            else simulation.Control(**o.control.model_dump()),
        )
    except SequenceError as exc:
        raise sequence_error(exc, ("body", "plan")) from exc
    except simulation.LimitError as exc:
        where: tuple[str | int, ...] = (
            ("body", *exc.field.split(".")) if exc.field.split(".")[0] == "plan"
            else ("body", "options", exc.field))
        raise PlanError(where, exc.message, "limit_error") from exc


def _wants_csv(request: Request, fmt: str | None) -> bool:
    return fmt == "csv" or (fmt is None and "text/csv" in request.headers.get("accept", ""))


@router.post("/simulate", response_model=SimulationDocument,
             responses={200: {"content": {"text/csv": {}}}})
async def simulate(
    req: SimulateRequest, request: Request,
    format: Annotated[str | None, Query(pattern="^(json|csv)$")] = None,
) -> Response:
    """Run a simulation now (within the synchronous budget; longer runs go to the job API).
    It is prepared in a worker thread and runs on the cluster, ahead of the queued jobs.
    The magnetic control is options.control when given, else the plan's
    environment.control (neither: uncontrolled)."""
    prepared = await run_in_threadpool(prepare_request, req, True)
    try:
        data = await jobs.run_sync(_jobs(request).cluster, prepared)
    except (ValueError, RuntimeError) as exc:
        raise PlanError(("body", "options"), f"the simulation failed: {exc}") from exc
    if _wants_csv(request, format):
        text = await run_in_threadpool(_csv, data)
        return Response(text, media_type="text/csv")
    return Response(data, media_type="application/json")


def _csv(data: bytes) -> str:
    return simulation.to_csv(orjson.loads(data)["result"])


def _jobs(request: Request) -> JobManager:
    manager: JobManager = request.app.state.jobs
    return manager


def client_key(request: Request) -> str:
    """Who a request comes from, for the per-client bounds: its bearer token (hashed) where
    the service requires one (every request then carries the token it was given), else its
    peer address (a made-up header must not open a new bucket)."""
    auth = request.headers.get("authorization", "")
    if request.app.state.settings.token is not None and auth.lower().startswith("bearer "):
        return "token:" + hashlib.sha256(auth[7:].strip().encode()).hexdigest()[:16]
    return "peer:" + (request.client.host if request.client is not None else "unknown")


def _job_out(job: Job) -> dict[str, Any]:
    return {
        "id": job.id,
        "status": job.status,
        "progress": job.progress,
        "error": job.error,
        "submitted": job.submitted,
        "started": job.started,
        "finished": job.finished,
    }


def _not_found(job_id: str) -> JSONResponse:
    return JSONResponse(status_code=404, content={"detail": f"no simulation job '{job_id}'"})


def too_many(exc: Exception) -> JSONResponse:
    """429 with Retry-After for a client past its bound."""
    return JSONResponse(status_code=429, content={"detail": str(exc)},
                        headers={"Retry-After": "5"})


@router.post("/simulations", status_code=202, response_model=SimulationJob,
             responses={429: {"description": "This client has its limit of jobs queued or "
                              "running (Retry-After says when to try again)."}})
def submit(req: SimulateRequest, request: Request) -> Response:
    """Queue a simulation on the cluster; poll it with GET, cancel it with DELETE. The
    magnetic control is options.control when given, else the plan's environment.control
    (neither: uncontrolled)."""
    prepared = prepare_request(req, synchronous=False)
    try:
        job = _jobs(request).submit(prepared, client_key(request))
    except QueueFull as exc:
        return too_many(exc)
    body = _job_out(job) | {"result": None}
    return JSONResponse(status_code=202, content=body,
                        headers={"Location": f"/api/v1/simulations/{job.id}"})


@router.post("/simulations/check", response_model=SimulationCheck)
def check(
    req: SimulateRequest,
    synchronous: Annotated[bool, Query(
        description="also hold the request to the synchronous budget of POST /simulate "
        "(false: only to the limits of a job)")] = False,
) -> SimulationCheck:
    """Validate a simulation request as POST /simulate and POST /simulations do — the plan,
    the options, the model's own refusals (for the dynamic model: joints, parents, supported
    motions) and the limits — without running it: 200 with what the run would be, or the
    same located 422."""
    p = prepare_request(req, synchronous=synchronous)
    samples = sample_count(p.t_end_s, p.sample_s)
    joint_steps = (convert.multibody_sequence(p.plan).implied_steps(p.t_end_s)
                   if p.model == "dynamic" else None)
    return SimulationCheck(
        model=p.model, t_end_s=p.t_end_s, sample_s=p.sample_s, samples=samples,
        orbit_period_s=p.period_s, components=p.components, bodies=p.bodies,
        rate_steps=simulation.rate_steps(p.plan, p.t_end_s, p.orbit_rate_rad_s),
        joint_steps=joint_steps)


@router.get("/simulations/{job_id}", response_model=SimulationJob)
def status(job_id: str, request: Request) -> Response:
    """Status, progress (0-1) and, when done, the result of a simulation job (streamed from
    the result file)."""
    manager = _jobs(request)
    job = manager.get(job_id)
    if job is None:
        return _not_found(job_id)
    head = orjson.dumps(_job_out(job))
    if job.has_result:
        body = manager.results.stream(job.id)  # opened now: an expiry later cannot cut it
        first = next(body, b"")
        return StreamingResponse(
            itertools.chain((head[:-1] + b',"result":', first), body, (b"}",)),
            media_type="application/json")
    return Response(head[:-1] + b',"result":null}', media_type="application/json")


@router.get("/simulations/{job_id}/result.csv", responses={200: {"content": {"text/csv": {}}}})
def result_csv(job_id: str, request: Request) -> Response:
    """The columns of a finished job as CSV."""
    manager = _jobs(request)
    job = manager.get(job_id)
    if job is None:
        return _not_found(job_id)
    if not job.has_result:
        return JSONResponse(status_code=409,
                            content={"detail": f"simulation '{job_id}' is {job.status}"})
    return Response(_csv(manager.results.read(job.id)), media_type="text/csv")


@router.delete("/simulations/{job_id}", response_model=SimulationJob)
def cancel(job_id: str, request: Request) -> Response:
    """Cancel a queued or running job (a finished job is left as it is): a queued job never
    starts, a running one stops within a fraction of a second."""
    job = _jobs(request).cancel(job_id)
    if job is None:
        return _not_found(job_id)
    return JSONResponse(content=_job_out(job) | {"result": None})
