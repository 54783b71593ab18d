"""Alembic migrations of the plan store (applied at start-up by ``database.migrate``)."""
