"""The space environment in the dashboard: the environment panel edits the plan, the
disturbance table and its verdicts, the environment torques and the control law in the
Simulation tab with eclipse bands on its plots."""

from __future__ import annotations

from playwright.sync_api import Page, expect

from tests.e2e.conftest import expect_simulation, open_dashboard


def test_environment_panel_disturbance_table_and_simulation(page: Page, dashboard: str) -> None:
    # a preset without an environment (the flagship carries one)
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c3-c2&tab=stability")
    # without an environment the table says what it needs
    page.click("#dist-run")
    expect(page.locator("#dist-message")).to_contain_text("needs the plan's environment")
    page.locator("#env-panel summary").click()
    page.check("#env-on")
    expect(page.locator("#env-epoch")).to_be_visible()
    page.fill("#env-epoch", "2025-03-20T09:00:00Z")
    page.locator("#env-epoch").dispatch_event("change")
    page.select_option("#env-eclipse", "cylindrical")
    page.select_option("#env-atmosphere", "none")
    # the table's answer is the event waited for (503s while the page's own analyses hold
    # every heavy slot are retried by the client); its bound only catches a hang
    with page.expect_response(lambda r: r.url.endswith("/api/v1/disturbances")
                              and r.status == 200, timeout=300_000):
        page.click("#dist-run")
    rows = page.locator("#dist-table tbody tr")
    expect(rows.first).to_be_visible()
    assert rows.count() >= 2
    expect(page.locator("#dist-control")).to_contain_text("ontrol required")
    expect(page.locator("#dist-resonance")).to_be_visible()
    # the Simulation tab: solar pressure and the paper's law; eclipse bands on the plots
    page.click("#tab-simulation")
    page.check("#sim-torque-solar_pressure")
    page.select_option("#sim-control-law", "paper_pitch")
    page.fill("#sim-control-kd", "1e6")
    page.fill("#sim-control-limit", "1e7")
    page.fill("#sim-t-end", "3")
    page.click("#sim-run")
    expect_simulation(page, "done", timeout_ms=300_000)
    traces = page.evaluate(
        "document.getElementById('sim-plot-torques').data.map(t => t.name)")
    assert any("solar" in t for t in traces) and any("control" in t for t in traces), traces
    bands = page.evaluate(
        "(document.getElementById('sim-plot-attitude').layout.shapes || [])"
        ".filter(s => s.name === 'eclipse').length")
    assert bands >= 1
