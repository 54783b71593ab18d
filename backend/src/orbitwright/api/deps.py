"""Dependencies of the routes, as ``Annotated`` aliases, and the app's lifespan."""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Annotated

from fastapi import Depends, FastAPI, HTTPException, Request
from starlette.concurrency import run_in_threadpool

from orbitwright.api import middleware
from orbitwright.core.config import Settings
from orbitwright.store import PlanStore, StoreProvider, StoreUnavailable

log = logging.getLogger("orbitwright.store")


def get_settings(request: Request) -> Settings:
    """The settings the app was built with."""
    settings: Settings = request.app.state.settings
    return settings


def get_store_provider(request: Request) -> StoreProvider:
    """The store's opener (the health check asks it without failing the request)."""
    provider: StoreProvider = request.app.state.store
    return provider


def get_store(provider: Annotated[StoreProvider, Depends(get_store_provider)]) -> PlanStore:
    """The open plan store; 503 while the database cannot be reached."""
    try:
        return provider.get()
    except StoreUnavailable as exc:
        raise HTTPException(503, f"the plan store is unavailable: {exc}") from None


SettingsDep = Annotated[Settings, Depends(get_settings)]
StoreProviderDep = Annotated[StoreProvider, Depends(get_store_provider)]
StoreDep = Annotated[PlanStore, Depends(get_store)]


@asynccontextmanager
async def plan_store(app: FastAPI) -> AsyncIterator[None]:
    """For the app's lifespan: set up logging and open the store (connected, migrations
    applied) at start-up; close it at shutdown. A database that cannot be reached does not
    stop the service: /api/health reports it and the plan routes answer 503 until it can."""
    settings: Settings = app.state.settings
    middleware.configure_logging(settings.log_level)
    provider: StoreProvider = app.state.store
    try:
        await run_in_threadpool(provider.get)
    except StoreUnavailable as exc:  # serve what needs no database; retried on first use
        log.error("the plan store is unavailable at start-up: %s", exc)
    try:
        yield
    finally:
        await run_in_threadpool(provider.close)
