"""Command line: ``orbitwright check PLAN.json`` for batch checks.

Prints a per-step table and the static verdicts, and exits with

- 0 when every sampled instant is in a stable region,
- 1 when any instant is unstable,
- 2 when the plan cannot be read or is invalid (the message names the field).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

from pydantic import ValidationError

from orbitwright import __version__, analysis
from orbitwright.physics.construction import SequenceError
from orbitwright.physics.stability import Region
from orbitwright.plan.schema import Plan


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
    args = parser.parse_args(argv)
    if args.samples_per_step < 2:
        parser.error("--samples-per-step must be at least 2")
    status = 0
    for p in args.plans:
        status = max(status, check(p, args.samples_per_step, args.json, sys.stdout, sys.stderr))
    return status


if __name__ == "__main__":
    raise SystemExit(main())
