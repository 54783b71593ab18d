"""Application factory."""

from __future__ import annotations

import os
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import FastAPI
from fastapi.staticfiles import StaticFiles

from orbitwright import __version__
from orbitwright.api import deps, errors, middleware
from orbitwright.api.routes import (
    analyze,
    health,
    mass_properties,
    plans,
    presets,
    simulations,
    stability,
    viewer,
)
from orbitwright.core.config import Settings
from orbitwright.jobs import JobManager
from orbitwright.store import StoreProvider

FRONTEND_DIST = Path(__file__).resolve().parents[4] / "frontend" / "dist"
"""The built dashboard (``make run`` builds it); ``ORBITWRIGHT_FRONTEND_DIST`` overrides."""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Open the plan store (migrations applied) and start the simulation workers with the
    service; stop both with it."""
    settings: Settings = app.state.settings
    async with deps.plan_store(app):
        jobs = JobManager(workers=settings.workers, max_queued=settings.max_queued_jobs)
        jobs.start()
        app.state.jobs = jobs
        try:
            yield
        finally:
            jobs.stop()


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the Orbitwright API application (settings from the environment by default)."""
    settings = settings or Settings()
    app = FastAPI(
        lifespan=lifespan,
        title="Orbitwright",
        version=__version__,
        summary="Gravity-gradient stability of a large space structure at every instant of its "
        "construction (Shigehara et al., J. Spacecraft and Rockets 35(1), 1998).",
    )
    app.state.settings = settings
    app.state.store = StoreProvider(settings.store_url())
    errors.install(app)
    middleware.install(app, settings)
    for r in (health.router, stability.router, mass_properties.router, analyze.router,
              presets.router, simulations.router, viewer.router, plans.router):
        app.include_router(r)
    dist = Path(os.environ.get("ORBITWRIGHT_FRONTEND_DIST", FRONTEND_DIST))
    if dist.is_dir():  # the dashboard, mounted after the API routes so that /api/* wins
        app.mount("/", StaticFiles(directory=dist, html=True), name="dashboard")
    return app


app = create_app()
