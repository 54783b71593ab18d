"""Command line: ``orbitwright check PLAN.json`` for batch checks, ``orbitwright sweep
PLAN.json --param PATH=START:STOP:NUM`` for sweeps on a Dask cluster.

``check`` prints a per-step table and the static verdicts; ``sweep`` prints one row per run
(its parameters, peak excursion, time of peak, final libration amplitude, tumbled, worst
margin) and, for Monte Carlo, the probability of exceeding 90° with its 95 % Wilson interval.
Both exit with

- 0 when every sampled instant is in a stable region (sweep: no run tumbled),
- 1 when any instant is unstable (sweep: a run tumbled or failed),
- 2 when the plan cannot be read or is invalid (the message names the field).
"""

from __future__ import annotations

import argparse
import sys
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from pydantic import ValidationError

from orbitwright import __version__, analysis, assess, simulation
from orbitwright.physics.construction import SequenceError
from orbitwright.physics.stability import Region
from orbitwright.plan.schema import Plan

if TYPE_CHECKING:  # the sweep imports Dask only when it runs
    from orbitwright.sweeps import SweepSpec


def _loc(parts: Sequence[object]) -> str:
    return ".".join(str(p) for p in parts)


def _table(result: analysis.PlanAnalysis, out: TextIO) -> None:
    data = analysis.to_json(result)
    header = (f"{'#':>3}  {'step':<32} {'t_end_s':>10} {'mass_kg':>12} {'k_roll':>9} "
              f"{'k_pitch':>9} {'k_yaw':>9} {'region':<10} {'min_margin':>11} {'stable':>7}")
    print(f"plan: {result.plan.name}   orbit: {result.plan.orbit.altitude_km:g} km, "
          f"period {result.orbit.period_s / 60:.2f} min", file=out)
    print(header, file=out)
    print("-" * len(header), file=out)
    for s in data["steps"]:
        print(f"{s['index']:>3}  {s['name'][:32]:<32} {s['t_end_s']:>10.1f} "
              f"{s['mass_end_kg']:>12.1f} {s['k_roll_end']:>9.4f} {s['k_pitch_end']:>9.4f} "
              f"{s['k_yaw_end']:>9.4f} {s['region_end']:<10} {s['min_margin']:>11.4g} "
              f"{100 * s['share_stable']:>6.1f}%", file=out)
    print(f"\nshare of the duration in a stable region: {100 * data['share_stable']:.1f}%",
          file=out)
    print("\nverdicts (paper Table 2, static rows):", file=out)
    for v in data["verdicts"]:
        print(f"  [{v['status'].upper():4}] {v['title']}: {v['value']:.4g} (limit "
              f"{v['limit']:.4g} {v['unit']}) at step {v['step_index']}, t = {v['t_s']:.1f} s",
              file=out)
        print(f"         {v['explanation']}", file=out)
    rows = assess.verdict_table(result.plan, result=result)
    print(f"\nverdict table (paper Table 2; docs/criteria.md): plan {assess.verdict(rows)}",
          file=out)
    for r in rows:
        value = "-" if r["value"] is None else f"{r['value']:.4g}"
        print(f"  [{r['status'].upper():10}] {r['row']}. {r['title']}: {value} {r['unit']} "
              f"({r['evidence']})", file=out)
        print(f"         {r['why']}", file=out)


