"""The Advice panel: run it on a failing order of SPS2000 with its base-body steps marked as
reorderable groups, apply the best order (a new version of the stored plan) and see the
mass-distribution verdict change; the report of that version opens."""

from __future__ import annotations

import re

from playwright.sync_api import Page, expect

from tests.e2e.conftest import wait_until_drawn

MOIR = '#verdicts tr[data-criterion="moir_stable"]'


def test_apply_the_best_order_and_open_the_report(page: Page, dashboard: str) -> None:
    # a generous bound on the first load: on a busy machine it took longer than the 30 s default
    page.goto(f"{dashboard}/?preset=sps2000-c1-c3-c2", timeout=180_000)
    wait_until_drawn(page)
    expect(page.locator(MOIR)).to_have_attribute("data-status", "fail")
    # steps 0 C1, 1 C3, 2-3 C2a/C2b: three groups, six orders; no speed or damping search
    page.uncheck("#advice-speeds")
    page.uncheck("#advice-damping")
    page.fill("#advice-groups", "C1: 0\nC3: 1\nC2: 2, 3")
    page.click("#advice-run")
    expect(page.locator("#advice-status")).to_have_text(re.compile(r"^done"), timeout=600_000)
    best = page.locator('#advice-list li[data-suggestion="order-1"]')
    expect(best).to_contain_text("C1 → C2 → C3")
    best.locator("button.advice-apply").click()
    expect(page.locator("#advice-status")).to_have_text("applied: saved as version 1")
    wait_until_drawn(page)
    expect(page.locator(MOIR)).to_have_attribute("data-status", "pass")
    assert re.search(r"plan=[0-9a-f-]+", page.url), page.url

    with page.context.expect_page(timeout=300_000) as opened:
        page.click("#report-html")
    report = opened.value
    report.wait_for_load_state()
    expect(report.locator("h1")).to_contain_text("Construction stability report")
    expect(report.locator("body")).to_contain_text("version 1")
    report.close()


def test_apply_the_smallest_dipole(page: Page, dashboard: str) -> None:
    """The fast Fig. 12 transport with an environment peaks above 6°: the advice's
    cross-product torquer search finds the smallest dipole limit that keeps it under, and
    "Apply" stores it as the plan's environment.control (a new version)."""
    import httpx

    from tests.utils.octopus import PERIOD_S, fig12_plan

    doc = fig12_plan(move_s=0.02 * PERIOD_S)
    doc["environment"] = {"epoch_utc": "2026-03-20T00:00:00Z", "atmosphere": {"model": "none"}}
    saved = httpx.post(f"{dashboard}/api/v1/plans", json={"plan": doc}, timeout=60).json()
    page.goto(f"{dashboard}/?plan={saved['id']}", timeout=180_000)
    wait_until_drawn(page)
    page.uncheck("#advice-speeds")
    page.uncheck("#advice-damping")
    page.fill("#advice-limit", "6")
    page.select_option("#advice-law", "cross_product")
    page.click("#advice-run")
    # generous bound: about ten controlled simulations on a busy machine
    expect(page.locator("#advice-status")).to_have_text(re.compile(r"^done"), timeout=900_000)
    item = page.locator('#advice-list li[data-suggestion="magnetic"]')
    expect(item).to_contain_text(re.compile(r"cross_product law, dipole ≤ [0-9.e+]+ A·m²"))
    item.locator("button.advice-apply").click()
    expect(page.locator("#advice-status")).to_have_text(
        f"applied: saved as version {saved['version'] + 1}")
    stored = httpx.get(f"{dashboard}/api/v1/plans/{saved['id']}", timeout=60).json()
    control = stored["plan"]["environment"]["control"]
    assert control["law"] == "cross_product" and control["dipole_limit_A_m2"] > 0.0
