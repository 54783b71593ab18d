"""The load test, short and bounded: stability checks and plan saves while two simulations run
through the job API. Correctness only (no error, no 5xx, no lost save); the timing figures are
for `make load` and docs/benchmarks.md."""

from __future__ import annotations

from bench import load_test


def test_checks_and_saves_beside_two_simulations_lose_nothing() -> None:
    opts = load_test.options(["--seconds", "8", "--heavy", "simulation", "--heavy-clients", "2",
                              "--sim-orbits", "3", "--savers", "2", "--checkers", "1",
                              "--warmup", "1"])
    with load_test.server(workers=2) as url:
        result = load_test.run(opts, url)
    print(result.report())
    assert result.errors == [] and result.server_errors == 0
    assert result.lost_saves == []
    assert result.checks > 20 and result.saves > 20
