"""Schema migrations (Alembic): applied at start-up, idempotent, and matching the models."""

from __future__ import annotations

import threading
from pathlib import Path

from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from orbitwright.plan.schema import Plan
from orbitwright.store import PlanStore, database
from orbitwright.store.models import Base
from sqlalchemy import inspect, text

from tests.utils.plans import demo


def test_a_new_database_is_migrated_to_head(store: PlanStore) -> None:
    assert store.status().revision == database.head() == "0001"
    assert {"plans", "plan_revisions", "alembic_version"} <= set(
        inspect(store.engine).get_table_names())


def test_the_migrations_build_exactly_the_models(store: PlanStore) -> None:
    with store.engine.connect() as conn:
        diff = compare_metadata(MigrationContext.configure(conn), Base.metadata)
    assert diff == []


def test_opening_a_migrated_database_again_keeps_its_plans(store_url: str) -> None:
    first = PlanStore.open(store_url)
    pid = first.create(Plan.model_validate(demo())).id
    first.close()
    again = PlanStore.open(store_url)
    assert again.status().revision == database.head()
    assert again.get(pid).plan == Plan.model_validate(demo())
    again.close()


def test_sqlite_runs_in_wal_mode_with_full_sync(tmp_path: Path) -> None:
    s = PlanStore.open(f"sqlite:///{tmp_path / 'x.db'}")
    with s.engine.connect() as conn:
        assert conn.execute(text("PRAGMA journal_mode")).scalar() == "wal"
        assert conn.execute(text("PRAGMA synchronous")).scalar() == 2  # FULL
    s.close()


def test_processes_starting_together_migrate_once(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'race.db'}"
    errors: list[BaseException] = []

    def start() -> None:
        try:
            PlanStore.open(url).close()
        except BaseException as exc:
            errors.append(exc)

    threads = [threading.Thread(target=start) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
