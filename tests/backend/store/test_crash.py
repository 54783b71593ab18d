"""Crash safety: a server killed with SIGKILL in the middle of a burst of writes loses no write
it had acknowledged, and the SQLite database passes its integrity check on restart.

The server (uvicorn, its own process group, so that the kill takes its simulation workers too)
is killed while four clients are writing; it is started again on the same data directory and
killed again; then the database is checked and every acknowledged save looked up."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx
from orbitwright.store import PlanStore

from tests.conftest import REPO
from tests.utils.plans import demo
from tests.utils.server import free_port

CYCLES = 2
"""Kills; each restart after the first runs on the database the last kill left."""
WRITERS = 4


@dataclass
class Acks:
    """Writes the server answered with a success: (plan id, version, name)."""

    done: list[tuple[str, int, str]] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def add(self, pid: str, version: int, name: str) -> None:
        with self.lock:
            self.done.append((pid, version, name))


def _start(data_dir: Path) -> tuple[subprocess.Popen[bytes], str]:
    port = free_port()
    env = dict(os.environ, ORBITWRIGHT_DATA_DIR=str(data_dir), ORBITWRIGHT_WORKERS="1",
               ORBITWRIGHT_LOG_LEVEL="warning")
    env.pop("DATABASE_URL", None)
    proc = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "orbitwright.api:app", "--host", "127.0.0.1",
         "--port", str(port), "--log-level", "warning"],
        cwd=REPO, env=env, start_new_session=True,  # its own group: the kill takes its workers
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    raise RuntimeError("the server did not start")


def _writer(url: str, k: int, acks: Acks, stop: threading.Event) -> None:
    with httpx.Client(base_url=url, timeout=10) as c:
        i = 0
        while not stop.is_set():
            try:
                doc = demo()
                doc["name"] = f"w{k} plan {i}"
                r = c.post("/api/v1/plans", json={"plan": doc})
                if r.status_code != 201:
                    continue
                pid = r.json()["id"]
                acks.add(pid, 1, doc["name"])
                for v in range(1, 4):
                    doc["name"] = f"w{k} plan {i} edit {v}"
                    r = c.put(f"/api/v1/plans/{pid}", json={"plan": doc, "version": v})
                    if r.status_code != 200:
                        break
                    acks.add(pid, v + 1, doc["name"])
                i += 1
            except httpx.HTTPError:
                return  # the server is gone


def test_sigkill_mid_burst_loses_no_acknowledged_write(tmp_path: Path) -> None:
    data = tmp_path / "data"
    acks = Acks()
    for _ in range(CYCLES):
        proc, url = _start(data)
        stop = threading.Event()
        threads = [threading.Thread(target=_writer, args=(url, k, acks, stop))
                   for k in range(WRITERS)]
        before = len(acks.done)
        for t in threads:
            t.start()
        deadline = time.monotonic() + 10
        while len(acks.done) < before + 60 and time.monotonic() < deadline:
            time.sleep(0.01)
        os.killpg(proc.pid, signal.SIGKILL)  # writes are still in flight
        proc.wait(timeout=10)
        stop.set()
        for t in threads:
            t.join(timeout=15)
        assert len(acks.done) >= before + 60, "the burst was too slow to test anything"

    db = sqlite3.connect(data / "orbitwright.db")
    assert db.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    stored = {(pid, v): name for pid, v, name in
              db.execute("SELECT plan_id, version, name FROM plan_revisions")}
    db.close()
    lost = [a for a in acks.done if stored.get((a[0], a[1])) != a[2]]
    assert lost == [], f"{len(lost)} of {len(acks.done)} acknowledged writes lost"
    print(f"crash test: {len(acks.done)} acknowledged writes, {CYCLES} kills, none lost; "
          "integrity_check ok")

    store = PlanStore.open(f"sqlite:///{data / 'orbitwright.db'}")  # what a restart opens
    try:
        latest: dict[str, int] = {}
        for pid, v, _ in acks.done:
            latest[pid] = max(v, latest.get(pid, 0))
        for pid, v in latest.items():
            assert store.get(pid).version >= v
    finally:
        store.close()
