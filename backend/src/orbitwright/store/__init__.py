"""Plan storage: SQLite in the data directory by default, PostgreSQL when ``DATABASE_URL``
says so, with Alembic migrations applied at start-up.

Modules
-------
models
    The tables (plans, append-only revisions).
database
    Engines (WAL and immediate write transactions on SQLite) and migrations.
documents
    ``schema_version`` of plan documents: older ones upgraded on read, newer ones refused.
repository
    :class:`PlanStore`: saves with optimistic concurrency, history, restore.
"""

from orbitwright.store.repository import (
    PlanInfo,
    PlanNotFound,
    PlanStore,
    Revision,
    RevisionInfo,
    StoredDocumentError,
    StoredPlan,
    StoreError,
    StoreProvider,
    StoreUnavailable,
    VersionConflict,
)

__all__ = [
    "PlanInfo",
    "PlanNotFound",
    "PlanStore",
    "Revision",
    "RevisionInfo",
    "StoreError",
    "StoreProvider",
    "StoreUnavailable",
    "StoredDocumentError",
    "StoredPlan",
    "VersionConflict",
]
