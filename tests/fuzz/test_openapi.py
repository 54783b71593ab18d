"""Schemathesis against the app's own OpenAPI schema, sent to the live server: a bounded
number of examples per operation (positive and negative data), zero 5xx and zero answers that
break the schema.

The schema is the one the app publishes (``app.openapi()``, read at collection, so that there is
one test per operation); the requests go over loopback to the real uvicorn server of the
``live_server`` fixture, lifespan and all.
"""

from __future__ import annotations

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from orbitwright.api import app
from schemathesis import Case
from schemathesis.checks import not_a_server_error
from schemathesis.config import SchemathesisConfig
from schemathesis.core.failures import FailureGroup, ServerError
from schemathesis.specs.openapi.checks import response_schema_conformance

from tests.fuzz.conftest import count

EXAMPLES = 20
"""Examples per operation and phase: the bound that keeps the run short."""

CONFIG = SchemathesisConfig.from_dict({
    "phases": {"examples": {"enabled": True}, "coverage": {"enabled": False},
               "fuzzing": {"enabled": True}, "stateful": {"enabled": False}},
    "generation": {"max-examples": EXAMPLES, "mode": "all"},
})
KNOWN_SERVER_ERRORS = {
}
"""Operations with a known, reported bug outside the plan store that the fuzzer finds: their
tests are marked xfail (not strict) with the reason; any failure of any other operation fails.
Remove an entry when its bug is fixed (the test then passes as XPASS until it is removed)."""

schema = schemathesis.openapi.from_dict(app.openapi(), config=CONFIG)


@schema.parametrize()
@settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
def test_no_server_error_and_no_answer_that_breaks_the_schema(
        case: Case, live_server: str, request: pytest.FixtureRequest) -> None:
    operation = f"{case.method.upper()} {case.operation.path}"
    if operation in KNOWN_SERVER_ERRORS:
        request.applymarker(pytest.mark.xfail(reason=KNOWN_SERVER_ERRORS[operation],
                                              strict=False))
    try:
        response = case.call_and_validate(
            base_url=live_server, checks=[not_a_server_error, response_schema_conformance],
            timeout=120)
    except FailureGroup as exc:
        count(operation, 500 if any(isinstance(e, ServerError) for e in exc.exceptions)
              else 400)
        raise
    count(operation, response.status_code)
