"""One viser server per view: two planners never share a scene; idle views are closed.

(That a view with a browser connected stays open is checked end to end, in
tests/e2e/test_view3d.py: viser counts a client once its browser has sent its camera.)
"""

from __future__ import annotations

import socket
import time
from collections.abc import Iterator

import httpx
import pytest
from orbitwright.plan.schema import Plan
from orbitwright.viewer.geometry import Instant
from orbitwright.viewer.hub import ViewerHub

from tests.utils.plans import demo


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _plan(extra_step: bool = False) -> Plan:
    p = demo()
    if extra_step:
        p["steps"].append({"name": "antenna", "actions": [{"kind": "add", "component": {
            "id": "antenna", "shape": "box", "mass_kg": 800.0, "position_m": [0, 0, 70],
            "size_m": [5.0, 5.0, 1.0]}}]})
    return Plan.model_validate(p)


@pytest.fixture()
def hub() -> Iterator[ViewerHub]:
    h = ViewerHub(host="127.0.0.1", port=_free_port(), idle_s=3600.0, reap_every_s=3600.0)
    yield h
    h.close()


def _serves(port: int) -> bool:
    try:
        return httpx.get(f"http://127.0.0.1:{port}/", timeout=2).status_code == 200
    except httpx.HTTPError:
        return False


def test_the_home_server_reports_the_port_it_really_took() -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        busy = int(taken.getsockname()[1])
        h = ViewerHub(host="127.0.0.1", port=busy, reap_every_s=3600.0)
        try:
            assert h.requested_port == busy
            assert h.home_port != busy  # viser moved on to a free port
            assert _serves(h.home_port)
        finally:
            h.close()


def test_two_views_have_their_own_server_and_scene(hub: ViewerHub) -> None:
    a = hub.create(_plan(), 11, Instant(1, 0.0))
    b = hub.create(_plan(extra_step=True), 11, Instant(2, 0.0))
    assert a.port == hub.home_port and b.port != a.port
    assert _serves(a.port) and _serves(b.port)
    assert "/structure/parts/antenna" in b.scene.nodes()
    assert "/structure/parts/antenna" not in a.scene.nodes()
    a.show(Instant(-1, 0.0))  # planner A scrubs back: B's scene stays where it was
    assert b.snapshot.instant == Instant(2, 0.0)
    assert b.scene.nodes()["/structure/parts/tip"].position_m == (0.0, 0.0, 65.0)
    assert a.scene.nodes()["/structure/parts/tip"].position_m == (0.0, 0.0, 10.0)


def test_an_idle_view_is_closed_and_its_server_stopped(hub: ViewerHub) -> None:
    a = hub.create(_plan(), 11, Instant(-1, 0.0))
    b = hub.create(_plan(), 11, Instant(-1, 0.0))
    hub.idle_s = 0.0
    time.sleep(0.01)
    assert set(hub.reap()) == {a.id, b.id}
    assert not _serves(b.port)  # its own server is gone
    assert _serves(hub.home_port)  # the home server stays for the next view
    with pytest.raises(KeyError):
        hub.get(a.id)
    c = hub.create(_plan(), 11, Instant(-1, 0.0))
    assert c.port == hub.home_port


def test_a_plan_that_cannot_be_drawn_takes_no_server(hub: ViewerHub) -> None:
    p = demo()
    p["components"] = [{"id": "a", "shape": "point", "mass_kg": 1.0, "position_m": [0, 0, 0]}]
    p["steps"] = []
    with pytest.raises(ValueError, match="principal moment"):
        hub.create(Plan.model_validate(p), 11, Instant(-1, 0.0))
    assert hub.views() == []


def test_when_every_slot_is_taken_the_oldest_unwatched_view_makes_room(
        hub: ViewerHub) -> None:
    hub.max_views = 2
    a = hub.create(_plan(), 11, Instant(-1, 0.0))
    b = hub.create(_plan(), 11, Instant(-1, 0.0))
    b.touch()
    c = hub.create(_plan(), 11, Instant(-1, 0.0))
    assert {v.id for v in hub.views()} == {b.id, c.id}
    with pytest.raises(KeyError):
        hub.get(a.id)
