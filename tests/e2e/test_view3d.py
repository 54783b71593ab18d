"""The viser 3D view in the page: it loads, shows the structure, follows the instant, and each
tab has its own."""

from __future__ import annotations

import io
import json
import re
import time
from collections.abc import Callable
from pathlib import Path

import httpx
import viser
from PIL import Image, ImageStat
from playwright.sync_api import Page, expect

from tests.e2e.conftest import artifact, open_dashboard


def _view(page: Page, dashboard: str) -> dict[str, object]:
    view_id = page.locator("#viser-frame").get_attribute("data-view")
    r = httpx.get(f"{dashboard}/api/v1/viewer/views/{view_id}", timeout=60)
    assert r.status_code == 200, r.text
    out: dict[str, object] = r.json()
    return out


def _wait_for(ok: Callable[[], bool], timeout_s: float = 180.0) -> None:
    """Poll the API from here (not from the page, whose thread the 3D drawing may hold)."""
    deadline = time.monotonic() + timeout_s
    while not ok():
        assert time.monotonic() < deadline, "the 3D view did not follow"
        time.sleep(0.3)


WAIT_MS = 180_000
"""Bound of every wait for an event of the page (a busy machine draws WebGL in software)."""


def _open_view(page: Page, dashboard: str, preset: str) -> None:
    open_dashboard(page, dashboard, f"?preset={preset}&tab=view3d")
    expect(page.locator("#viser-frame")).to_have_attribute("data-view", re.compile(r".+"),
                                                           timeout=WAIT_MS)
    canvas = page.frame_locator("#viser-frame").locator("canvas").first
    expect(canvas).to_be_visible(timeout=WAIT_MS)
    # the browser in the iframe is connected to this tab's viser server
    page.wait_for_function("""async () => {
        const id = document.getElementById('viser-frame').dataset.view;
        const r = await fetch('/api/v1/viewer/views/' + id);
        return (await r.json()).clients >= 1;
    }""", timeout=WAIT_MS, polling=500)


def _drawn(page: Page) -> Image.Image:
    """A screenshot of the 3D view once the software renderer has drawn the scene in it:
    far from a blank (dark) canvas. Waits for that, with a generous bound."""
    deadline = time.monotonic() + WAIT_MS / 1000
    while True:
        box = page.locator("#viser-frame").bounding_box(timeout=WAIT_MS)
        png = page.screenshot(clip=box, timeout=WAIT_MS)
        frame = Image.open(io.BytesIO(png)).convert("L")
        bright = sum(1 for px in frame.tobytes() if px > 80)
        if bright > 0.02 * frame.width * frame.height and ImageStat.Stat(frame).stddev[0] > 10:
            artifact("e2e-3d-view.png").write_bytes(png)
            return frame
        assert time.monotonic() < deadline, f"the scene was not drawn ({bright} bright pixels)"
        time.sleep(0.5)


def test_the_3d_view_loads_and_shows_the_structure(page: Page, dashboard: str) -> None:
    _open_view(page, dashboard, "sps2000-c1-c2-c3")
    v = _view(page, dashboard)
    assert v["parts"] == 173 and v["step_index"] == 13
    assert page.locator("#viser-frame").get_attribute("data-port") == str(v["port"])
    assert httpx.get(f"http://127.0.0.1:{v['port']}/", timeout=60).status_code == 200
    _drawn(page)  # the structure is drawn

    # scrub to the middle of C1: the struts are moving, and the view follows
    plan = httpx.get(f"{dashboard}/api/v1/presets/sps2000-c1-c2-c3", timeout=60).json()
    steps = httpx.post(f"{dashboard}/api/v1/analyze", json={"plan": plan, "samples_per_step": 50},
                       timeout=60).json()["samples"]["step_index"]
    page.locator("#instant-slider").fill(
        str(next(j for j, k in enumerate(steps) if k == 0 and j > 25)))
    _wait_for(lambda: _view(page, dashboard)["step_index"] == 0
              and int(str(_view(page, dashboard)["moving"])) > 0)
    assert _view(page, dashboard)["parts"] == 11
    page.screenshot(path=artifact("e2e-3d-view-c1.png"),
                    clip=page.locator("#panel-view3d").bounding_box(timeout=WAIT_MS),
                    timeout=WAIT_MS)


