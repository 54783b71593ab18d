"""No lost work: a draft of the unsaved edits per tab, offered after a reload; a warning
before leaving with unsaved edits; a field says when its value is not applied yet and when
the map is waiting for it; the views say they show the last valid plan (issue 14, item 6)."""

from __future__ import annotations

from playwright.sync_api import Dialog, Page, Route, expect

from tests.e2e.conftest import artifact, new_analysis, open_dashboard, wait_until_drawn

DRAFT_HAS = """(name) => Object.keys(localStorage).some((k) => k.startsWith('orbitwright.draft.')
    && (localStorage.getItem(k) || '').includes(name))"""


def test_a_reload_offers_to_restore_the_unsaved_edits(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    dialogs: list[str] = []

    def answer(d: Dialog) -> None:
        dialogs.append(d.type)
        d.accept()

    page.on("dialog", answer)
    name = page.locator("#f-name")
    with new_analysis(page):
        name.fill("SPS2000, my unsaved edit")
        name.press("Enter")
    page.wait_for_function(DRAFT_HAS, arg="SPS2000, my unsaved edit")

    page.reload()
    assert dialogs == ["beforeunload"], dialogs  # leaving with unsaved edits asks first
    wait_until_drawn(page)
    offer = page.locator("#draft-offer")
    expect(offer).to_be_visible()
    expect(offer).to_contain_text("Unsaved edits of “SPS2000, my unsaved edit”")
    expect(offer).to_contain_text("just now")
    page.screenshot(path=artifact("e2e-draft-offer.png"))
    with new_analysis(page):
        page.click("#draft-restore")
    expect(offer).to_be_hidden()
    expect(page.locator("#f-name")).to_have_value("SPS2000, my unsaved edit")
    expect(page.locator("#plan-title")).to_have_text("SPS2000, my unsaved edit •")
    # one undo step back to the preset as it was opened
    with new_analysis(page):
        page.click("#undo")
    expect(page.locator("#plan-title")).not_to_contain_text("•")


def test_no_warning_and_no_offer_without_unsaved_edits(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    dialogs: list[str] = []
    page.on("dialog", lambda d: (dialogs.append(d.type), d.accept()))
    name = page.locator("#f-name")
    original = name.input_value()
    with new_analysis(page):
        name.fill("an edit undone")
        name.press("Enter")
    with new_analysis(page):
        page.click("#undo")
    expect(name).to_have_value(original)
    page.wait_for_function(f"() => !({DRAFT_HAS})('an edit undone')")
    page.reload()
    wait_until_drawn(page)
    assert dialogs == [], dialogs
    expect(page.locator("#draft-offer")).to_be_hidden()


def test_a_field_says_whether_its_value_is_applied(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    held: list[Route] = []
    page.route("**/api/v1/analyze", lambda r: held.append(r))
    altitude = page.locator("#f-orbit_altitude_km")
    pending = page.locator("#f-orbit_altitude_km-pending")
    altitude.fill("1001")
    expect(pending).to_have_text("not applied yet: press Enter or leave the field")
    altitude.press("Enter")
    expect(pending).to_have_text("applied: updating the map and verdicts…")
    expect(page.locator("#verdicts")).to_have_attribute("aria-busy", "true")
    for r in held:
        r.continue_()
    page.unroute("**/api/v1/analyze")
    wait_until_drawn(page)
    expect(pending).to_have_text("")


def test_the_views_say_they_show_the_last_valid_plan(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    banner = page.locator("#stale-banner")
    expect(banner).to_be_hidden()
    page.click("#components > summary")
    mass = page.locator("#f-components_0_mass_kg")
    with new_analysis(page):
        mass.fill("-5")
        mass.press("Tab")
    expect(banner).to_be_visible()
    expect(banner).to_contain_text("the map, the verdicts and the plots show the last valid plan")
    page.screenshot(path=artifact("e2e-last-valid-plan.png"))
    with new_analysis(page):
        page.click("#undo")
    expect(banner).to_be_hidden()
