"""The dynamic model from the dashboard: edit a part's joint, run it, see its deflections."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from playwright.sync_api import Page, Request, expect

from tests.e2e.conftest import artifact, expect_simulation, new_analysis, open_dashboard


def _jointed_plan() -> dict[str, Any]:
    """A base body and an arm on a joint: hinge y sprung and damped, the rest locked; tilted
    2° in pitch so that the arm swings."""
    return {
        "schema_version": 1,
        "name": "arm on a joint",
        "orbit": {"altitude_km": 1000},
        "initial_attitude": {"angles_deg": [0, 2, 0], "rates_deg_s": [0, 0, 0]},
        "components": [
            {"id": "base", "shape": "box", "mass_kg": 10000, "position_m": [0, 0, 0],
             "size_m": [20, 30, 10]},
            {"id": "arm", "shape": "point", "mass_kg": 500, "position_m": [0, 0, 20],
             "joint": {"parent": "base", "anchor_m": [0, 0, 5], "axis": "z",
                       "stiffness": {"translation_n_m": None,
                                     "rotation_n_m_rad": [None, 50, None]},
                       "damping": {"translation_n_s_m": 0, "rotation_n_m_s_rad": [0, 5, 0]}}},
        ],
        "steps": [{"name": "settle", "actions": [{"kind": "wait", "duration_s": 600}]}],
    }


def _import(page: Page, plan: dict[str, Any], tmp_path: Path) -> None:
    path = tmp_path / "jointed.json"
    path.write_text(json.dumps(plan))
    with new_analysis(page):
        page.set_input_files("#import-file", str(path))
    expect(page.locator("#plan-title")).to_contain_text(plan["name"])


def test_a_joint_is_edited_and_simulated_with_the_dynamic_model(
        page: Page, dashboard: str, tmp_path: Path) -> None:
    open_dashboard(page, dashboard, "?tab=simulation")
    _import(page, _jointed_plan(), tmp_path)

    # the joint in the editor: parent, and hinge x locked until a stiffness is typed
    page.click("#components > summary")
    expect(page.locator("#f-components_1_joint_parent")).to_have_value("base")
    hinge_x = page.locator("#f-components_1_joint_stiffness_rotation_n_m_rad_0")
    locked_x = page.locator("#f-components_1_joint_stiffness_rotation_n_m_rad_0-locked")
    expect(hinge_x).to_have_value("")
    expect(locked_x).to_be_checked()
    with new_analysis(page):
        hinge_x.fill("40")
        hinge_x.press("Tab")
    expect(locked_x).not_to_be_checked()
    expect(page.locator("#error-summary")).to_be_hidden()
    expect(page.locator("#f-components_0_joint-add")).to_be_visible()  # the base has none

    # the kernel select is there for the dynamic model only, MuJoCo by default
    kernel_field = page.locator("#sim-kernel-field")
    expect(kernel_field).to_be_hidden()
    page.select_option("#sim-model", "dynamic")
    expect(kernel_field).to_be_visible()
    expect(page.locator("#sim-kernel")).to_have_value("mujoco")
    expect(page.locator("#sim-kernel option[value=kane]")).to_contain_text("~10× slower")
    page.fill("#sim-t-end", "0.5")
    with page.expect_request(lambda r: r.method == "POST"
                             and r.url.endswith("/api/v1/simulations")) as sent:
        page.click("#sim-run")
    body = sent.value.post_data_json
    assert body["options"] == {"model": "dynamic", "torques": ["gravity_gradient"],
                               "t_end_s": 1800, "kernel": "mujoco",  # and the form's default:
                               "perturbation": {"angle_deg": 0.01, "rate_deg_s": 1e-5, "seed": 0}}
    assert body["plan"]["components"][1]["joint"] == {
        "parent": "base", "anchor_m": [0, 0, 5], "axis": "z",
        "stiffness": {"translation_n_m": None, "rotation_n_m_rad": [40, 50, None]},
        "damping": {"translation_n_s_m": 0, "rotation_n_m_s_rad": [0, 5, 0]}}

    expect_simulation(page)
    expect(page.locator("#sim-message")).to_have_text("")
    expect_simulation(page, "done")
    expect(page.locator("#sim-note")).to_contain_text("kernel mujoco")
    expect(page.locator("#sim-plot-joints .main-svg").first).to_be_visible()
    expect(page.locator("#sim-plot-joint_slides .main-svg").first).to_be_visible()
    traces = page.evaluate("document.getElementById('sim-plot-joints').data.map(t => t.name)")
    assert traces == ["arm hinge x", "arm hinge y", "arm hinge z"]
    # the arm swings about hinge y: the plotted deflection is the API's, and it moves
    pitch = page.evaluate("document.getElementById('sim-plot-joints').data[1].y")
    assert max(abs(v) for v in pitch) > 1e-3
    page.locator("#panel-simulation").screenshot(path=artifact("e2e-dynamic.png"))


def test_a_dynamic_refusal_is_shown_at_its_field_in_the_editor(
        page: Page, dashboard: str, tmp_path: Path) -> None:
    """The editor checks a plan with a joint against the dynamic model as it is edited: a
    pivot moved onto the point mass (its hinge y then moves no mass) is refused at the
    hinge's stiffness, and the map stays up to date."""
    open_dashboard(page, dashboard)
    _import(page, _jointed_plan(), tmp_path)
    page.click("#components > summary")
    anchor_z = page.locator("#f-components_1_joint_anchor_m_2")

    def edited(r: Request) -> bool:  # (the import was checked too)
        return (r.method == "POST" and r.url.endswith("/api/v1/simulations/check")
                and r.post_data_json["plan"]["components"][1]["joint"]["anchor_m"][2] == 20)

    with page.expect_request(edited) as sent:
        anchor_z.fill("20")
        anchor_z.press("Tab")
    assert sent.value.post_data_json["options"] == {"model": "dynamic"}
    err = page.locator("#f-components_1_joint_stiffness_rotation_n_m_rad-err")
    expect(err).to_contain_text("dynamic model:")
    expect(err).to_contain_text("lock it")
    expect(page.locator("#f-components_1_joint_stiffness_rotation_n_m_rad_1")).to_have_attribute(
        "aria-invalid", "true")
    summary = page.locator("#error-summary")
    expect(summary).to_contain_text("for the dynamic model")
    expect(summary).to_contain_text("component 1 › joint › stiffness")
    # the pivot back where it was: the refusal goes
    anchor_z.fill("5")
    anchor_z.press("Tab")
    expect(err).to_have_text("")
    expect(summary).to_be_hidden()
