"""Liveness."""

from fastapi import APIRouter

from orbitwright import __version__
from orbitwright.api.schemas import Health

router = APIRouter(tags=["health"])


@router.get("/api/health", response_model=Health)
def health() -> Health:
    """The service is up."""
    return Health(status="ok", version=__version__)
