"""POST /api/v1/advice (a job on the Dask cluster) and GET /api/v1/plans/{id}/report."""

from __future__ import annotations

import re

import pytest
from fastapi.testclient import TestClient
from orbitwright.report import pdf

from tests.utils.jobs import wait_stopped
from tests.utils.octopus import PERIOD_S, fig12_plan

FAST = fig12_plan(move_s=0.02 * PERIOD_S)
"""The Fig. 12 transport in 2 % of an orbit: its excursion passes 5°."""


def test_advice_is_a_job_whose_suggestion_applies_as_a_new_version(client: TestClient) -> None:
    r = client.post("/api/v1/advice", json={"plan": FAST, "limit_deg": 5.0})
    assert r.status_code == 202, r.text
    job = r.json()
    assert job["status"] in ("queued", "running") and r.headers["location"].endswith(job["id"])
    done = wait_stopped(client, f"/api/v1/advice/{job['id']}")
    assert done["status"] == "done", done
    res = done["result"]
    assert res["current"]["passes"] is False and res["combined"]["passes"] is True
    assert res["damping"]["applicable"] is False
    assert res["magnetic_control"]["applicable"] is False
    sug = res["speeds"][0]
    assert 0.0 < sug["factor"] < 1.0 and sug["patch"][0]["op"] == "replace"
    # apply: a new version of the stored plan
    saved = client.post("/api/v1/plans", json={"plan": FAST}).json()
    put = client.put(f"/api/v1/plans/{saved['id']}", json={"plan": sug["plan"], "version": 1})
    assert put.status_code == 200 and put.json()["version"] == 2


def test_advice_refusals_name_the_field(client: TestClient) -> None:
    r = client.post("/api/v1/advice", json={"plan": FAST, "groups": {"A": ["nope"], "B": []}})
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["loc"][:2] == ["body", "groups"] and "step" in d["msg"]
    r = client.post("/api/v1/advice", json={"plan": FAST, "limit_deg": 120})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "limit_deg"]
    r = client.post("/api/v1/advice", json={"plan": FAST, "speed_steps": [3]})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "speed_steps", 0]
    assert client.get("/api/v1/advice/nope").status_code == 404


def test_a_cancelled_advice_never_becomes_done(client: TestClient) -> None:
    job = client.post("/api/v1/advice", json={"plan": FAST, "limit_deg": 5.0,
                                              "rtol": 1e-4}).json()
    c = client.delete(f"/api/v1/advice/{job['id']}")
    assert c.status_code == 200 and c.json()["status"] == "cancelled"
    assert wait_stopped(client, f"/api/v1/advice/{job['id']}")["status"] == "cancelled"


_STAMP = re.compile(rb"Generated [0-9T:+\-]+ ")


def test_the_report_is_standalone_and_reproducible(client: TestClient) -> None:
    saved = client.post("/api/v1/plans", json={"plan": FAST}).json()
    url = f"/api/v1/plans/{saved['id']}/report?version=1"
    a, b = client.get(url), client.get(url)
    assert a.status_code == 200, a.text
    assert a.headers["content-type"].startswith("text/html")
    text = a.text
    for part in ("Verdicts (paper Table 2)", "Stability map", "Time histories",
                 "The structure at its key steps", "Assumptions", "<svg", "not yet judged"):
        assert part in text, part
    # no external asset: nothing loaded by src/href (the SVGs' xmlns are names, not loads)
    assert not re.search(r"""(src|href)\s*=\s*["']?[a-z]*:?//""", text)
    assert "<link" not in text and "<script" not in text and "<img" not in text
    assert len(_STAMP.findall(a.content)) == 1
    assert _STAMP.sub(b"", a.content) == _STAMP.sub(b"", b.content)
    assert client.get(f"/api/v1/plans/{saved['id']}/report?version=9").status_code == 404


def test_the_report_includes_an_advice_of_this_plan_only(client: TestClient) -> None:
    saved = client.post("/api/v1/plans", json={"plan": FAST}).json()
    job = client.post("/api/v1/advice", json={"plan": FAST, "limit_deg": 5.0}).json()
    assert wait_stopped(client, f"/api/v1/advice/{job['id']}")["status"] == "done"
    r = client.get(f"/api/v1/plans/{saved['id']}/report?advice={job['id']}")
    assert r.status_code == 200 and "Safe speeds" in r.text
    other = client.post("/api/v1/plans", json={"plan": fig12_plan()}).json()
    r = client.get(f"/api/v1/plans/{other['id']}/report?advice={job['id']}")
    assert r.status_code == 409 and "another plan" in r.json()["detail"]


