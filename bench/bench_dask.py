"""Dask executor benchmarks (docs/benchmarks.md, "Dask executor"; docs/scaling.md).

1. 1,000 short rigid simulations (one orbit each) as one sweep, on a LocalCluster of 1 worker
   and then of 2 workers: the ratio of the two wall times.
2. The overhead per task: submit to result of an empty task, one at a time (latency) and
   1,000 at once (throughput: wall time / tasks), on 1 worker.
3. A Monte Carlo of the SPS2000 finished structure (kinematic, initial rates normal per axis,
   pitch uniform), on 2 workers: its wall time, and the time per run.

The workers run at the server's priority here (the service nices its own); every figure
comes from this one run; the machine's load average is printed with them,
since on a shared machine the 2-worker ratio is bounded by the cores the other processes
leave free.

    .venv/bin/python bench/bench_dask.py [--rigid-runs 1000] [--mc-runs 1000]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import dask
import distributed
from distributed import Client
from orbitwright import cluster, sweeps
from orbitwright.plan.schema import Plan

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.utils.plans import RIGID

try:  # the SPS2000 generator (moving to orbitwright.studies)
    from orbitwright.studies import sps2000  # type: ignore[import-not-found, unused-ignore]
except ImportError:
    from orbitwright.plan import sps2000  # type: ignore[no-redef, unused-ignore]

PERIOD_S = 6307.119406698447
CPU: dict[str, float] = {}
"""CPU seconds per task measured by the last phases (load-independent, for docs/scaling.md)."""


def _worker_cpu(client: Client) -> float:
    """CPU seconds the worker processes have used so far (all their threads)."""
    return float(sum(client.run(time.process_time).values()))


def _sweep(client: Client, base: dict[str, Any], spec: sweeps.SweepSpec,
           options: dict[str, Any], label: str = "") -> tuple[float, list[dict[str, Any]]]:
    ex = sweeps.expand(spec, base, max_runs=10**6)
    cpu0, here0 = _worker_cpu(client), time.process_time()
    t0 = time.perf_counter()
    futures, document = sweeps.submit_runs(client, base, ex.targets, ex.values, options, None,
                                           f"bench-{time.monotonic_ns()}")
    rows = sweeps.gather_rows(futures, ex)
    del document  # held until every run is done (sweeps.Sweep.document)
    wall = time.perf_counter() - t0
    if label:
        n = len(ex.values)
        CPU[f"{label} worker"] = (_worker_cpu(client) - cpu0) / n
        CPU[f"{label} scheduler+client"] = (time.process_time() - here0) / n
    return wall, rows


def _rigid(n_workers: int, runs: int) -> float:
    c = cluster.connect(None, n_workers, nice=0)
    try:
        c.client.wait_for_workers(n_workers)
        base = Plan.model_validate(RIGID).model_dump(mode="json")
        options = sweeps.prepare_options({"model": "rigid", "t_end_s": PERIOD_S})
        warm = sweeps.SweepSpec(parameters=[sweeps.Parameter(
            path="initial_attitude.angles_deg.1", start=0.0, stop=1.0, num=2 * n_workers)])
        _sweep(c.client, base, warm, options)  # imports on every worker
        spec = sweeps.SweepSpec(parameters=[sweeps.Parameter(
            path="initial_attitude.angles_deg.1", start=0.0, stop=20.0, num=runs)])
        wall, rows = _sweep(c.client, base, spec, options, f"rigid {n_workers}w")
        bad = [r for r in rows if r["status"] != "done"]
        assert len(rows) == runs and not bad, (len(rows), bad[:2])
        return wall
    finally:
        c.close()


def _empty() -> None:
    return None


def _overhead(tasks: int) -> tuple[float, float]:
    c = cluster.connect(None, 1, nice=0)
    try:
        c.client.wait_for_workers(1)
        for _ in range(20):
            c.client.submit(_empty, pure=False).result()
        lat = []
        for _ in range(200):
            t0 = time.perf_counter()
            c.client.submit(_empty, pure=False).result()
            lat.append(time.perf_counter() - t0)
        t0, here0 = time.perf_counter(), time.process_time()
        futures = c.client.map(lambda i: None, range(tasks), pure=False)
        c.client.gather(futures)
        per_task = (time.perf_counter() - t0) / tasks
        CPU["empty task scheduler+client"] = (time.process_time() - here0) / tasks
        return statistics.median(lat), per_task
    finally:
        c.close()


def _monte_carlo(runs: int) -> tuple[float, list[dict[str, Any]]]:
    p = sps2000.Sps2000Params()
    plan = Plan(name="SPS2000 finished structure", orbit={"altitude_km": 1000.0},
                components=sps2000.final_structure(p.length_m, p))
    base = plan.model_dump(mode="json")
    spec = sweeps.SweepSpec(mode="monte_carlo", runs=runs, seed=2026, parameters=[
        sweeps.Parameter(path="initial_attitude.rates_deg_s", distribution="normal",
                         mean=[0.0, 0.0, 0.0], std=[0.02, 0.02, 0.02]),
        sweeps.Parameter(path="initial_attitude.angles_deg.1", distribution="uniform",
                         low=-10.0, high=10.0)])
    options = sweeps.prepare_options({"model": "kinematic"})
    c = cluster.connect(None, 2, nice=0)
    try:
        c.client.wait_for_workers(2)
        warm = sweeps.SweepSpec(mode="monte_carlo", runs=4, seed=1,
                                parameters=spec.parameters)
        _sweep(c.client, base, warm, options)
        return _sweep(c.client, base, spec, options, "sps2000 mc")
    finally:
        c.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rigid-runs", type=int, default=1000)
    ap.add_argument("--mc-runs", type=int, default=1000)
    ap.add_argument("--empty-tasks", type=int, default=1000)
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, dask {dask.__version__}, "
          f"distributed {distributed.__version__}")
    print(f"load average before: {os.getloadavg()}")
    one = _rigid(1, args.rigid_runs)
    two = _rigid(2, args.rigid_runs)
    print(f"{args.rigid_runs} rigid one-orbit runs: 1 worker {one:.1f} s "
          f"({one / args.rigid_runs * 1e3:.1f} ms a run), 2 workers {two:.1f} s; "
          f"speed-up {one / two:.2f}x")
    lat, per = _overhead(args.empty_tasks)
    print(f"empty task: submit to result one at a time {lat * 1e3:.2f} ms (median of 200); "
          f"{args.empty_tasks} at once {per * 1e3:.2f} ms a task")
    wall, rows = _monte_carlo(args.mc_runs)
    agg = sweeps.aggregate("monte_carlo", ["initial_attitude.rates_deg_s",
                                           "initial_attitude.angles_deg.1"], rows)
    ex = agg["exceedance"]
    print(f"SPS2000 finished structure, kinematic Monte Carlo of {args.mc_runs} runs on 2 "
          f"workers: {wall:.1f} s ({wall / args.mc_runs * 1e3:.0f} ms a run; 1,000 runs: "
          f"{wall / args.mc_runs * 1000:.0f} s); P(> 90 deg) = {ex['exceeded']}/{ex['runs']}, "
          f"95 % Wilson [{ex['ci95'][0]:.3g}, {ex['ci95'][1]:.3g}]")
    for k, v in CPU.items():
        print(f"CPU per task, {k}: {v * 1e3:.2f} ms")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
