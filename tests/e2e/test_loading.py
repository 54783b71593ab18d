"""Loading the dashboard (issue 14, item 8): the first verdict waits only for the plan of the
link and its analysis — not for the preset list, the OpenAPI document (the store's probe) or
Plotly, which the map needs and which loads after the verdict."""

from __future__ import annotations

from playwright.sync_api import Page, Route, expect

HELD = ("/openapi.json", "/api/v1/presets", "/assets/plotly")


def test_the_verdicts_are_drawn_before_the_preset_list_the_openapi_document_and_plotly(
        page: Page, dashboard: str) -> None:
    held: list[Route] = []

    def hold(route: Route) -> None:
        held.append(route)  # answered once the verdicts are drawn

    def waits(url: str) -> bool:
        return url.endswith(HELD[:2]) or HELD[2] in url

    page.route(waits, hold)
    page.goto(f"{dashboard}/?preset=sps2000-c1-c2-c3", timeout=180_000)
    expect(page.locator("#verdict-table tr[data-row]")).to_have_count(11, timeout=180_000)
    expect(page.locator("#verdicts")).to_have_attribute("aria-busy", "false")
    expect(page.locator("#timeline .cell")).to_have_count(14)
    # what waits: the map (Plotly), the preset list, the store's probe
    assert {r.request.url.split("?")[0].rsplit("/", 1)[-1].split("-")[0] for r in held} >= {
        "openapi.json", "presets", "plotly"}, [r.request.url for r in held]
    expect(page.locator("#map-plot")).to_have_attribute("aria-busy", "true")
    assert page.locator("#map-plot .main-svg").count() == 0
    expect(page.locator("#preset option")).to_have_count(1)  # "Load a preset…" only
    for r in held:
        r.continue_()
    page.unroute(waits, hold)
    expect(page.locator("#map-plot .main-svg").first).to_be_attached(timeout=180_000)
    expect(page.locator("#map-plot")).to_have_attribute("aria-busy", "false", timeout=180_000)
    expect(page.locator("#preset option")).not_to_have_count(1)
    expect(page.locator("#save")).to_be_enabled()


def test_the_parts_forms_are_built_when_the_structure_is_opened_by_keyboard(
        page: Page, dashboard: str) -> None:
    # nothing of the collapsed structure at t = 0 is built before the first verdict; opening it
    # (Enter on its summary) builds every part's form with the ids the editor always had
    page.goto(f"{dashboard}/?preset=sps2000-c1-c2-c3", timeout=180_000)
    expect(page.locator("#verdict-table tr[data-row]")).to_have_count(11, timeout=180_000)
    summary = page.locator("#components > summary")
    expect(summary).to_contain_text("11 components")
    cards = page.locator('#components li[data-kind="component"]')
    assert cards.count() == 0
    summary.focus()
    page.keyboard.press("Enter")
    expect(cards).to_have_count(11)
    mass = page.locator("#f-components_0_mass_kg")
    expect(mass).to_be_visible()
    before = mass.input_value()
    mass.fill("-1")
    mass.press("Enter")
    expect(page.locator("#f-components_0_mass_kg-err")).not_to_have_text("")
    page.keyboard.press("Control+z")
    expect(page.locator("#f-components_0_mass_kg")).to_have_value(before)
    # closed and opened again: the forms stay (one build per render of the plan)
    summary.click()
    summary.click()
    expect(cards).to_have_count(11)
