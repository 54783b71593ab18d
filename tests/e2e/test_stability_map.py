"""Load the SPS2000 preset, reorder two steps, and see the trajectory and the verdicts change."""

from __future__ import annotations

import re
from typing import Any

import httpx
from playwright.sync_api import Page, expect

from tests.e2e.conftest import artifact, new_analysis, open_dashboard

STEP_ENDS = """() => {
  const d = document.getElementById('map-plot').data;
  const t = d.find((x) => x.name === 'step ends');
  return t ? [t.x, t.y] : null;
}"""


def _verdicts(page: Page) -> dict[str, str]:
    rows = page.locator("#verdicts table.verdicts tbody tr")
    out = {}
    for i in range(rows.count()):
        r = rows.nth(i)
        out[str(r.get_attribute("data-criterion"))] = str(r.get_attribute("data-status"))
    return out


def test_reordering_c3_first_changes_the_trajectory_and_the_verdicts(
        page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    expect(page.locator("#plan-title")).to_contain_text("C1 → C2 → C3")
    expect(page.locator("#steps > li")).to_have_count(14)
    assert _verdicts(page)["moir_stable"] == "pass"
    expect(page.locator("#timeline .cell.fail")).to_have_count(0)
    before: Any = page.evaluate(STEP_ENDS)

    # drag step 3 (C3, the N-S extension) by its handle onto step 0: order C3 → C1 → C2
    with new_analysis(page):
        page.locator("#step-3 .handle").drag_to(page.locator("#step-0"))
    expect(page.locator("#step-0 .step-name")).to_contain_text("C3 extension")
    expect(page.locator("#step-1 .step-name")).to_contain_text("C1 vertical")

    assert _verdicts(page)["moir_stable"] == "fail"
    expect(page.locator("#timeline .cell.fail").first).to_be_visible()
    assert page.locator("#timeline .cell[data-step='0']").get_attribute("data-status") == "fail"
    after: Any = page.evaluate(STEP_ENDS)
    assert before is not None and after is not None
    assert after != before  # the MOIR at the step ends moved
    assert abs(after[0][0] - before[0][0]) > 0.01

    # the reordered plan is the C3 → C1 → C2 preset: overlaid, the two trajectories coincide
    page.select_option("#overlay-preset", "sps2000-c3-c1-c2")
    page.click("#overlay-add")
    expect(page.locator("#overlays li")).to_have_count(1)
    same = page.evaluate("""() => {
      const d = document.getElementById('map-plot').data;
      const mine = d.find((x) => x.name === 'step ends');
      const other = d.find((x) => x.name.endsWith('step ends') && x !== mine);
      return mine.x.every((v, i) => Math.abs(v - other.x[i]) < 1e-12)
          && mine.y.every((v, i) => Math.abs(v - other.y[i]) < 1e-12);
    }""")
    assert same is True
    page.locator("#panel-stability").screenshot(path=artifact("e2e-stability-map.png"))

    # undo restores the order and the verdict
    with new_analysis(page):
        page.click("#undo")
    expect(page.locator("#step-3 .step-name")).to_contain_text("C3 extension")
    assert _verdicts(page)["moir_stable"] == "pass"


def test_selecting_a_step_highlights_it_and_the_link_reopens_it(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c3-c1-c2")
    page.click("#timeline .cell[data-step='1']")
    expect(page.locator("#step-1")).to_have_class("step selected")
    assert "step=1" in page.url
    page.wait_for_function("""() => document.getElementById('map-plot').data
        .some((t) => t.name === 'step 1 (selected)')""")
    highlighted = page.evaluate("""() => {
        const d = document.getElementById('map-plot').data;
        const sel = d.find((t) => t.name === 'step 1 (selected)');
        // the trajectory is drawn in pieces coloured by status ('trajectory stable', …)
        const path = d.find((t) => t.name.startsWith('trajectory '));
        return { width: sel.line.width, base: path.line.width, n: sel.x.length };
    }""")
    assert highlighted["width"] > highlighted["base"]
    assert highlighted["n"] == 1 + 50  # the step's 50 samples, from where step 0 ended
    # the worst-instant link of a failing verdict (Table 2 row 1, the mass distribution: the
    # MOIR leaves the stable region) selects its step and instant
    row = page.locator("#verdict-table tr[data-row='mass_distribution']")
    expect(row).to_have_attribute("data-status", "fail")
    link = row.locator("a.worst")
    where = re.match(r"step (\d+) ", link.inner_text())
    assert where is not None, link.inner_text()
    worst = int(where.group(1))
    link.click()
    assert f"step={worst}" in page.url

    link = page.url
    other = page.context.new_page()
    open_dashboard(other, link.split("/?")[0], "?" + link.split("?", 1)[1])
    expect(other.locator(f"#step-{worst}")).to_have_class("step selected")
    # the same instant: the map's marker of the instant shown is at the same point
    star = "() => { const t = document.getElementById('map-plot').data" \
        ".find((t) => t.name === 'instant shown'); return t ? [t.x[0], t.y[0]] : null; }"
    other.wait_for_function(star)
    assert other.evaluate(star) == page.evaluate(star)
    other.close()


PLOT = """(id) => {
  const gd = document.getElementById(id);
  const fl = gd._fullLayout;
  return { data: gd.data.map((t) => ({ name: t.name, x: t.x, y: t.y })),
           x: fl.xaxis.range, y: fl.yaxis.range, xlen: fl.xaxis._length, ylen: fl.yaxis._length,
           width: gd.clientWidth,
           annotations: (fl.annotations || []).map((a) => a.text) };
}"""


def _analysis(dashboard: str, preset: str) -> Any:
    plan = httpx.get(f"{dashboard}/api/v1/presets/{preset}", timeout=60).json()
    r = httpx.post(f"{dashboard}/api/v1/analyze", json={"plan": plan}, timeout=120)
    assert r.status_code == 200, r.text
    return r.json()


def test_the_map_colours_by_status_labels_every_area_and_never_clips(
        page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c3-c2")
    a = _analysis(dashboard, "sps2000-c1-c3-c2")
    s = a["samples"]
    plot: Any = page.evaluate(PLOT, "map-plot")
    traces = {t["name"]: t for t in plot["data"]}
    # every instant in the colour of its status, as the API judged it
    fails = sum(1 for k, st in zip(s["step_index"], s["status"], strict=True)
                if k >= 0 and st == "fail")
    assert fails > 0
    assert len(traces["unstable"]["x"]) == fails
    passes = sum(1 for k, st in zip(s["step_index"], s["status"], strict=True)
                 if k >= 0 and st == "pass")
    assert len(traces["stable (Lagrange)"]["x"]) == passes
    assert len(traces["step ends"]["x"]) == len(a["steps"])  # the numbered step markers
    # every area in view is labelled with the API's words, the unstable one included
    areas = httpx.get(f"{dashboard}/api/v1/stability-map", timeout=60).json()["areas"]
    assert "unstable: roll-yaw divergent" in plot["annotations"]
    assert set(plot["annotations"]) <= {x["label"] for x in areas}
    assert any(t.startswith("Lagrange region") for t in plot["annotations"])
    # nothing runs along an edge: every axis is padded by at least 5 % of its span
    for axis, col in (("x", "k_roll"), ("y", "k_yaw")):
        lo, hi = plot[axis]
        span = hi - lo
        assert lo <= min(s[col]) - 0.05 * span and hi >= max(s[col]) + 0.05 * span, (axis, lo, hi)
    # the MOIR and margin against time, the margin's line named by the condition setting it
    k: Any = page.evaluate(PLOT, "k-plot")
    names = [t["name"] for t in k["data"]]
    assert names[:3] == ["k_roll", "k_pitch", "k_yaw"]
    conditions = {c["name"]: c["label"]
                  for c in httpx.get(f"{dashboard}/api/v1/stability-map", timeout=60).json()[
                      "conditions"]}
    assert {f"margin, set by {conditions[b]}" for b in set(s["binding"])} == set(names[3:])
    worst = min(range(len(s["margin"])), key=lambda i: s["margin"][i])
    caption = page.locator("#k-caption")
    expect(caption).to_have_attribute("data-binding", s["binding"][worst])
    expect(caption).to_contain_text(conditions[s["binding"][worst]])
    expect(caption).to_contain_text(f"step {s['step_index'][worst]}")
    page.set_viewport_size({"width": 1280, "height": 2000})  # the whole card in view
    page.locator("#panel-stability .card.map").screenshot(
        path=artifact("e2e-stability-map-c1-c3-c2.png"))


def test_the_map_keeps_a_sensible_shape_at_every_width(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c3-c2")
    for width in (900, 1280, 1440, 1920):
        page.set_viewport_size({"width": width, "height": 900})
        for whole in (False, True):
            if whole != (page.locator("#map-zoom").get_attribute("aria-pressed") == "false"):
                page.click("#map-zoom")
            page.wait_for_function("""(w) => {
                const gd = document.getElementById('map-plot');
                return gd._fullLayout && Math.abs(gd._fullLayout.width - gd.clientWidth) < 2;
            }""", arg=width)
            p: Any = page.evaluate(PLOT, "map-plot")
            ratio = p["xlen"] / p["ylen"]
            assert 0.8 <= ratio <= 1.25, (width, whole, p["xlen"], p["ylen"])
            assert p["xlen"] >= 0.5 * p["width"], (width, whole, p["xlen"], p["width"])
        if width == 1440:
            page.screenshot(path=artifact("e2e-dashboard-1440.png"))


def test_labels_follow_the_order_and_pins_stay_distinct(page: Page, dashboard: str) -> None:
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    expect(page.locator("#plan-title")).to_contain_text("C1 → C2 → C3")
    page.click("#pin-current")
    with new_analysis(page):  # C3 first: the order C3 → C1 → C2
        page.locator("#step-3 .handle").drag_to(page.locator("#step-0"))
    expect(page.locator("#plan-title")).to_contain_text("C3 → C1 → C2")
    expect(page.locator("#map-legend")).to_have_attribute("data-label", re.compile("C3 → C1 → C2$"))
    page.click("#pin-current")
    names = page.locator("#overlays .overlay-name")
    expect(names).to_have_count(2)
    assert names.nth(0).input_value() == "pin 1: SPS2000, base body C1 → C2 → C3"
    assert names.nth(1).input_value() == "pin 2: SPS2000, base body C3 → C1 → C2"
    page.click("#pin-current")  # the same order again: not a third, look-alike pin
    expect(page.locator("#pin-note")).to_contain_text('already pinned as "pin 2')
    expect(names).to_have_count(2)
    # a user label names the trajectory in the map's legend; a label in use is refused
    names.nth(0).fill("baseline")
    names.nth(0).dispatch_event("change")
    page.wait_for_function("""() => document.getElementById('map-plot').data
        .some((t) => t.name === 'baseline')""")
    names.nth(1).fill("baseline")
    names.nth(1).dispatch_event("change")
    expect(page.locator("#pin-note")).to_contain_text("names another trajectory")
    expect(names.nth(1)).to_have_value("pin 2: SPS2000, base body C3 → C1 → C2")
