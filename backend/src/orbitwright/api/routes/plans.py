"""Saved plans: create, list, read, update (optimistic concurrency), delete, history.

Every save appends a revision. A plan carries a ``version``; an update names the version it
was made from (``"version"`` in the body or an ``If-Match: "<version>"`` header, as sent in the
``ETag`` of every plan answer) and is refused with a 409 that gives the current version when
the plan has moved on, never applied over a newer save.
"""

from __future__ import annotations

import uuid
from datetime import datetime
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Header, HTTPException, Query, Response
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from orbitwright.api.deps import StoreDep
from orbitwright.api.errors import PlanError
from orbitwright.plan.schema import Plan
from orbitwright.store import (
    PlanNotFound,
    StoredDocumentError,
    StoredPlan,
    StoreError,
    StoreUnavailable,
    VersionConflict,
    documents,
)

router = APIRouter(prefix="/api/v1/plans", tags=["plans"])


def _readable(v: Any) -> Any:
    """An incoming document at the current schema version, with storable text only."""
    if not isinstance(v, dict):
        return v
    problem = documents.text_problem(v)
    if problem is not None:
        loc, reason = problem
        raise ValueError(f"{'.'.join(map(str, loc)) or 'plan'}: {reason}")
    return documents.upgrade(v)


IncomingPlan = Annotated[Plan, BeforeValidator(_readable)]
Version = Annotated[int, Field(ge=1, le=2**31 - 1, description="Version of a saved plan.")]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class PlanCreate(_In):
    """A plan document to save (older ``schema_version``s are upgraded)."""

    plan: IncomingPlan


class PlanUpdate(_In):
    """A new revision of a saved plan, made from ``version`` (or send ``If-Match``)."""

    plan: IncomingPlan
    version: Version | None = Field(None, description="The version the edit was made from.")


class PlanRestore(_In):
    """Restore an old revision, made from the current ``version`` (or send ``If-Match``)."""

    version: Version | None = Field(None, description="The plan's current version.")


class PlanSummary(BaseModel):
    id: uuid.UUID
    name: str
    version: int
    created_at: datetime
    updated_at: datetime


class PlanPublic(PlanSummary):
    plan: Plan


class PlansPublic(BaseModel):
    data: list[PlanSummary]
    count: int = Field(description="Number of saved plans in all.")


class PlanDeleted(BaseModel):
    id: uuid.UUID
    version: int = Field(description="The version the plan had when it was deleted.")


class RevisionSummary(BaseModel):
    version: int
    created_at: datetime
    action: Literal["create", "update", "restore"]
    restored_from: int | None = Field(description="For a restore: the version brought back.")
    name: str
    schema_version: int = Field(description="Schema version the document was saved with.")


class RevisionPublic(RevisionSummary):
    plan: Plan


class RevisionsPublic(BaseModel):
    data: list[RevisionSummary]
    count: int


class ConflictDetail(BaseModel):
    msg: str
    current_version: int


class Conflict(BaseModel):
    detail: ConflictDetail


class Message(BaseModel):
    detail: str


NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"model": Message}}
CONFLICT: dict[int | str, dict[str, Any]] = {
    404: {"model": Message}, 409: {"model": Conflict}, 428: {"model": Message}}
IfMatch = Annotated[str | None, Header(description='"<version>", from the ETag of the plan.')]


def etag(version: int) -> str:
    """The ETag of a plan at ``version``."""
    return f'"{version}"'


def _public(p: StoredPlan, response: Response) -> PlanPublic:
    response.headers["ETag"] = etag(p.version)
    return PlanPublic(id=uuid.UUID(p.id), name=p.name, version=p.version,
                      created_at=p.created_at, updated_at=p.updated_at, plan=p.plan)


def _fail(exc: StoreError) -> HTTPException:
    if isinstance(exc, VersionConflict):
        return HTTPException(409, {"msg": str(exc), "current_version": exc.current},
                             headers={"ETag": etag(exc.current)})
    if isinstance(exc, PlanNotFound):
        return HTTPException(404, str(exc))
    if isinstance(exc, StoredDocumentError):
        return HTTPException(409, {"msg": str(exc), "current_version": exc.version})
    if isinstance(exc, StoreUnavailable):
        return HTTPException(503, f"the plan store is unavailable: {exc}")
    return HTTPException(500, "internal error")


