"""Save to and open from the plan store; a stale save is shown as a conflict to resolve."""

from __future__ import annotations

import re

import httpx
from playwright.sync_api import Page, expect

from tests.e2e.conftest import open_dashboard


def test_save_open_and_resolve_a_conflict(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c3-c1-c2")
    page.click("#save")
    expect(page.locator("#store-note")).to_have_text("saved as version 1")
    m = re.search(r"plan=([0-9a-f-]+)", page.url)
    assert m, page.url
    plan_id = m.group(1)

    # another planner saves a new version of the same plan meanwhile
    theirs = httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()
    theirs["plan"]["name"] = "SPS2000, their edit"
    r = httpx.put(f"{dashboard}/api/v1/plans/{plan_id}",
                  json={"plan": theirs["plan"], "version": 1}, timeout=60)
    assert r.status_code == 200 and r.json()["version"] == 2

    name = page.locator("#f-name")
    name.fill("SPS2000, my edit")
    name.press("Enter")
    page.click("#save")
    dialog = page.locator("#dialog")
    expect(dialog).to_contain_text("changed elsewhere")
    expect(dialog).to_contain_text("the store now holds version 2")
    # both changed the name: mine is kept unless the planner picks theirs
    row = dialog.locator("#conflict-diff tr[data-path=name]")
    expect(row).to_have_attribute("data-change", "conflict")
    page.click("#conflict-mine")
    expect(page.locator("#store-note")).to_contain_text("as version 3")
    stored = httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()
    assert stored["version"] == 3 and stored["plan"]["name"] == "SPS2000, my edit"

    # open it again from the store list, in a fresh tab
    other = page.context.new_page()
    open_dashboard(other, dashboard, "?preset=sps2000-c1-c2-c3")
    other.click("#open")
    other.locator("#dialog").get_by_role("button", name="SPS2000, my edit").first.click()
    expect(other.locator("#plan-title")).to_contain_text("SPS2000, my edit")
    expect(other.locator("#step-0 .step-name")).to_contain_text("C3 extension")
    assert f"plan={plan_id}" in other.url
    other.close()