def test_two_tabs_have_their_own_scene(page: Page, dashboard: str) -> None:
    small = {"width": 900, "height": 650}  # software WebGL: keep the drawing cheap
    page.set_viewport_size(small)
    _open_view(page, dashboard, "sps2000-c1-c2-c3")
    # hide the first tab's view (its viser client stays connected)
    page.click("#tab-stability", timeout=WAIT_MS)
    other = page.context.new_page()
    other.set_viewport_size(small)
    try:
        _open_view(other, dashboard, "sps2000-c3-c1-c2")
        a, b = _view(page, dashboard), _view(other, dashboard)
        assert a["id"] != b["id"] and a["port"] != b["port"]
        assert a["plan_name"] != b["plan_name"]
        other.click("#tab-stability", timeout=WAIT_MS)
        other.click("#timeline .cell[data-step='0']", timeout=WAIT_MS)  # the second planner: step 0
        _wait_for(lambda: _view(other, dashboard)["step_index"] == 0)
        assert _view(page, dashboard)["step_index"] == 13  # the first one's scene is untouched
    finally:
        other.close()


def test_a_page_of_another_origin_cannot_open_the_views_websocket(page: Page,
                                                                  dashboard: str) -> None:
    """The dashboard's own page (origin: the API's port) opening the viser websocket itself,
    as any other site could: refused (1008), while the iframe's page (the view's own origin)
    is connected."""
    _open_view(page, dashboard, "sps2000-c1-c2-c3")
    port = page.locator("#viser-frame").get_attribute("data-port")
    code = page.evaluate("""async ([port, version]) => {
        const ws = new WebSocket(`ws://${location.hostname}:${port}`, ['viser-v' + version]);
        ws.onerror = () => {};
        return await new Promise((done) => {
            ws.onclose = (e) => done(e.code);
            ws.onmessage = () => { done('a message came'); ws.close(); };
        });
    }""", [port, viser.__version__])
    assert code in (1006, 1008), code  # 1006: the browser saw the connection end at once
    assert _view(page, dashboard)["clients"] >= 1  # the view's own page is still connected


def _bright_height(png: bytes) -> float:
    """Height of the bright pixels' bounding box as a share of the image (the viser panel's
    corner, top right, left out)."""
    img = Image.open(io.BytesIO(png)).convert("L")
    w, h = img.size
    px = img.load()
    assert px is not None
    rows = [y for y in range(0, h, 2)
            if any(int(px[x, y]) > 80 for x in range(0, w, 2)  # type: ignore[call-overload]
                   if not (x > 0.7 * w and y < 0.2 * h))]
    return (max(rows) - min(rows)) / h if rows else 0.0


def test_the_3d_view_sits_beside_the_map_at_1440_and_frames_a_small_structure(
        page: Page, dashboard: str, tmp_path: Path) -> None:
    page.set_viewport_size({"width": 1440, "height": 900})
    open_dashboard(page, dashboard, "?preset=sps2000-c1-c2-c3")
    frame = page.locator("#viser-frame")
    expect(frame).to_be_visible(timeout=WAIT_MS)  # without opening the 3D tab
    m = page.locator("#map-plot").bounding_box(timeout=WAIT_MS)
    f = frame.bounding_box(timeout=WAIT_MS)
    assert m is not None and f is not None
    assert f["x"] >= m["x"] + m["width"] - 1  # side by side, the view on the right
    assert f["y"] < m["y"] + m["height"] and m["y"] < f["y"] + f["height"]
    expect(frame).to_have_attribute("data-view", re.compile(r".+"), timeout=WAIT_MS)
    _drawn(page)
    # a 3 m structure after the 300 m prism, in the same view: framed, not a dot
    small = {"schema_version": 1, "name": "3 m mast", "orbit": {"altitude_km": 1000.0},
             "components": [{"id": "mast", "shape": "box", "mass_kg": 50.0,
                             "position_m": [0, 0, 0], "size_m": [0.4, 0.6, 3.0]}],
             "steps": [{"name": "wait", "actions": [{"kind": "wait", "duration_s": 60.0}]}]}
    path = tmp_path / "mast.json"
    path.write_text(json.dumps(small))
    page.set_input_files("#import-file", str(path))
    _wait_for(lambda: _view(page, dashboard)["plan_name"] == "3 m mast")
    deadline = time.monotonic() + WAIT_MS / 1000
    while True:
        box = frame.bounding_box(timeout=WAIT_MS)
        share = _bright_height(page.screenshot(clip=box, timeout=WAIT_MS))
        if share > 0.3:
            break
        assert time.monotonic() < deadline, f"the 3 m structure spans {share:.0%} of the view"
        time.sleep(1.0)
    page.screenshot(path=artifact("e2e-3d-view-beside-map-1440.png"), timeout=WAIT_MS)
