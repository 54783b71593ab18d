"""Error responses: every client error names the field and the reason; no stack traces."""

from __future__ import annotations

import logging
import math
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from orbitwright.physics.construction import SequenceError

log = logging.getLogger("orbitwright.api")


class PlanError(Exception):
    """A semantic problem found while analysing a request body, located by ``loc``."""

    def __init__(self, loc: tuple[str | int, ...], message: str, kind: str = "value_error"):
        super().__init__(message)
        self.loc = loc
        self.message = message
        self.kind = kind


def error_body(loc: tuple[str | int, ...], message: str, kind: str) -> dict[str, Any]:
    """The shape FastAPI uses for 422s: ``{"detail": [{"loc", "msg", "type"}]}``."""
    return {"detail": [{"loc": list(loc), "msg": message, "type": kind}]}


def sequence_error(exc: SequenceError, prefix: tuple[str | int, ...]) -> PlanError:
    """A physics :class:`SequenceError` as a located API error."""
    return PlanError((*prefix, *exc.location), exc.message, "sequence_error")


def _clean(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, str | int | float | bool) or v is None:
        return v
    return str(v)


def install(app: FastAPI) -> None:
    """Register the error handlers on ``app``."""

    @app.exception_handler(RequestValidationError)
    async def _validation(_: Request, exc: RequestValidationError) -> JSONResponse:
        detail = []
        for e in exc.errors():
            item: dict[str, Any] = {
                "loc": [_clean(x) for x in e.get("loc", ())],
                "msg": str(e.get("msg", "invalid")),
                "type": str(e.get("type", "value_error")),
            }
            detail.append(item)
        return JSONResponse(status_code=422, content={"detail": detail})

    @app.exception_handler(PlanError)
    async def _plan(_: Request, exc: PlanError) -> JSONResponse:
        return JSONResponse(status_code=422, content=error_body(exc.loc, exc.message, exc.kind))

    @app.exception_handler(StarletteHTTPException)
    async def _http(_: Request, exc: StarletteHTTPException) -> JSONResponse:
        return JSONResponse(status_code=exc.status_code, content={"detail": exc.detail},
                            headers=getattr(exc, "headers", None))

    @app.exception_handler(Exception)
    async def _internal(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unhandled error on %s %s", request.method, request.url.path)
        return JSONResponse(status_code=500, content={"detail": "internal error"})