def check(path: Path, samples_per_step: int, as_json: bool, out: TextIO, err: TextIO) -> int:
    """Run the check of one plan file; returns the exit status."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        print(f"error: cannot read {path}: {exc.strerror}", file=err)
        return 2
    try:
        plan = Plan.model_validate_json(text)
    except ValidationError as exc:
        for e in exc.errors():
            print(f"error: {path}: {_loc(e['loc']) or '(document)'}: {e['msg']}", file=err)
        return 2
    try:
        result = analysis.analyze(plan, samples_per_step)
    except SequenceError as exc:
        print(f"error: {path}: {_loc(exc.location)}: {exc.message}", file=err)
        return 2
    except ValueError as exc:
        print(f"error: {path}: components: {exc}", file=err)
        return 2
    if as_json:
        out.write(analysis.dumps(analysis.to_json(result)).decode())
        out.write("\n")
    else:
        _table(result, out)
    unstable = bool((result.assessment.region == Region.UNSTABLE).any())
    return 1 if unstable else 0


def _read_plan(path: Path, err: TextIO) -> Plan | None:
    try:
        return Plan.model_validate_json(path.read_text(encoding="utf-8"))
    except OSError as exc:
        print(f"error: cannot read {path}: {exc.strerror}", file=err)
    except ValidationError as exc:
        for e in exc.errors():
            print(f"error: {path}: {_loc(e['loc']) or '(document)'}: {e['msg']}", file=err)
    return None


def _numbers(text: str) -> float | list[float]:
    """``1.5`` or a vector ``1,2,3``."""
    parts = [float(x) for x in text.split(",")]
    return parts[0] if len(parts) == 1 else parts


def sweep_spec(params: Sequence[str], normal: Sequence[str], uniform: Sequence[str],
               runs: int | None, seed: int | None) -> SweepSpec:
    """The sweep of the command line: ``--param PATH=START:STOP:NUM`` or ``PATH=V1;V2;…``
    (grid), ``--normal PATH=MEAN:STD`` and ``--uniform PATH=LOW:HIGH`` (Monte Carlo, with
    ``--runs``); a vector's mean, std, low or high as ``a,b,c``. ValueError when malformed."""
    from orbitwright import sweeps

    out: list[sweeps.Parameter] = []
    for text in params:
        path, sep, rng = text.partition("=")
        if not sep:
            raise ValueError(f"--param {text!r}: write PATH=START:STOP:NUM or PATH=V1;V2")
        bits = rng.split(":")
        if len(bits) == 3:
            out.append(sweeps.Parameter(path=path, start=float(bits[0]), stop=float(bits[1]),
                                        num=int(bits[2])))
        else:
            out.append(sweeps.Parameter(path=path,
                                        values=[_numbers(v) for v in rng.split(";")]))
    for kind, items in (("normal", normal), ("uniform", uniform)):
        for text in items:
            path, sep, rng = text.partition("=")
            a, colon, b = rng.partition(":")
            if not sep or not colon:
                raise ValueError(f"--{kind} {text!r}: write PATH=A:B")
            keys = ("mean", "std") if kind == "normal" else ("low", "high")
            out.append(sweeps.Parameter.model_validate(
                {"path": path, "distribution": kind, keys[0]: _numbers(a),
                 keys[1]: _numbers(b)}))
    mode = "monte_carlo" if runs is not None else "grid"
    return sweeps.SweepSpec(mode=mode, parameters=out, runs=runs, seed=seed)


def _cell(v: Any) -> str:
    if isinstance(v, list):
        return ">".join(map(str, v)) if v and isinstance(v[0], str) else \
            "[" + ", ".join(f"{x:.6g}" for x in v) + "]"
    if isinstance(v, bool) or v is None:
        return str(v).lower()
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _sweep_table(labels: list[str], rows: list[dict[str, Any]], agg: dict[str, Any],
                 out: TextIO) -> None:
    from orbitwright import sweeps

    heads = ["#", *labels, *sweeps.METRICS]
    table = [[str(r["index"]), *(_cell(r["parameters"][k]) for k in labels),
              *((_cell(r[m]) for m in sweeps.METRICS) if r["status"] == "done"
                else [f"failed: {r['error']}"])] for r in rows]
    widths = [max([len(h)] + [len(t[i]) for t in table if i < len(t)])
              for i, h in enumerate(heads)]
    print("  ".join(h.rjust(w) for h, w in zip(heads, widths, strict=True)), file=out)
    for t in table:
        print("  ".join(c.rjust(w) for c, w in zip(t, widths, strict=False)), file=out)
    ex = agg.get("exceedance")
    if ex is not None and ex["runs"]:
        lo, hi = ex["ci95"]
        print(f"\nP(excursion >= {ex['limit_deg']:g} deg) = {ex['exceeded']}/{ex['runs']} = "
              f"{ex['probability']:.4g}, 95 % interval [{lo:.4g}, {hi:.4g}] (Wilson)", file=out)