def _expected(body_version: int | None, if_match: str | None, *,
              required: bool = True) -> int | None:
    """The version a write was made from, from the body or from If-Match."""
    header: int | None = None
    if if_match is not None:
        tag = if_match.strip().removeprefix("W/").strip('"')
        if not tag.isdecimal() or not 1 <= int(tag) < 2**31:
            raise PlanError(("header", "if-match"),
                            f"If-Match must be a plan's ETag such as '\"3\"', not {if_match!r}")
        header = int(tag)
    if header is not None and body_version is not None and header != body_version:
        raise PlanError(("header", "if-match"),
                        f"If-Match {if_match} disagrees with version {body_version} in the body")
    expected = header if header is not None else body_version
    if expected is None and required:
        raise HTTPException(428, "send the version your edit was made from: \"version\" in the "
                                 "body, or If-Match with the plan's ETag")
    return expected


@router.post("", response_model=PlanPublic, status_code=201)
def create_plan(body: PlanCreate, store: StoreDep, response: Response) -> PlanPublic:
    """Save a new plan; answers its id and version 1."""
    try:
        p = store.create(body.plan)
    except StoreError as exc:
        raise _fail(exc) from None
    response.headers["Location"] = f"{router.prefix}/{p.id}"
    return _public(p, response)


@router.get("", response_model=PlansPublic)
def list_plans(
    store: StoreDep,
    offset: Annotated[int, Query(ge=0, le=2**31 - 1)] = 0,
    limit: Annotated[int, Query(ge=1, le=1000)] = 100,
) -> PlansPublic:
    """Saved plans with their name and time of the last save, newest first."""
    try:
        rows, total = store.list_plans(offset, limit)
    except StoreError as exc:
        raise _fail(exc) from None
    return PlansPublic(count=total, data=[
        PlanSummary(id=uuid.UUID(r.id), name=r.name, version=r.version, created_at=r.created_at,
                    updated_at=r.updated_at) for r in rows])


@router.get("/{plan_id}", response_model=PlanPublic, responses=NOT_FOUND)
def get_plan(plan_id: uuid.UUID, store: StoreDep, response: Response) -> PlanPublic:
    """The current revision of a saved plan (its document is the export)."""
    try:
        return _public(store.get(str(plan_id)), response)
    except StoreError as exc:
        raise _fail(exc) from None


@router.put("/{plan_id}", response_model=PlanPublic, responses=CONFLICT)
def update_plan(plan_id: uuid.UUID, body: PlanUpdate, store: StoreDep, response: Response,
                if_match: IfMatch = None) -> PlanPublic:
    """Save a new revision; 409 with the current version if the plan changed meanwhile."""
    expected = _expected(body.version, if_match)
    assert expected is not None
    try:
        return _public(store.update(str(plan_id), body.plan, expected), response)
    except StoreError as exc:
        raise _fail(exc) from None


@router.delete("/{plan_id}", response_model=PlanDeleted, responses=CONFLICT)
def delete_plan(plan_id: uuid.UUID, store: StoreDep, if_match: IfMatch = None) -> PlanDeleted:
    """Remove a plan from the list (If-Match optional); its revisions stay in the database."""
    expected = _expected(None, if_match, required=False)
    try:
        version = store.delete(str(plan_id), expected)
    except StoreError as exc:
        raise _fail(exc) from None
    return PlanDeleted(id=plan_id, version=version)


@router.get("/{plan_id}/revisions", response_model=RevisionsPublic, responses=NOT_FOUND)
def list_revisions(plan_id: uuid.UUID, store: StoreDep) -> RevisionsPublic:
    """Every save of a plan, oldest first."""
    try:
        revs = store.revisions(str(plan_id))
    except StoreError as exc:
        raise _fail(exc) from None
    return RevisionsPublic(count=len(revs), data=[RevisionSummary(
        version=r.version, created_at=r.created_at, action=r.action,
        restored_from=r.restored_from, name=r.name, schema_version=r.schema_version,
    ) for r in revs])


@router.get("/{plan_id}/revisions/{version}", response_model=RevisionPublic,
            responses=NOT_FOUND)
def get_revision(plan_id: uuid.UUID, version: Version, store: StoreDep) -> RevisionPublic:
    """One save of a plan, with its document."""
    try:
        r = store.revision(str(plan_id), version)
    except StoreError as exc:
        raise _fail(exc) from None
    return RevisionPublic(version=r.version, created_at=r.created_at, action=r.action,
                          restored_from=r.restored_from, name=r.name,
                          schema_version=r.schema_version, plan=r.plan)


@router.post("/{plan_id}/revisions/{version}/restore", response_model=PlanPublic,
             responses=CONFLICT)
def restore_revision(plan_id: uuid.UUID, version: Version, store: StoreDep,
                     response: Response, body: PlanRestore | None = None,
                     if_match: IfMatch = None) -> PlanPublic:
    """Save an old revision again as the newest one (a new version; history is kept)."""
    expected = _expected(body.version if body else None, if_match)
    assert expected is not None
    try:
        return _public(store.restore(str(plan_id), version, expected), response)
    except StoreError as exc:
        raise _fail(exc) from None
