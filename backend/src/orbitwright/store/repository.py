"""The plan store: save, list, read, update with optimistic concurrency, delete, and the
append-only history of every save (list, read, restore).

Each write is one transaction. An update names the version it was made from; the row changes
only if that is still the current version (``UPDATE … WHERE version = :expected``), so a
stale writer gets :class:`VersionConflict` and never overwrites a newer save. Every save
appends a revision; revisions are never changed or removed (a deleted plan keeps its history
in the database).
"""

from __future__ import annotations

import threading
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any, Literal

import orjson
from pydantic import ValidationError
from sqlalchemy import Engine, func, insert, select, update
from sqlalchemy.engine import Connection
from sqlalchemy.exc import OperationalError

from orbitwright.plan.schema import SCHEMA_VERSION, Plan
from orbitwright.store import database, documents
from orbitwright.store.models import plans, revisions

Action = Literal["create", "update", "restore"]


class StoreError(Exception):
    """A request the store cannot carry out."""


class PlanNotFound(StoreError):
    def __init__(self, plan_id: str, version: int | None = None):
        what = f"plan {plan_id}" if version is None else f"revision {version} of plan {plan_id}"
        super().__init__(f"no {what}")
        self.plan_id = plan_id
        self.version = version


class VersionConflict(StoreError):
    def __init__(self, plan_id: str, expected: int, current: int):
        super().__init__(
            f"plan {plan_id} is at version {current}, not {expected}: it changed since you "
            "read it; read it again, merge your edits and send the new version")
        self.plan_id = plan_id
        self.expected = expected
        self.current = current


class StoredDocumentError(StoreError):
    """A stored document this code cannot read (written by a newer Orbitwright)."""

    def __init__(self, plan_id: str, version: int, reason: str):
        super().__init__(f"revision {version} of plan {plan_id}: {reason}")
        self.plan_id = plan_id
        self.version = version


class StoreUnavailable(StoreError):
    """The database cannot be reached."""


@dataclass(frozen=True)
class PlanInfo:
    id: str
    name: str
    version: int
    created_at: datetime
    updated_at: datetime


@dataclass(frozen=True)
class StoredPlan(PlanInfo):
    plan: Plan


@dataclass(frozen=True)
class RevisionInfo:
    plan_id: str
    version: int
    created_at: datetime
    action: Action
    restored_from: int | None
    name: str
    schema_version: int


@dataclass(frozen=True)
class Revision(RevisionInfo):
    plan: Plan


@dataclass(frozen=True)
class DatabaseStatus:
    backend: str
    revision: str | None
    head: str


def _now() -> datetime:
    return datetime.now(UTC)


def encode(plan: Plan) -> str:
    """The stored (and exported) JSON text of a plan."""
    return orjson.dumps(plan.model_dump(mode="json")).decode()


def decode(text: str, plan_id: str, version: int) -> Plan:
    """A stored document as a plan, upgraded from an older schema version if need be."""
    try:
        return Plan.model_validate(documents.upgrade(orjson.loads(text)))
    except documents.DocumentVersionError as exc:
        raise StoredDocumentError(plan_id, version, exc.message) from None
    except (ValidationError, orjson.JSONDecodeError) as exc:
        raise StoredDocumentError(plan_id, version, f"not a valid plan document: {exc}") from None


