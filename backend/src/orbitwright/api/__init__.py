"""The Orbitwright HTTP API (FastAPI). The ASGI app is ``orbitwright.api:app``."""

from orbitwright.api.main import app, create_app

__all__ = ["app", "create_app"]
