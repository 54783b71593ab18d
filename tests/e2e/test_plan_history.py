"""Conflicts and history: the 409 dialog shows the fields each side changed and merges the
changes that do not overlap; the Open dialog gives each plan's history (list, compare,
restore) and delete, with human times (issue 14, item 7)."""

from __future__ import annotations

import re

import httpx
from playwright.sync_api import Page, expect

from tests.e2e.conftest import artifact, new_analysis, open_dashboard


def saved_plan_id(page: Page) -> str:
    page.click("#save")
    expect(page.locator("#store-note")).to_have_text("saved as version 1")
    m = re.search(r"plan=([0-9a-f-]+)", page.url)
    assert m, page.url
    return m.group(1)


def their_edit(dashboard: str, plan_id: str, **changes: object) -> None:
    """Another planner saves version 2, made from version 1."""
    theirs = httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()
    for path, value in changes.items():
        doc = theirs["plan"]
        *head, last = path.split("__")
        for k in head:
            doc = doc[k]
        doc[last] = value
    r = httpx.put(f"{dashboard}/api/v1/plans/{plan_id}",
                  json={"plan": theirs["plan"], "version": 1}, timeout=60)
    assert r.status_code == 200 and r.json()["version"] == 2, r.text


def my_name_edit(page: Page, name: str) -> None:
    field = page.locator("#f-name")
    with new_analysis(page):
        field.fill(name)
        field.press("Enter")


def test_a_conflict_keeps_both_sides_changes(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c3-c1-c2")
    plan_id = saved_plan_id(page)
    their_edit(dashboard, plan_id, orbit__altitude_km=1100)
    my_name_edit(page, "SPS2000, my edit")
    page.click("#save")
    table = page.locator("#conflict-diff")
    expect(table.locator("tr[data-path=name]")).to_contain_text("SPS2000, my edit")
    expect(table.locator("tr[data-path=name]")).to_have_attribute("data-change", "mine")
    theirs = table.locator("tr[data-path='orbit.altitude_km']")
    expect(theirs).to_have_attribute("data-change", "theirs")
    expect(theirs).to_contain_text("orbit › orbit altitude")
    expect(theirs).to_contain_text("1100")
    expect(page.locator("#dialog")).to_contain_text("in different fields: both can be kept")
    page.locator("#dialog").screenshot(path=artifact("e2e-conflict-merge.png"))
    with new_analysis(page):
        page.click("#conflict-mine")
    expect(page.locator("#store-note")).to_have_text("merged with version 2 and saved as version 3")
    stored = httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()
    assert stored["version"] == 3
    assert stored["plan"]["name"] == "SPS2000, my edit"
    assert stored["plan"]["orbit"]["altitude_km"] == 1100  # their change is not dropped
    expect(page.locator("#f-orbit_altitude_km")).to_have_value("1100")
    expect(page.locator("#plan-title")).not_to_contain_text("•")


def test_a_field_both_changed_is_chosen(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c3-c1-c2")
    plan_id = saved_plan_id(page)
    their_edit(dashboard, plan_id, name="SPS2000, their name", orbit__altitude_km=1100)
    my_name_edit(page, "SPS2000, my name")
    page.click("#save")
    row = page.locator("#conflict-diff tr[data-path=name]")
    expect(row).to_have_attribute("data-change", "conflict")
    expect(page.locator("#dialog")).to_contain_text("You both changed 1 field")
    row.get_by_label("theirs").check()
    page.click("#conflict-mine")
    expect(page.locator("#store-note")).to_contain_text("saved as version 3")
    stored = httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()["plan"]
    assert stored["name"] == "SPS2000, their name" and stored["orbit"]["altitude_km"] == 1100


def test_history_compare_restore_and_delete(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    original = page.locator("#f-name").input_value()
    plan_id = saved_plan_id(page)
    my_name_edit(page, "SPS2000, second save")
    page.click("#save")
    expect(page.locator("#store-note")).to_have_text("saved as version 2")

    page.click("#open")
    entry = page.locator(f"#plan-list li[data-plan='{plan_id}']")
    expect(entry).to_contain_text("version 2 · saved just now")
    entry.get_by_role("button", name="History").click()
    revisions = page.locator("#revision-list")
    expect(revisions.locator("li[data-version='2']")).to_contain_text("current")
    expect(revisions.locator("li[data-version='1']")).to_contain_text("created just now")
    page.click("#revision-compare-1")
    diff = page.locator("#revision-diff")
    expect(diff.locator("tr")).to_have_count(2)  # the header and the name
    expect(diff.locator("tr[data-path=name]")).to_contain_text(original)
    expect(diff.locator("tr[data-path=name]")).to_contain_text("SPS2000, second save")
    page.locator("#dialog").screenshot(path=artifact("e2e-plan-history.png"))
    with new_analysis(page):
        page.click("#revision-restore-1")
    expect(page.locator("#store-note")).to_have_text("version 1 restored as version 3")
    expect(page.locator("#f-name")).to_have_value(original)
    expect(revisions.locator("li[data-version='3']")).to_contain_text("restored from version 1")
    assert httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).json()["version"] == 3

    page.on("dialog", lambda d: d.accept())  # "Delete … from the list?"
    page.click("#history-back")
    entry = page.locator(f"#plan-list li[data-plan='{plan_id}']")
    entry.get_by_role("button", name="Delete").click()
    expect(page.locator("#store-note")).to_contain_text("deleted")
    expect(page.locator(f"#plan-list li[data-plan='{plan_id}']")).to_have_count(0)
    assert httpx.get(f"{dashboard}/api/v1/plans/{plan_id}", timeout=60).status_code == 404
    # the page now holds the only copy: unsaved work
    expect(page.locator("#plan-title")).to_contain_text("•")
