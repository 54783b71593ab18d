"""Run a simulation from the dashboard: progress, plots, CSV export, cancel; the attitude as
continuous angles with the axis deviation and the run's own verdicts (issue 14 item 1), the
initial perturbation (item 2)."""

from __future__ import annotations

import itertools
import time

from playwright.sync_api import Page, expect

from tests.e2e.conftest import FINISHED, artifact, expect_simulation, open_dashboard


def _progress_until_finished(page: Page, timeout_s: float = 120.0) -> list[float]:
    seen: list[float] = []
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        seen.append(float(page.locator("#sim-progress").evaluate("e => e.value")))
        if FINISHED.match(page.locator("#sim-progress-text").inner_text()):
            return seen
        time.sleep(0.1)
    raise AssertionError(f"the simulation did not finish; progress seen {seen[-5:]}")


def test_a_simulation_runs_with_progress_and_gives_plots(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3&tab=simulation")
    expect(page.locator("#sim-message")).not_to_contain_text("not available")
    page.fill("#sim-t-end", "30")  # hours: the build (1.9 h) then free libration
    page.click("#sim-run")
    seen = _progress_until_finished(page)
    expect_simulation(page, "done")
    assert any(0.0 < p < 1.0 for p in seen), seen  # progress was shown on the way
    assert seen[-1] == 1.0
    for key in ("attitude", "excursion", "rates", "inertia", "offset", "torques"):
        expect(page.locator(f"#sim-plot-{key} .main-svg").first).to_be_visible()
    traces = page.evaluate("document.getElementById('sim-plot-attitude').data.map(t => t.name)")
    assert traces == ["roll", "pitch", "yaw"]
    # the inertia on a logarithmic axis in kg·m² (not "2B")
    yaxis = page.evaluate(
        "(() => { const a = document.getElementById('sim-plot-inertia').layout.yaxis;"
        " return [a.type, a.title.text]; })()")
    assert yaxis == ["log", "kg·m²"]
    csv = page.request.get(dashboard + str(page.locator("#sim-csv").get_attribute("href")))
    assert csv.ok and csv.headers["content-type"].startswith("text/csv")
    assert csv.text().splitlines()[0].startswith("t_s,t_orbits,step_index,roll_deg")
    with page.expect_download() as dl:
        page.get_by_role(
            "button", name="export Attitude relative to LVLH (3-2-1, continuous) as PNG").click()
    assert dl.value.suggested_filename == "simulation-attitude.png"
    page.locator("#panel-simulation").screenshot(path=artifact("e2e-simulation.png"))

    # the simulated attitude goes to this tab's 3D view
    page.click("#sim-3d")
    expect(page.locator("#attitude-note")).to_contain_text("Attitude: simulated (kinematic")
    view_id = page.locator("#viser-frame").get_attribute("data-view")
    v = page.request.get(f"{dashboard}/api/v1/viewer/views/{view_id}").json()
    assert v["attitude"] is True


def test_a_running_simulation_can_be_cancelled(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3&tab=simulation")
    page.fill("#sim-t-end", "2000")  # 1142 orbits: above the service's limit
    page.click("#sim-run")
    expect(page.locator("#sim-message")).to_contain_text("above the limit of 500 orbits")
    page.fill("#sim-t-end", "200")  # about ten seconds of work
    page.click("#sim-run")
    expect_simulation(page, "running")
    page.click("#sim-cancel")
    expect_simulation(page, "cancelled")
    expect(page.locator("#sim-run")).to_be_enabled()
    expect(page.locator("#sim-plots .plot")).to_have_count(0)


PLOT_XS = """() => [...document.querySelectorAll('#sim-plots .sim-plot')].map(
    el => [el.id, el.layout.xaxis.title.text, el.data[0].x.length])"""


def test_the_unstable_order_shows_continuous_angles_beside_its_own_verdicts(
        page: Page, dashboard: str) -> None:
    """C1 → C3 → C2 tumbles in pitch: the 3-2-1 angles must not jump ±180° (a tumble drawn
    where there is none), the axis deviation crosses the 90° band and the tab's verdicts say
    FAIL with the time of the tumble, never an unqualified PASS."""
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c3-c2&tab=simulation")
    expect(page.locator("#sim-not-judged")).to_contain_text("not yet judged")
    page.click("#sim-run")
    expect_simulation(page, "done", timeout_ms=300_000)
    att = page.evaluate("document.getElementById('sim-plot-attitude').data.map(t => t.y)")
    roll, pitch, yaw = att
    for series in (roll, yaw):  # raw 3-2-1 angles jump by 180° where pitch passes ±90°
        steps = [abs(b - a) for a, b in itertools.pairwise(series)
                 if a is not None and b is not None]
        assert max(steps) < 90.0, max(steps)
    assert max(abs(p) for p in pitch) > 90.0  # the tumble, continuously
    dev = page.evaluate("document.getElementById('sim-plot-excursion').data[0].y")
    assert max(dev) > 90.0
    bands = page.evaluate("document.getElementById('sim-plot-excursion').layout.shapes"
                          ".filter(s => s.type === 'rect').map(s => [s.y0, s.y1])")
    assert bands == [[60, 90], [90, 180]]
    expect(page.locator("#sim-verdict-excursion .badge")).to_have_text("FAIL")
    expect(page.locator("#sim-verdict-tumble")).to_contain_text("tumbles at")
    expect(page.locator("#sim-verdicts .badge.pass")).to_have_count(0)
    # one time unit for every plot, chosen once (and kept for the next visit)
    assert {x[1] for x in page.evaluate(PLOT_XS)} == {"time (orbits)"}
    page.select_option("#sim-time-unit", "min")
    page.wait_for_function("() => [...document.querySelectorAll('#sim-plots .sim-plot')]"
                           ".every(el => el.layout && el.layout.xaxis.title.text === 'time (min)')")
    end_min = page.evaluate("Math.max(...document.getElementById('sim-plot-attitude').data[0].x)")
    assert 300 < end_min < 350  # 5.4 h
    page.locator("#panel-simulation").screenshot(path=artifact("e2e-simulation-c1-c3-c2.png"))
    # the unit chosen stays chosen
    page.reload()
    expect(page.locator("#sim-time-unit")).to_have_value("min")


def test_the_initial_perturbation_is_offered_and_stated(page: Page, dashboard: str) -> None:
    """From an exact equilibrium roll and yaw stay at zero for ever; the default (the API's
    small seeded offset) excites them, and the run note says so."""
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c3-c2&tab=simulation")
    expect(page.locator("#sim-perturb")).to_be_checked()
    expect(page.locator("#sim-perturb-angle")).to_have_value("0.01")
    expect(page.locator("#sim-perturb-rate")).to_have_value("0.00001")
    expect(page.locator("#sim-perturb-seed")).to_have_value("0")

    def roll_yaw_peak() -> float:
        att = page.evaluate("document.getElementById('sim-plot-attitude').data.map(t => t.y)")
        return max(abs(v) for s in (att[0], att[2]) for v in s if v is not None)

    page.click("#sim-run")
    expect_simulation(page, "done", timeout_ms=300_000)
    expect(page.locator("#sim-note")).to_contain_text(
        "initial state perturbed by 0.01°, 1.0e−5 °/s (seed 0)")
    perturbed = roll_yaw_peak()
    page.uncheck("#sim-perturb")
    expect(page.locator("#sim-perturb-angle")).to_be_disabled()
    page.click("#sim-run")
    expect_simulation(page, "done", timeout_ms=300_000)
    expect(page.locator("#sim-note")).not_to_contain_text("perturbed")
    assert roll_yaw_peak() < 1e-6
    assert perturbed > 1e-3
    page.check("#sim-perturb")
    page.fill("#sim-perturb-angle", "20")
    page.click("#sim-run")
    expect(page.locator("#sim-message")).to_have_text(
        "perturbation angle (deg): a number from 0 to 10")