def sweep(path: Path, spec_args: dict[str, Any], options: dict[str, Any],
          scheduler: str | None, workers: int | None, as_csv: bool, out: TextIO,
          err: TextIO) -> int:
    """Run a sweep of one plan file on the cluster at ``scheduler`` (a LocalCluster of
    ``workers`` processes otherwise); returns the exit status."""
    from orbitwright import sweeps

    plan = _read_plan(path, err)
    if plan is None:
        return 2
    try:
        spec = sweep_spec(**spec_args)
        base = plan.model_dump(mode="json")
        ex = sweeps.expand(spec, base, max_runs=1_000_000)
        sweeps.check_values(spec, base, ex)
        simulation.prepare(plan, **options)
    except sweeps.SweepError as exc:
        print(f"error: {_loc(exc.loc)}: {exc.message}", file=err)
        return 2
    except SequenceError as exc:
        print(f"error: {path}: {_loc(exc.location)}: {exc.message}", file=err)
        return 2
    except simulation.LimitError as exc:
        print(f"error: {exc.field}: {exc.message}", file=err)
        return 2
    except (ValueError, ValidationError) as exc:
        print(f"error: {exc}", file=err)
        return 2
    from orbitwright import cluster

    c = cluster.connect(scheduler, workers)
    try:
        futures, document = sweeps.submit_runs(c.client, base, ex.targets, ex.values, options,
                                               None, f"cli-sweep-{uuid.uuid4()}")
        rows = sweeps.gather_rows(futures, ex, lambda n: print(
            f"\r{n}/{len(futures)} runs", end="", file=err, flush=True))
        del document  # held until every run is done (sweeps.Sweep.document)
        print(file=err)
    finally:
        c.close()
    rows.sort(key=lambda r: r["index"])
    agg = sweeps.aggregate(spec.mode, ex.labels, rows)
    if ex.seed is not None:
        print(f"seed: {ex.seed}", file=err)
    if as_csv:
        out.write(sweeps.csv_table(ex.labels, rows))
    else:
        _sweep_table(ex.labels, rows, agg, out)
    bad = any(r["status"] != "done" or r["tumbled"] for r in rows)
    return 1 if bad else 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``orbitwright`` command."""
    parser = argparse.ArgumentParser(prog="orbitwright", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"orbitwright {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check", help="analyse plan files; non-zero exit when any instant is "
                       "unstable")
    c.add_argument("plans", nargs="+", type=Path, metavar="PLAN.json")
    c.add_argument("--samples-per-step", type=int, default=analysis.DEFAULT_SAMPLES_PER_STEP)
    c.add_argument("--json", action="store_true", help="print the full analysis as JSON")
    w = sub.add_parser("sweep", help="simulate a plan over a grid or a Monte Carlo sample of "
                       "parameters on a Dask cluster; non-zero exit when a run tumbles")
    w.add_argument("plan", type=Path, metavar="PLAN.json")
    w.add_argument("--param", action="append", default=[], metavar="PATH=START:STOP:NUM",
                   help="grid parameter: a dotted path into the plan (e.g. "
                   "steps.3.actions.0.speed_m_s) and NUM values from START to STOP, or "
                   "PATH=V1;V2;…")
    w.add_argument("--normal", action="append", default=[], metavar="PATH=MEAN:STD",
                   help="Monte Carlo parameter drawn from a normal distribution (a,b,c per axis)")
    w.add_argument("--uniform", action="append", default=[], metavar="PATH=LOW:HIGH",
                   help="Monte Carlo parameter drawn from a uniform distribution")
    w.add_argument("--runs", type=int, help="Monte Carlo draws (with --normal/--uniform)")
    w.add_argument("--seed", type=int, help="seed of the Monte Carlo draws")
    w.add_argument("--model", choices=["rigid", "kinematic", "dynamic"], default="kinematic")
    w.add_argument("--t-end-s", type=float, help="end of each run, s (default: plan end + 2 "
                   "orbits)")
    w.add_argument("--sample-s", type=float, help="output spacing of each run, s")
    w.add_argument("--scheduler", help="Dask scheduler to run on (tcp://host:8786); default: "
                   "a LocalCluster on this machine")
    w.add_argument("--workers", type=int, help="worker processes of that LocalCluster "
                   "(default: cores less one)")
    w.add_argument("--csv", action="store_true", help="print the table as CSV")
    args = parser.parse_args(argv)
    if args.command == "sweep":
        if not (args.param or args.normal or args.uniform):
            parser.error("sweep needs at least one --param, --normal or --uniform")
        if (args.normal or args.uniform) and args.runs is None:
            parser.error("--normal and --uniform need --runs")
        if args.param and args.runs is not None:
            parser.error("--param (grid) and --runs (Monte Carlo) do not mix")
        spec_args = {"params": args.param, "normal": args.normal, "uniform": args.uniform,
                     "runs": args.runs, "seed": args.seed}
        from orbitwright.sweeps import prepare_options

        options = prepare_options({"model": args.model, "t_end_s": args.t_end_s,
                                          "sample_s": args.sample_s})
        return sweep(args.plan, spec_args, options, args.scheduler, args.workers, args.csv,
                     sys.stdout, sys.stderr)
    if args.samples_per_step < 2:
        parser.error("--samples-per-step must be at least 2")
    status = 0
    for p in args.plans:
        status = max(status, check(p, args.samples_per_step, args.json, sys.stdout, sys.stderr))
    return status


if __name__ == "__main__":
    raise SystemExit(main())
