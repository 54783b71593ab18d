"""Alembic environment: migrate the connection handed over by ``database.migrate``, or, from
the ``alembic`` command line, the store the settings point at."""

from __future__ import annotations

from alembic import context

from orbitwright.core.config import Settings
from orbitwright.store import database
from orbitwright.store.models import Base


def run() -> None:
    conn = context.config.attributes.get("connection")
    if conn is not None:
        context.configure(connection=conn, target_metadata=Base.metadata, render_as_batch=True)
        with context.begin_transaction():
            context.run_migrations()
        return
    engine = database.create(Settings().store_url())
    with engine.begin() as c:
        context.configure(connection=c, target_metadata=Base.metadata, render_as_batch=True)
        with context.begin_transaction():
            context.run_migrations()
    engine.dispose()


run()
