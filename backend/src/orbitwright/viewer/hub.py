"""Views of plans, one viser server each, so that two planners never share a scene.

viser serves its page and websocket on a port of its own (it cannot share the API's), and a
client connected to a server sees that server's scene. A *view* is one browser tab's 3D view:
its own :class:`viser.ViserServer`, its own plan and instant. The hub starts one server with
the backend on the configured port (viser moves to the next free port when that one is taken;
the real port is read back with :meth:`viser.ViserServer.get_port`); the first view uses it,
further views get a server on a free port, and a view that has had no client and no request
for ``idle_s`` is closed (its server stopped, or the home server freed for the next view).

Only viser's public API is used (``ViserServer``, ``get_port``, ``get_clients``, ``stop``,
``scene`` and ``gui``).
"""

from __future__ import annotations

import secrets
import threading
import time
from dataclasses import dataclass, field

import viser

from orbitwright.plan.schema import Plan
from orbitwright.viewer.geometry import AttitudeHistory, Instant, PlanGeometry, Snapshot
from orbitwright.viewer.scene import PlanScene

DEFAULT_PORT = 8080
DEFAULT_IDLE_S = 300.0
MAX_VIEWS = 16


class TooManyViews(RuntimeError):
    """Every view slot is taken by a view in use."""


@dataclass
class View:
    """One browser tab's 3D view of a plan."""

    id: str
    server: viser.ViserServer
    scene: PlanScene
    home: bool
    samples_per_step: int
    last_touch: float = field(default_factory=time.monotonic)
    attitude: AttitudeHistory | None = None

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def clients(self) -> int:
        return len(self.server.get_clients())

    @property
    def snapshot(self) -> Snapshot:
        assert self.scene.snapshot is not None
        return self.scene.snapshot

    def touch(self) -> None:
        self.last_touch = time.monotonic()

    def set_plan(self, plan: Plan, samples_per_step: int, instant: Instant) -> Snapshot:
        """Show ``plan`` (raises ``SequenceError`` / ``ValueError`` for a plan that cannot be
        carried out, leaving the previous one on screen)."""
        geometry = PlanGeometry(plan, samples_per_step)
        self.samples_per_step = samples_per_step
        self.touch()
        return self.scene.set_plan(geometry, instant)

    def set_attitude(self, history: AttitudeHistory | None) -> None:
        self.attitude = history
        self.scene.attitude = None if history is None else history.dcm_at

    def show(self, instant: Instant) -> Snapshot:
        self.touch()
        return self.scene.show(instant)


class ViewerHub:
    """The viser servers of the backend and the views on them."""

    def __init__(self, host: str = "127.0.0.1", port: int = DEFAULT_PORT,
                 idle_s: float = DEFAULT_IDLE_S, reap_every_s: float = 5.0,
                 max_views: int = MAX_VIEWS) -> None:
        self.host = host
        self.max_views = max_views
        self.requested_port = port
        self.idle_s = idle_s
        self._lock = threading.Lock()
        self._views: dict[str, View] = {}
        self.home = viser.ViserServer(host=host, port=port, label="Orbitwright",
                                      verbose=False)
        self._home_view: str | None = None
        self._stop = threading.Event()
        self._reaper = threading.Thread(target=self._reap_loop, args=(reap_every_s,),
                                        daemon=True, name="orbitwright-viewer-reaper")
        self._reaper.start()

    @property
    def home_port(self) -> int:
        """The port the home server really listens on (viser may have moved it)."""
        return self.home.get_port()

    # -- views ------------------------------------------------------------------------------

    def create(self, plan: Plan, samples_per_step: int, instant: Instant) -> View:
        """A new view of ``plan``, on the home server if it is free, else on a new server."""
        geometry = PlanGeometry(plan, samples_per_step)
        geometry.snapshot(geometry.clamp(instant))  # a plan that cannot be drawn fails here,
        # before any server is taken
        with self._lock:
            gone = self._make_room_locked() if len(self._views) >= self.max_views else []
        for v in gone:
            self._release(v)
        with self._lock:
            if len(self._views) >= self.max_views:
                raise TooManyViews(f"all {self.max_views} 3D views have a browser connected; "
                                   "close a tab")
            home = self._home_view is None
            server = self.home if home else viser.ViserServer(
                host=self.host, port=0, label="Orbitwright", verbose=False)
            view_id = secrets.token_urlsafe(9)
            view = View(view_id, server, PlanScene(server), home, samples_per_step)
            view.scene.on_instant = lambda _: view.touch()
            self._views[view_id] = view
            if home:
                self._home_view = view_id
        try:
            view.scene.set_plan(geometry, instant)
        except Exception:
            self.close_view(view_id)
            raise
        return view

    def get(self, view_id: str) -> View:
        """The view ``view_id`` (``KeyError`` if there is none, e.g. closed when idle)."""
        with self._lock:
            view = self._views[view_id]
        view.touch()
        return view

    def close_view(self, view_id: str) -> None:
        """Close a view: stop its server, or free the home server."""
        with self._lock:
            view = self._views.pop(view_id)
            if view.home:
                self._home_view = None
        self._release(view)

    def views(self) -> list[View]:
        with self._lock:
            return list(self._views.values())

    def _release(self, view: View) -> None:
        view.scene.close()
        if not view.home:
            view.server.stop()

    # -- idle views -------------------------------------------------------------------------

    def idle(self, view: View) -> bool:
        """No client connected and no request for ``idle_s``."""
        return view.clients == 0 and time.monotonic() - view.last_touch > self.idle_s

    def reap(self) -> list[str]:
        """Close the idle views; returns their ids."""
        with self._lock:
            gone = self._reap_locked()
        for v in gone:
            self._release(v)
        return [v.id for v in gone]

    def _reap_locked(self) -> list[View]:
        gone = [v for v in self._views.values() if self.idle(v)]
        for v in gone:
            del self._views[v.id]
            if v.home:
                self._home_view = None
        return gone

    def _make_room_locked(self) -> list[View]:
        """Free a slot: the idle views, else the least recently used view that no browser
        has open."""
        gone = self._reap_locked()
        if gone:
            return gone
        unwatched = [v for v in self._views.values() if v.clients == 0]
        if not unwatched:
            return []
        oldest = min(unwatched, key=lambda v: v.last_touch)
        del self._views[oldest.id]
        if oldest.home:
            self._home_view = None
        return [oldest]

    def _reap_loop(self, every_s: float) -> None:
        while not self._stop.wait(every_s):
            self.reap()

    def close(self) -> None:
        """Close every view and stop every server."""
        self._stop.set()
        with self._lock:
            views = list(self._views.values())
            self._views.clear()
            self._home_view = None
        for v in views:
            self._release(v)
        self.home.stop()
