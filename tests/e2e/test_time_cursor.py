"""One time cursor (issue 14 item 3): a click on a simulation plot moves the map's instant,
the timeline's step, the 3D view's slider and every plot's cursor line; playing the 3D view
moves the cursor in the plots; "Show this attitude in the 3D view" switches to the view and
says what it shows."""

from __future__ import annotations

import itertools
import re
from urllib.parse import parse_qs, urlparse

from playwright.sync_api import Page, expect

from tests.e2e.conftest import artifact, expect_simulation, open_dashboard

CURSORS = """() => [...document.querySelectorAll('#sim-plots .sim-plot')].map(el =>
    (el.layout.shapes || []).filter(s => s.name === 'cursor').map(s => s.x0))"""


def _instant(page: Page) -> int | None:
    """The instant in the page's address (the app writes it on every move)."""
    i = parse_qs(urlparse(page.url).query).get("i")
    return int(i[0]) if i else None


def _cursor_x(page: Page) -> float:
    """The x of the cursor line, the same on every plot."""
    xs = page.evaluate(CURSORS)
    assert all(len(x) == 1 for x in xs), xs
    assert len({x[0] for x in xs}) == 1, xs
    return float(xs[0][0])


def test_one_cursor_moves_every_view(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3&tab=simulation")
    analysis = page.request.post(f"{dashboard}/api/v1/analyze", data={
        "plan": page.request.get(f"{dashboard}/api/v1/presets/sps2000-c1-c2-c3").json()}).json()
    t_s = analysis["samples"]["t_s"]
    page.fill("#sim-t-end", "2")  # the build (1.9 h): every instant of the analysis
    page.click("#sim-run")
    expect_simulation(page, "done", timeout_ms=300_000)
    page.wait_for_function("() => [...document.querySelectorAll('#sim-plots .sim-plot')]"
                           ".every(el => el.dataset.drawn === 'true')")
    # as opened: the end (the map's marker of the instant shown; the 3D view, whose slider
    # follows it, loads when it is first shown at this width)
    star = page.evaluate("document.getElementById('map-plot').data"
                         ".find(t => t.name === 'instant shown').x[0]")
    assert star == analysis["samples"]["k_roll"][-1]

    # a click at a third of the attitude plot's width: every view goes there
    page.locator("#sim-plot-attitude").scroll_into_view_if_needed()
    box = page.locator("#sim-plot-attitude .nsewdrag").first.bounding_box()
    assert box is not None
    at = (box["x"] + box["width"] / 3, box["y"] + box["height"] / 2)
    page.mouse.move(*at)  # as a planner does: the hover label first, then the click
    expect(page.locator("#sim-plot-attitude .hoverlayer .hovertext").first).to_be_visible()
    page.mouse.click(*at)
    page.wait_for_function("() => /[?&]i=\\d+/.test(location.search)")
    i = _instant(page)
    assert i is not None and 0 < i < len(t_s) - 1
    x = _cursor_x(page)
    orbit_s = analysis["orbit"]["period_s"]
    assert abs(x * orbit_s - t_s[i]) <= max(abs(b - a) for a, b in itertools.pairwise(t_s))
    step = analysis["samples"]["step_index"][i]
    expect(page.locator("#sim-cursor")).to_contain_text(f"step {step}")
    star = page.evaluate("document.getElementById('map-plot').data"
                         ".find(t => t.name === 'instant shown').x[0]")
    assert star == analysis["samples"]["k_roll"][i]
    expect(page.locator(f"#timeline [aria-label^='step {step} ']")).to_have_class(
        re.compile(r"\bselected\b"))

    # the 3D view: "Show this attitude" switches to it and says what it shows; playing it
    # moves the cursor in the plots
    page.locator("#sim-3d").dispatch_event("click")
    expect(page.locator("#tab-view3d")).to_have_attribute("aria-selected", "true")
    # opening the view starts a viser server: slow on a busy machine
    expect(page.locator("#attitude-note")).to_contain_text("run 1: kinematic", timeout=90_000)
    expect(page.locator("#attitude-note")).to_contain_text("follows the time cursor")
    # the 3D view, loaded now, starts at the cursor's instant
    expect(page.locator("#instant-slider")).to_have_value(str(i))
    # (dispatched: the software-rendered WebGL frame keeps a busy page from "stable")
    page.locator("#play").dispatch_event("click")
    page.wait_for_function(f"() => !/[?&]i={i}(&|$)/.test(location.search)")
    page.locator("#play").dispatch_event("click")
    expect(page.locator("#play")).to_have_attribute("aria-pressed", "false")
    page.locator("#tab-simulation").dispatch_event("click")
    j = _instant(page)
    assert j is not None
    page.wait_for_function(f"""() => {{
        const s = document.getElementById('sim-plot-attitude').layout.shapes
            .find(s => s.name === 'cursor');
        return Math.abs(s.x0 * {orbit_s} - {t_s[j]}) < 1e-6; }}""")
    page.locator("#panel-simulation").screenshot(path=artifact("e2e-time-cursor.png"))
