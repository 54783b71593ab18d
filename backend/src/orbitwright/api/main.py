"""Application factory."""

from __future__ import annotations

import os
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI

from orbitwright import __version__
from orbitwright.api import errors
from orbitwright.api.routes import (
    analyze,
    health,
    mass_properties,
    presets,
    simulations,
    stability,
)
from orbitwright.jobs import JobManager


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Start the simulation workers with the service and stop them with it."""
    jobs = JobManager(workers=int(os.environ.get("ORBITWRIGHT_WORKERS", "2")),
                      max_queued=int(os.environ.get("ORBITWRIGHT_MAX_QUEUED_JOBS", "8")))
    jobs.start()
    app.state.jobs = jobs
    try:
        yield
    finally:
        jobs.stop()


def create_app() -> FastAPI:
    """Build the Orbitwright API application."""
    app = FastAPI(
        lifespan=lifespan,
        title="Orbitwright",
        version=__version__,
        summary="Gravity-gradient stability of a large space structure at every instant of its "
        "construction (Shigehara et al., J. Spacecraft and Rockets 35(1), 1998).",
    )
    errors.install(app)
    for r in (health.router, stability.router, mass_properties.router, analyze.router,
              presets.router, simulations.router):
        app.include_router(r)
    return app


app = create_app()