class PlanStore:
    """Plans in a SQL database (SQLite or PostgreSQL) through SQLAlchemy 2."""

    def __init__(self, engine: Engine):
        self.engine = engine
        self._writer = database.writer(engine)

    @classmethod
    def open(cls, url: str) -> PlanStore:
        """Connect to ``url`` and apply the schema migrations."""
        engine = database.create(url)
        try:
            database.migrate(engine)
        except Exception:
            engine.dispose()
            raise
        return cls(engine)

    def close(self) -> None:
        self.engine.dispose()

    @contextmanager
    def _read(self) -> Iterator[Connection]:
        try:
            with self.engine.connect() as conn:
                yield conn
        except OperationalError as exc:
            raise StoreUnavailable(str(exc.orig)) from None

    @contextmanager
    def _write(self) -> Iterator[Connection]:
        try:
            with self._writer.begin() as conn:
                yield conn
        except OperationalError as exc:
            raise StoreUnavailable(str(exc.orig)) from None

    # -- plans ---------------------------------------------------------------------------

    def create(self, plan: Plan) -> StoredPlan:
        """Save a new plan (version 1)."""
        pid, now, doc = str(uuid.uuid4()), _now(), encode(plan)
        with self._write() as conn:
            conn.execute(insert(plans).values(id=pid, name=plan.name, version=1,
                                              created_at=now, updated_at=now))
            self._append(conn, pid, 1, now, "create", None, plan.name, doc)
        return StoredPlan(pid, plan.name, 1, now, now, plan)

    def list_plans(self, offset: int = 0, limit: int = 100) -> tuple[list[PlanInfo], int]:
        """Plans, most recently saved first, and how many there are in all."""
        live = plans.c.deleted_at.is_(None)
        with self._read() as conn:
            total = conn.execute(select(func.count()).select_from(plans).where(live)).scalar_one()
            rows = conn.execute(
                select(plans.c.id, plans.c.name, plans.c.version, plans.c.created_at,
                       plans.c.updated_at)
                .where(live).order_by(plans.c.updated_at.desc(), plans.c.id)
                .offset(offset).limit(limit)
            ).all()
        return [PlanInfo(r.id, r.name, r.version, r.created_at, r.updated_at) for r in rows], total

    def get(self, plan_id: str) -> StoredPlan:
        """The current revision of a plan."""
        with self._read() as conn:
            row = conn.execute(
                select(plans, revisions.c.document)
                .join(revisions, (revisions.c.plan_id == plans.c.id)
                      & (revisions.c.version == plans.c.version))
                .where(plans.c.id == plan_id, plans.c.deleted_at.is_(None))
            ).first()
        if row is None:
            raise PlanNotFound(plan_id)
        return StoredPlan(row.id, row.name, row.version, row.created_at, row.updated_at,
                          decode(row.document, row.id, row.version))

    def update(self, plan_id: str, plan: Plan, expected_version: int) -> StoredPlan:
        """Save a new revision of a plan made from ``expected_version``.

        Raises
        ------
        VersionConflict
            When the plan is no longer at ``expected_version``.
        """
        return self._save(plan_id, plan, expected_version, "update", None)

    def restore(self, plan_id: str, version: int, expected_version: int) -> StoredPlan:
        """Save revision ``version`` again as the newest revision."""
        old = self.revision(plan_id, version)
        return self._save(plan_id, old.plan, expected_version, "restore", version)

    def delete(self, plan_id: str, expected_version: int | None = None) -> int:
        """Remove a plan from the list (its revisions stay); returns its last version."""
        with self._write() as conn:
            cond = [plans.c.id == plan_id, plans.c.deleted_at.is_(None)]
            if expected_version is not None:
                cond.append(plans.c.version == expected_version)
            res = conn.execute(update(plans).where(*cond).values(deleted_at=_now())
                               .returning(plans.c.version))
            row = res.first()
            if row is None:
                self._refuse(conn, plan_id, expected_version or 0)
            assert row is not None
            return int(row.version)

    # -- revisions -----------------------------------------------------------------------

    def revisions(self, plan_id: str) -> list[RevisionInfo]:
        """Every save of a plan, oldest first."""
        with self._read() as conn:
            self._live(conn, plan_id)
            rows = conn.execute(
                select(revisions.c.plan_id, revisions.c.version, revisions.c.created_at,
                       revisions.c.action, revisions.c.restored_from, revisions.c.name,
                       revisions.c.schema_version)
                .where(revisions.c.plan_id == plan_id).order_by(revisions.c.version)
            ).all()
        return [self._info(r) for r in rows]

    def revision(self, plan_id: str, version: int) -> Revision:
        """One save of a plan."""
        with self._read() as conn:
            self._live(conn, plan_id)
            row = conn.execute(
                select(revisions).where(revisions.c.plan_id == plan_id,
                                        revisions.c.version == version)
            ).first()
        if row is None:
            raise PlanNotFound(plan_id, version)
        info = self._info(row)
        return Revision(**vars(info), plan=decode(row.document, plan_id, version))

    # -- health --------------------------------------------------------------------------

    def status(self) -> DatabaseStatus:
        """The backend and the schema revision of the database (a round trip to it)."""
        with self._read() as conn:
            rev = database.current(conn)
            return DatabaseStatus(conn.dialect.name, rev, database.head())

    # -- internals -----------------------------------------------------------------------

    def _save(self, plan_id: str, plan: Plan, expected: int, action: Action,
              restored_from: int | None) -> StoredPlan:
        now, doc = _now(), encode(plan)
        with self._write() as conn:
            row = conn.execute(
                update(plans)
                .where(plans.c.id == plan_id, plans.c.version == expected,
                       plans.c.deleted_at.is_(None))
                .values(version=expected + 1, name=plan.name, updated_at=now)
                .returning(plans.c.created_at)
            ).first()
            if row is None:
                self._refuse(conn, plan_id, expected)
            assert row is not None
            self._append(conn, plan_id, expected + 1, now, action, restored_from, plan.name, doc)
        return StoredPlan(plan_id, plan.name, expected + 1, row.created_at, now, plan)

    @staticmethod
    def _append(conn: Connection, plan_id: str, version: int, now: datetime, action: Action,
                restored_from: int | None, name: str, doc: str) -> None:
        conn.execute(insert(revisions).values(
            plan_id=plan_id, version=version, created_at=now, action=action,
            restored_from=restored_from, name=name, schema_version=SCHEMA_VERSION, document=doc,
        ))

    @staticmethod
    def _live(conn: Connection, plan_id: str) -> int:
        v = conn.execute(select(plans.c.version).where(
            plans.c.id == plan_id, plans.c.deleted_at.is_(None))).scalar_one_or_none()
        if v is None:
            raise PlanNotFound(plan_id)
        return int(v)

    def _refuse(self, conn: Connection, plan_id: str, expected: int) -> None:
        raise VersionConflict(plan_id, expected, self._live(conn, plan_id))

    @staticmethod
    def _info(r: Any) -> RevisionInfo:
        return RevisionInfo(r.plan_id, r.version, r.created_at, r.action, r.restored_from,
                            r.name, r.schema_version)


class StoreProvider:
    """Opens the store on first use (or at start-up) and closes it at shutdown."""

    def __init__(self, url: str):
        self.url = url
        self._store: PlanStore | None = None
        self._lock = threading.Lock()

    def get(self) -> PlanStore:
        """The open store (connected and migrated)."""
        store = self._store
        if store is None:
            with self._lock:
                if self._store is None:
                    try:
                        self._store = PlanStore.open(self.url)
                    except OperationalError as exc:
                        raise StoreUnavailable(str(exc.orig)) from None
                store = self._store
        return store

    def close(self) -> None:
        with self._lock:
            if self._store is not None:
                self._store.close()
                self._store = None
