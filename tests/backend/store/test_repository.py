"""The plan store on SQLite and PostgreSQL: saves, history, optimistic concurrency."""

from __future__ import annotations

import threading
from typing import Any

import pytest
from orbitwright.plan.schema import Plan
from orbitwright.store import PlanNotFound, PlanStore, VersionConflict

from tests.utils.plans import demo


def _plan(name: str = "mast deployment", **changes: Any) -> Plan:
    doc = demo()
    doc["name"] = name
    doc.update(changes)
    return Plan.model_validate(doc)


def test_a_saved_plan_reads_back_equal_with_version_1(store: PlanStore) -> None:
    saved = store.create(_plan())
    got = store.get(saved.id)
    assert got.version == 1 and got.plan == _plan()
    assert got.created_at == got.updated_at and got.created_at.tzinfo is not None
    assert [r.action for r in store.revisions(saved.id)] == ["create"]


def test_update_from_the_current_version_appends_a_revision(store: PlanStore) -> None:
    p = store.create(_plan())
    q = store.update(p.id, _plan("renamed"), expected_version=1)
    assert q.version == 2 and store.get(p.id).plan.name == "renamed"
    revs = store.revisions(p.id)
    assert [(r.version, r.action, r.name) for r in revs] == [(1, "create", "mast deployment"),
                                                            (2, "update", "renamed")]
    assert store.revision(p.id, 1).plan == _plan()
    assert store.revision(p.id, 2).plan == _plan("renamed")


def test_a_stale_update_is_refused_with_the_current_version(store: PlanStore) -> None:
    p = store.create(_plan())
    store.update(p.id, _plan("first edit"), expected_version=1)
    with pytest.raises(VersionConflict) as e:
        store.update(p.id, _plan("stale edit"), expected_version=1)
    assert e.value.current == 2 and e.value.expected == 1
    assert store.get(p.id).plan.name == "first edit"
    assert len(store.revisions(p.id)) == 2


def test_restore_saves_an_old_revision_as_the_newest(store: PlanStore) -> None:
    p = store.create(_plan("v1"))
    store.update(p.id, _plan("v2"), 1)
    r = store.restore(p.id, 1, expected_version=2)
    assert r.version == 3 and store.get(p.id).plan == _plan("v1")
    last = store.revisions(p.id)[-1]
    assert (last.action, last.restored_from) == ("restore", 1)
    with pytest.raises(VersionConflict):
        store.restore(p.id, 2, expected_version=2)
    with pytest.raises(PlanNotFound):
        store.restore(p.id, 9, expected_version=3)


def test_list_is_newest_first_and_pages(store: PlanStore) -> None:
    ids = [store.create(_plan(f"plan {k}")).id for k in range(5)]
    store.update(ids[0], _plan("plan 0, edited"), 1)
    rows, total = store.list_plans()
    assert total == 5
    assert rows[0].id == ids[0] and rows[0].name == "plan 0, edited" and rows[0].version == 2
    assert {r.id for r in rows} == set(ids)
    page, total = store.list_plans(offset=1, limit=2)
    assert [r.id for r in page] == [r.id for r in rows[1:3]] and total == 5


def test_delete_hides_the_plan_and_checks_the_version_when_given(store: PlanStore) -> None:
    p = store.create(_plan())
    store.update(p.id, _plan("edited"), 1)
    with pytest.raises(VersionConflict):
        store.delete(p.id, expected_version=1)
    assert store.delete(p.id, expected_version=2) == 2
    for call in (lambda: store.get(p.id), lambda: store.revisions(p.id),
                 lambda: store.update(p.id, _plan(), 2), lambda: store.delete(p.id)):
        with pytest.raises(PlanNotFound):
            call()
    assert store.list_plans()[1] == 0


def test_unknown_ids_are_not_found(store: PlanStore) -> None:
    missing = "00000000-0000-4000-8000-000000000000"
    with pytest.raises(PlanNotFound):
        store.get(missing)
    with pytest.raises(PlanNotFound):
        store.update(missing, _plan(), 1)
    p = store.create(_plan())
    with pytest.raises(PlanNotFound):
        store.revision(p.id, 2)


def test_racing_writers_from_one_version_one_wins_the_rest_conflict(store: PlanStore) -> None:
    p = store.create(_plan())
    n = 8
    barrier = threading.Barrier(n)
    outcome: list[str] = []

    def write(k: int) -> None:
        barrier.wait()
        try:
            store.update(p.id, _plan(f"writer {k}"), expected_version=1)
            outcome.append(f"won {k}")
        except VersionConflict as exc:
            assert exc.current == 2
            outcome.append("conflict")

    threads = [threading.Thread(target=write, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    winners = [o for o in outcome if o.startswith("won")]
    assert len(winners) == 1 and outcome.count("conflict") == n - 1
    assert store.get(p.id).plan.name == f"writer {winners[0].split()[1]}"
    assert len(store.revisions(p.id)) == 2


def test_writers_that_retry_on_conflict_lose_no_save(store: PlanStore) -> None:
    p = store.create(_plan())
    per_writer, writers = 10, 4
    acked: list[int] = []
    lock = threading.Lock()

    def write(k: int) -> None:
        for i in range(per_writer):
            while True:
                cur = store.get(p.id)
                try:
                    done = store.update(p.id, _plan(f"{k}-{i}"), cur.version)
                    break
                except VersionConflict:
                    continue
            with lock:
                acked.append(done.version)

    threads = [threading.Thread(target=write, args=(k,)) for k in range(writers)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    total = per_writer * writers
    assert sorted(acked) == list(range(2, total + 2))
    revs = store.revisions(p.id)
    assert [r.version for r in revs] == list(range(1, total + 2))
    assert store.get(p.id).version == total + 1
