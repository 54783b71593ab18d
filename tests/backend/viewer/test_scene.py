"""The viser scene of a plan at an instant: node names, poses and colours, read back from the
viser handles the scene keeps."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
import viser
import viser.transforms as vtf
from orbitwright.plan.schema import Plan
from orbitwright.viewer.geometry import AttitudeHistory, Instant, PlanGeometry
from orbitwright.viewer.scene import COLOURS, PlanScene

from tests.utils.plans import demo


@pytest.fixture()
def scene() -> Iterator[PlanScene]:
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    s = PlanScene(server)
    s.set_plan(PlanGeometry(Plan.model_validate(demo()), 11), Instant(-1, 0.0))
    yield s
    s.close()
    server.stop()


def test_scene_tree_names_every_part_and_the_frames(scene: PlanScene) -> None:
    assert set(scene.handles()) == {"/structure/parts/base", "/structure/parts/mast",
                                    "/structure/parts/tip"}
    assert scene.structure_frame.name == "/structure"
    assert scene.principal_frame.name == "/structure/principal_axes"
    assert scene.cg_label.name == "/structure/cg"


def test_parts_are_posed_in_the_structure_frame_which_sits_at_minus_cg(scene: PlanScene) -> None:
    h = scene.handles()
    assert np.allclose(h["/structure/parts/base"].position, [0.0, 0.0, 0.0])
    assert np.allclose(h["/structure/parts/base"].dimensions, [20.0, 30.0, 10.0])
    assert np.allclose(h["/structure/parts/mast"].points, [[[0, 0, 5], [0, 0, 10]]])
    assert np.allclose(h["/structure/parts/tip"].position, [0.0, 0.0, 10.0])
    cg_z = (500.0 * 7.5 + 100.0 * 10.0) / 10600.0
    assert np.allclose(scene.structure_frame.position, [0.0, 0.0, -cg_z])
    assert np.allclose(scene.structure_frame.wxyz, [1.0, 0.0, 0.0, 0.0])
    assert np.allclose(scene.principal_frame.position, [0.0, 0.0, cg_z])


def test_moving_parts_take_the_moving_colour_and_get_ghosts(scene: PlanScene) -> None:
    scene.show(Instant(0, 100.0))
    h = scene.handles()
    assert {"/structure/ghosts/mast", "/structure/ghosts/tip"} <= set(h)
    assert np.all(h["/structure/parts/mast"].colors == COLOURS["moving"])
    assert tuple(h["/structure/parts/base"].color) == COLOURS["box"]
    assert h["/structure/ghosts/tip"].opacity is not None
    assert np.allclose(h["/structure/ghosts/tip"].position, [0.0, 0.0, 65.0])


def test_a_new_instant_updates_only_what_changed(scene: PlanScene) -> None:
    before = scene.handles()
    scene.show(Instant(-1, 0.0))
    assert all(scene.handles()[n] is before[n] for n in before)  # nothing redrawn
    scene.show(Instant(1, 0.0))  # the mast is out: same node, new points
    after = scene.handles()
    assert after["/structure/parts/base"] is before["/structure/parts/base"]
    assert np.allclose(after["/structure/parts/mast"].points[0][1], [0.0, 0.0, 65.0])
    assert not any(n.startswith("/structure/ghosts/") for n in after)


def test_a_simulated_attitude_turns_the_structure_frame(scene: PlanScene) -> None:
    history = AttitudeHistory.from_degrees([0.0, 2000.0], [0.0, 0.0], [30.0, 30.0], [0.0, 0.0])
    scene.attitude = history.dcm_at
    scene.show(Instant(1, 0.0))
    rotation = vtf.SO3(np.asarray(scene.structure_frame.wxyz)).as_matrix()
    # pitch 30°: the structure's x axis tilts toward -z of LVLH (zenith) by 30°
    x_in_lvlh = rotation @ np.array([1.0, 0.0, 0.0])
    assert np.allclose(x_in_lvlh, [np.cos(np.radians(30)), 0.0, -np.sin(np.radians(30))])