@pytest.mark.skipif(pdf.find_browser() is None, reason="no Chromium to print with")
def test_the_pdf_report_is_a_pdf(client: TestClient) -> None:
    saved = client.post("/api/v1/plans", json={"plan": FAST}).json()
    r = client.get(f"/api/v1/plans/{saved['id']}/report?format=pdf")
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "application/pdf" and r.content.startswith(b"%PDF")


def test_without_chromium_the_pdf_is_a_503_that_says_what_is_missing(
        client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pdf, "CANDIDATES", ("orbitwright-no-such-browser",))
    saved = client.post("/api/v1/plans", json={"plan": FAST}).json()
    r = client.get(f"/api/v1/plans/{saved['id']}/report?format=pdf")
    assert r.status_code == 503 and "Chromium" in r.json()["detail"]
    assert client.get(f"/api/v1/plans/{saved['id']}/report").status_code == 200


def test_the_reports_verdicts_are_the_assessments_with_the_plans_control(
        client: TestClient) -> None:
    """The report (built on a worker) judges the same runs as POST /api/v1/assess, the plan's
    magnetic control included, and states the control among its assumptions."""
    doc = dict(FAST, environment={
        "epoch_utc": "2026-03-20T00:00:00Z", "atmosphere": {"model": "none"},
        "control": {"law": "cross_product", "kp_n_m_rad": 150.0, "kd_n_m_s_rad": 1.8e5,
                    "dipole_limit_A_m2": 2000.0}})
    saved = client.post("/api/v1/plans", json={"plan": doc})
    assert saved.status_code == 201, saved.text
    page = client.get(f"/api/v1/plans/{saved.json()['id']}/report")
    assert page.status_code == 200, page.text
    assert "cross_product law, kp 150 N·m/rad" in page.text
    job = client.post("/api/v1/assess", json={"plan": doc}).json()
    done = wait_stopped(client, f"/api/v1/assess/{job['id']}")
    assert done["status"] == "done", done
    statuses = re.findall(r'<span class="(pass|warn|fail|not_judged)">', page.text)
    assert statuses == [r["status"] for r in done["result"]["verdicts"]]
    values = re.findall(r"leaves LVLH by at most ([0-9.]+)°", page.text)
    peak = done["result"]["simulation"]["peak_excursion_deg"]
    assert values and float(values[0]) == pytest.approx(peak, abs=0.05)


def test_the_advice_proposes_the_control_row_9_requires_and_the_assessment_passes_it(
        client: TestClient) -> None:
    """The flagship without its control: under the limit already, but solar pressure exceeds
    gravity gradient, so the advice proposes the paper's law with the smallest dipole limit
    at which it never saturates; applied, the assessment's row 9 passes (it failed
    without)."""
    doc = client.get("/api/v1/presets/sps2000-c1-c2-c3").json()
    del doc["environment"]["control"]
    r = client.post("/api/v1/advice", json={"plan": doc, "speed_steps": [], "damping": False})
    assert r.status_code == 202, r.text
    done = wait_stopped(client, f"/api/v1/advice/{r.json()['id']}")
    assert done["status"] == "done", done
    mag = done["result"]["magnetic_control"]
    assert mag["applicable"] is True and mag["law"] == "paper_pitch", mag
    assert mag["dipole_limit_A_m2"] > 0.0 and "never saturates" in mag["why"]
    assert mag["patch"][0]["path"] == "/environment/control"
    for plan, status in ((doc, "fail"), (mag["plan"], "pass")):
        job = client.post("/api/v1/assess", json={"plan": plan})
        assert job.status_code == 202, job.text
        out = wait_stopped(client, f"/api/v1/assess/{job.json()['id']}")
        assert out["status"] == "done", out
        rows = {x["id"]: x for x in out["result"]["verdicts"]}
        assert rows["disturbance"]["status"] == status, rows["disturbance"]["why"]
