"""Property: any plan document either validates (and is saved, and reads back equal) or gets a
422 whose every error names a field of the plan; never anything else."""

from __future__ import annotations

import copy
import json
from typing import Any

from fastapi.testclient import TestClient
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from bench.plans import hundred_step_plan
from tests.utils.plans import demo

JSON = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=30)
    | st.text(st.characters(exclude_categories=[]), max_size=5),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=10), inner,
                                                                max_size=4),
    max_leaves=12,
)
"""Any JSON value (NaN and ±inf included, as Python's JSON reader accepts them; text with lone
surrogates and NULs too, as JSON escapes can carry them)."""

PLAN_FIELDS = {"schema_version", "name", "description", "orbit", "initial_attitude",
               "components", "steps"}
WHOLE_DOCUMENT_ERRORS = {"dict_type", "model_type", "model_attributes_type", "value_error"}
"""Error types that may be located at the plan itself (not an object; a version we can't read)."""


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def documents(draw: st.DrawFn) -> Any:
    """A valid plan with a few of its values replaced, removed or added to; or any JSON."""
    if draw(st.integers(0, 9)) == 0:
        return draw(JSON)
    doc: Any = copy.deepcopy(draw(st.sampled_from([demo(), hundred_step_plan(3)])))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_paths(doc)))
        if not path:
            continue
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        key = path[-1]
        how = draw(st.sampled_from(["replace", "remove", "add", "number"]))
        if how == "replace":
            parent[key] = draw(JSON)
        elif how == "remove":
            del parent[key]
        elif how == "add" and isinstance(parent, dict):
            parent[draw(st.text(max_size=8))] = draw(JSON)
        elif how == "number":
            parent[key] = draw(st.floats(allow_nan=True, allow_infinity=True)
                               | st.integers(-(2**64), 2**64))
    return doc


@settings(max_examples=300, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(doc=documents())
@example(doc=demo())  # valid
@example(doc={**demo(), "name": "\ud800"})  # a lone surrogate
def test_a_document_validates_or_gets_a_422_that_names_a_field(client: TestClient,
                                                               doc: Any) -> None:
    body = json.dumps({"plan": doc}, allow_nan=True)
    r = client.post("/api/v1/plans", content=body, headers={"content-type": "application/json"})
    assert r.status_code in (201, 422), r.text
    if r.status_code == 201:
        saved = r.json()
        again = client.get(f"/api/v1/plans/{saved['id']}").json()
        assert again["plan"] == saved["plan"]
        return
    detail = r.json()["detail"]
    assert detail
    for err in detail:
        loc = err["loc"]
        assert loc[:2] == ["body", "plan"], err
        assert all(isinstance(x, str | int) for x in loc), err
        assert isinstance(err["msg"], str) and err["msg"], err
        if len(loc) == 2:
            assert err["type"] in WHOLE_DOCUMENT_ERRORS, err
        else:
            assert loc[2] in PLAN_FIELDS or err["type"] == "extra_forbidden", err

