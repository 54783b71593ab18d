"""Sweeps: one plan simulated over a grid or a random (Monte Carlo) sample of parameters, each
run on the Dask cluster and reduced to the numbers that matter.

A parameter is a dotted path into the plan document (``steps.3.actions.0.speed_m_s``,
``components.2.mass_kg``, ``initial_attitude.rates_deg_s`` or one axis of it
``initial_attitude.rates_deg_s.0``, a joint's ``damping_…``), or the order of named groups of
steps. Grid: the Cartesian product of each parameter's values (listed, or ``start``, ``stop``,
``num`` evenly spaced). Monte Carlo: ``runs`` draws, each parameter from a normal
(``mean``, ``std``) or uniform (``low``, ``high``) distribution, per axis for a vector, or
uniformly among listed ``values``; draws come from ``numpy.random.default_rng(seed)`` in a
fixed order (parameter by parameter), so the same seed gives the same table.

Each run is reduced (:func:`reduce`) to the peak attitude excursion and its time (the
simulation's own ``attitude_excursion`` verdict, paper Table 2), the final libration amplitude
(the largest excursion over the last orbit of the run), tumbled (the excursion reached the 90°
limit) and the worst stability margin over the run (``physics.stability.assess``). The
aggregate is the curve of a one-parameter grid, and for Monte Carlo the probability of
exceeding the 90° limit with its 95 % Wilson score interval (:func:`wilson_interval`).
"""

from __future__ import annotations

import copy
import itertools
import math
import threading
import time
import uuid
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from distributed import Event, Future, as_completed
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from orbitwright import simulation
from orbitwright.cluster import Cluster
from orbitwright.jobs import QueueFull, Stopper, clear_event, failure_reason
from orbitwright.physics import stability
from orbitwright.plan.schema import Plan

METRICS = ("peak_excursion_deg", "time_of_peak_s", "final_libration_amplitude_deg",
           "tumbled", "worst_margin")
"""The numbers each run is reduced to, in the table's order."""
TUMBLE_DEG = 90.0
"""Excursion beyond which gravity gradient no longer restores the attitude (paper §III.B)."""
Z95 = 1.959963984540054
"""The 97.5 % quantile of the standard normal distribution (two-sided 95 %)."""
HISTOGRAM_EDGES_DEG = tuple(float(x) for x in range(0, 190, 10))


class SweepError(ValueError):
    """A sweep that cannot run; ``loc`` is relative to the request body."""

    def __init__(self, loc: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.loc, self.message = loc, message


Number = float
Value = float | list[float]


class Parameter(BaseModel):
    """One swept parameter: a ``path`` into the plan or the ``order`` of groups of steps."""

    model_config = ConfigDict(extra="forbid")

    path: str | None = Field(None, min_length=1, max_length=300, description="Dotted path to "
                             "a number (or a vector of numbers) of the plan, e.g. "
                             "steps.3.actions.0.speed_m_s or initial_attitude.rates_deg_s.")
    order: dict[str, list[str]] | None = Field(
        None, description="Named groups of steps (group → step names); the parameter is the "
        "order of the groups, which take the places the groups' steps hold in the plan.")
    values: list[Any] | None = Field(None, min_length=1, max_length=100_000, description=(
        "Grid: the values (numbers, vectors, or for an order: lists of group names). "
        "Monte Carlo: drawn from uniformly."))
    start: float | None = Field(None, allow_inf_nan=False)
    stop: float | None = Field(None, allow_inf_nan=False)
    num: int | None = Field(None, ge=1, le=100_000,
                            description="Grid: num values evenly spaced from start to stop.")
    distribution: Literal["normal", "uniform"] | None = Field(
        None, description="Monte Carlo: normal (mean, std) or uniform (low, high), per axis "
        "for a vector.")
    mean: Value | None = None
    std: Value | None = None
    low: Value | None = None
    high: Value | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> Parameter:
        if (self.path is None) == (self.order is None):
            raise ValueError("give either path or order")
        if self.order is not None and self.distribution is not None:
            raise ValueError("an order is drawn among its values, not from a distribution")
        return self

    @property
    def label(self) -> str:
        return self.path if self.path is not None else "order"


class SweepSpec(BaseModel):
    """What to sweep: the mode, the parameters, and for Monte Carlo the runs and the seed."""

    model_config = ConfigDict(extra="forbid")

    mode: Literal["grid", "monte_carlo"] = "grid"
    parameters: list[Parameter] = Field(min_length=1, max_length=10)
    runs: int | None = Field(None, ge=1, description="Monte Carlo: the number of draws.")
    seed: int | None = Field(None, ge=0, lt=2**63, description="Monte Carlo: the seed of the "
                             "draws (default: one chosen and reported, so that the sweep can "
                             "be repeated).")


@dataclass(frozen=True)
class Target:
    """Where a parameter goes in the plan document (picklable, sent to the workers)."""

    path: tuple[str | int, ...] | None
    groups: dict[str, list[int]] | None = None
    """For an order: group → indices of its steps in the plan."""


# -- the plan document -----------------------------------------------------------------------


def _walk(doc: Any, path: str) -> tuple[tuple[str | int, ...], Any]:
    keys: list[str | int] = []
    node = doc
    for part in path.split("."):
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ValueError(f"'{part}' at {'.'.join(map(str, keys)) or 'the plan'} is not "
                                 f"an index of a list of {len(node)}")
            keys.append(int(part))
            node = node[int(part)]
        elif isinstance(node, dict):
            if part not in node:
                raise ValueError(f"no '{part}' at {'.'.join(map(str, keys)) or 'the plan'} "
                                 f"(it has: {', '.join(sorted(node))})")
            keys.append(part)
            node = node[part]
        else:
            raise ValueError(f"{'.'.join(map(str, keys))} is a value, not an object or a list")
    return tuple(keys), node


def _shape(leaf: Any) -> int | None:
    """None for a number, n for a vector of n numbers; ValueError otherwise."""
    if isinstance(leaf, int | float) and not isinstance(leaf, bool):
        return None
    if (isinstance(leaf, list) and leaf
            and all(isinstance(x, int | float) and not isinstance(x, bool) for x in leaf)):
        return len(leaf)
    raise ValueError("the path must lead to a number or a vector of numbers")


def apply(base: dict[str, Any], targets: Sequence[Target], values: Sequence[Any]
          ) -> dict[str, Any]:
    """The plan document with each target set to its value (the base is not changed)."""
    doc = copy.deepcopy(base)
    for t, v in zip(targets, values, strict=True):
        if t.path is not None:
            node: Any = doc
            for k in t.path[:-1]:
                node = node[k]
            node[t.path[-1]] = v
        else:
            assert t.groups is not None
            steps = doc["steps"]
            slots = sorted(i for idx in t.groups.values() for i in idx)
            order = [i for g in v for i in t.groups[g]]
            moved = [steps[i] for i in order]
            for slot, st in zip(slots, moved, strict=True):
                steps[slot] = st
    return doc


# -- expansion of the parameters into runs ---------------------------------------------------


@dataclass
class Expanded:
    """The runs of a sweep: ``values[i]`` is run i's value of each parameter."""

    targets: list[Target]
    labels: list[str]
    values: list[list[Any]]
    seed: int | None


def _as_value(x: Any, dim: int | None, where: tuple[str | int, ...]) -> Value:
    try:
        if dim is None:
            if isinstance(x, bool) or not isinstance(x, int | float):
                raise TypeError
            v: Value = float(x)
        else:
            if not isinstance(x, list) or len(x) != dim:
                raise TypeError
            v = [float(e) for e in x if not isinstance(e, bool)]
            if len(v) != dim:
                raise TypeError
    except (TypeError, ValueError):
        want = "a number" if dim is None else f"a vector of {dim} numbers"
        raise SweepError(where, f"must be {want}, like the plan's value at the path") from None
    if not all(math.isfinite(e) for e in (v if isinstance(v, list) else [v])):
        raise SweepError(where, "must be finite")
    return v


def _axis(v: Value | None, dim: int | None, where: tuple[str | int, ...]) -> Any:
    if v is None:
        raise SweepError(where, "is required for this distribution")
    if isinstance(v, list) and dim is None:
        raise SweepError(where, "must be a number: the path leads to a number")
    a = np.asarray(v, dtype=float)
    if dim is not None and a.ndim == 1 and len(a) != dim:
        raise SweepError(where, f"must have {dim} values, one per axis (or be one number)")
    return a if dim is None or a.ndim == 1 else np.full(dim, float(a))


def _target(p: Parameter, base: dict[str, Any], i: int
            ) -> tuple[Target, int | None, list[list[str]] | None]:
    if p.path is not None:
        try:
            keys, leaf = _walk(base, p.path)
            dim = _shape(leaf)
        except ValueError as exc:
            raise SweepError(("parameters", i, "path"), str(exc)) from None
        return Target(keys), dim, None
    assert p.order is not None
    names = {st["name"]: k for k, st in enumerate(base.get("steps", []))}
    groups: dict[str, list[int]] = {}
    seen: set[int] = set()
    for g, steps in p.order.items():
        if not steps:
            raise SweepError(("parameters", i, "order", g), "a group needs at least one step")
        idx = []
        for s in steps:
            if s not in names:
                raise SweepError(("parameters", i, "order", g), f"no step named '{s}' in the plan")
            if names[s] in seen:
                raise SweepError(("parameters", i, "order", g), f"step '{s}' is in two groups")
            seen.add(names[s])
            idx.append(names[s])
        groups[g] = idx
    if len(groups) < 2:
        raise SweepError(("parameters", i, "order"), "an order needs at least two groups")
    if p.values is None:
        orders = [list(o) for o in itertools.permutations(groups)]
    else:
        orders = []
        for j, o in enumerate(p.values):
            if not isinstance(o, list) or sorted(map(str, o)) != sorted(groups):
                raise SweepError(("parameters", i, "values", j),
                                 "must list every group once: " + ", ".join(groups))
            orders.append([str(g) for g in o])
    return Target(None, groups), None, orders


def _grid_values(p: Parameter, dim: int | None, orders: list[list[str]] | None, i: int
                 ) -> list[Any]:
    if orders is not None:
        return list(orders)
    if p.distribution is not None:
        raise SweepError(("parameters", i, "distribution"),
                         "a grid takes values or start, stop, num; distributions are for "
                         "mode monte_carlo")
    if p.values is not None:
        return [_as_value(v, dim, ("parameters", i, "values", j)) for j, v in
                enumerate(p.values)]
    if p.start is None or p.stop is None or p.num is None:
        raise SweepError(("parameters", i), "give values, or start, stop and num")
    if dim is not None:
        raise SweepError(("parameters", i, "start"), "start/stop/num sweep a number: give one "
                         "axis of the vector (append .0, .1 or .2 to the path) or values")
    return [float(x) for x in np.linspace(p.start, p.stop, p.num)]


def _draw(p: Parameter, dim: int | None, orders: list[list[str]] | None, runs: int,
          rng: np.random.Generator, i: int) -> list[Any]:
    if orders is not None:
        return [orders[int(k)] for k in rng.integers(0, len(orders), size=runs)]
    if p.distribution is None:
        if p.values is None:
            raise SweepError(("parameters", i, "distribution"),
                             "Monte Carlo needs a distribution (normal or uniform) or values")
        vals = [_as_value(v, dim, ("parameters", i, "values", j))
                for j, v in enumerate(p.values)]
        return [vals[int(k)] for k in rng.integers(0, len(vals), size=runs)]
    size = (runs,) if dim is None else (runs, dim)
    if p.distribution == "normal":
        mean = _axis(p.mean, dim, ("parameters", i, "mean"))
        std = _axis(p.std, dim, ("parameters", i, "std"))
        if np.any(std < 0) or not np.all(np.isfinite(std)):
            raise SweepError(("parameters", i, "std"), "must be finite and not negative")
        draws = rng.normal(mean, std, size=size)
    else:
        low = _axis(p.low, dim, ("parameters", i, "low"))
        high = _axis(p.high, dim, ("parameters", i, "high"))
        if np.any(high < low):
            raise SweepError(("parameters", i, "high"), "must not be below low")
        draws = rng.uniform(low, high, size=size)
    return [float(x) for x in draws] if dim is None else [list(map(float, r)) for r in draws]


def expand(spec: SweepSpec, base: dict[str, Any], max_runs: int) -> Expanded:
    """The runs of a sweep of the plan document ``base``; :class:`SweepError` at the field
    for a path that leads nowhere, a value of the wrong shape or too many runs."""
    targets: list[Target] = []
    dims: list[tuple[int | None, list[list[str]] | None]] = []
    for i, p in enumerate(spec.parameters):
        t, dim, orders = _target(p, base, i)
        targets.append(t)
        dims.append((dim, orders))
    labels = [p.label for p in spec.parameters]
    if spec.mode == "grid":
        if spec.runs is not None or spec.seed is not None:
            raise SweepError(("runs" if spec.runs is not None else "seed",),
                             "runs and seed are for mode monte_carlo")
        axes = [_grid_values(p, d, o, i) for i, (p, (d, o)) in
                enumerate(zip(spec.parameters, dims, strict=True))]
        total = math.prod(len(a) for a in axes)
        if total > max_runs:
            raise SweepError(("parameters",), f"the grid has {total} points, above the limit "
                             f"of {max_runs} runs")
        return Expanded(targets, labels, [list(v) for v in itertools.product(*axes)], None)
    if spec.runs is None:
        raise SweepError(("runs",), "Monte Carlo needs the number of runs")
    if spec.runs > max_runs:
        raise SweepError(("runs",), f"{spec.runs} runs are above the limit of {max_runs}")
    seed = spec.seed if spec.seed is not None else int(
        np.random.SeedSequence().generate_state(1, np.uint64)[0] >> np.uint64(1))
    rng = np.random.default_rng(seed)
    cols = [_draw(p, d, o, spec.runs, rng, i) for i, (p, (d, o)) in
            enumerate(zip(spec.parameters, dims, strict=True))]
    return Expanded(targets, labels, [list(r) for r in zip(*cols, strict=True)], seed)


def check_values(spec: SweepSpec, base: dict[str, Any], ex: Expanded) -> None:
    """Grid: every value of every parameter, the others at the plan's own, gives a valid
    plan (else a :class:`SweepError` at that value). Monte Carlo draws are checked by each
    run (a draw that makes the plan invalid is a failed row with the reason)."""
    if spec.mode != "grid":
        return
    for i, t in enumerate(ex.targets):
        seen: list[Any] = []
        for v in (row[i] for row in ex.values):
            if v in seen:
                continue
            seen.append(v)
            try:
                Plan.model_validate(apply(base, [t], [v]))
            except ValidationError as exc:
                e = exc.errors()[0]
                where = ".".join(str(x) for x in e["loc"])
                raise SweepError(("parameters", i, "values", len(seen) - 1),
                                 f"with {v!r} the plan is invalid at {where}: {e['msg']}"
                                 ) from None


# -- one run (on a worker) -------------------------------------------------------------------


def reduce(doc: dict[str, Any]) -> dict[str, Any]:
    """A simulation document reduced to :data:`METRICS`."""
    verdict = next(v for v in doc["verdicts"] if v["criterion"] == "attitude_excursion")
    cols = doc["result"]
    t = np.asarray(cols["t_s"], dtype=float)
    dev = np.asarray(cols["axis_deviation_deg"], dtype=float)
    last = t >= t[-1] - float(doc["orbit_period_s"])
    rate = 2.0 * math.pi / float(doc["orbit_period_s"])
    margin = stability.assess(np.asarray(cols["inertia_kg_m2"], dtype=float), rate).margin
    return {
        "peak_excursion_deg": float(verdict["value"]),
        "time_of_peak_s": float(verdict["t_s"]),
        "final_libration_amplitude_deg": float(np.max(dev[last])),
        "tumbled": bool(verdict["value"] >= TUMBLE_DEG),
        "worst_margin": float(np.min(margin)),
    }


def run_point(base: dict[str, Any], targets: list[Target], values: list[Any],
              options: dict[str, Any], cancel: str | None) -> dict[str, Any] | None:
    """Dask task of one run: its metrics, ``{"error": …}`` when the drawn plan is invalid or
    past a limit, None when the sweep was cancelled."""
    from orbitwright.physics.construction import SequenceError
    from orbitwright.simulation import SimulationCancelled

    stop = Stopper(cancel)
    if stop():
        return None
    try:
        plan = Plan.model_validate(apply(base, targets, values))
        prepared = simulation.prepare(plan, **options)
    except ValidationError as exc:
        e = exc.errors()[0]
        return {"error": f"invalid plan at {'.'.join(map(str, e['loc']))}: {e['msg']}"}
    except SequenceError as exc:
        return {"error": f"{'.'.join(map(str, exc.location))}: {exc.message}"}
    except simulation.LimitError as exc:
        return {"error": f"{exc.field}: {exc.message}"}
    try:
        r = simulation.run(prepared, should_stop=stop, max_segment_s=prepared.period_s / 8.0)
    except SimulationCancelled:
        return None
    except (ValueError, RuntimeError) as exc:
        return {"error": f"the simulation failed: {exc}"}
    return reduce(simulation.document(prepared, r))


def prepare_options(options: dict[str, Any]) -> dict[str, Any]:
    """The keyword arguments of ``simulation.prepare`` from the API's simulation options."""
    return {"model": options.get("model", "kinematic"),
            "torques": tuple(options.get("torques", ("gravity_gradient",))),
            "t_end_s": options.get("t_end_s"), "sample_s": options.get("sample_s"),
            "kernel": options.get("kernel", "mujoco"),
            "perturbation": options.get("perturbation"),
            "control": options.get("control")}


# -- aggregates ------------------------------------------------------------------------------


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    r"""Wilson score interval of a binomial proportion k/n:

    .. math:: \frac{\hat p + z^2/2n \pm z\sqrt{\hat p(1-\hat p)/n + z^2/4n^2}}{1 + z^2/n}

    (E. B. Wilson, J. Am. Stat. Assoc. 22, 1927); unlike the normal approximation it stays in
    [0, 1] and keeps its coverage at k = 0 or n. (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # at k = 0 (k = n) the bound is exactly 0 (1); rounding would leave ~1e-17
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


def aggregate(mode: str, labels: list[str], rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Of the finished rows: the curve of a one-parameter grid, for Monte Carlo the
    probability of exceeding the 90° limit with its 95 % interval and a histogram of the peak
    excursion; the range and mean of each metric in both."""
    done = sorted((r for r in rows if r["status"] == "done"), key=lambda r: r["index"])
    out: dict[str, Any] = {"runs_done": len(done),
                           "runs_failed": sum(1 for r in rows if r["status"] == "failed")}
    summary = {}
    for m in METRICS:
        xs = [float(r[m]) for r in done]
        summary[m] = ({"min": min(xs), "max": max(xs), "mean": sum(xs) / len(xs)} if xs
                      else None)
    out["summary"] = summary
    if mode == "grid" and len(labels) == 1:
        pts = [r for r in done if isinstance(r["parameters"][labels[0]], int | float)]
        pts.sort(key=lambda r: r["parameters"][labels[0]])
        out["curve"] = {"parameter": labels[0], "x": [r["parameters"][labels[0]] for r in pts]}
        out["curve"] |= {m: [r[m] for r in pts] for m in METRICS}
    if mode == "monte_carlo":
        k = sum(1 for r in done if r["tumbled"])
        lo, hi = wilson_interval(k, len(done))
        counts, _ = np.histogram([min(r["peak_excursion_deg"], 180.0) for r in done],
                                 bins=HISTOGRAM_EDGES_DEG)
        out["exceedance"] = {"limit_deg": TUMBLE_DEG, "runs": len(done), "exceeded": k,
                             "probability": k / len(done) if done else None,
                             "ci95": [lo, hi], "method": "wilson"}
        out["histogram"] = {"edges_deg": list(HISTOGRAM_EDGES_DEG),
                            "peak_excursion_counts": counts.tolist()}
    return out


def csv_table(labels: list[str], rows: list[dict[str, Any]]) -> str:
    """The table (rows by index) as CSV: index, status, the parameters (a vector as
    ``path_x …``, an order as group names joined by '>'), the metrics, error."""
    rows = sorted(rows, key=lambda r: r["index"])
    heads: list[str] = []
    for lab in labels:
        v = rows[0]["parameters"][lab] if rows else 0.0
        if isinstance(v, list) and v and not isinstance(v[0], str):
            heads += [f"{lab}_{'xyz'[j] if len(v) == 3 else j}" for j in range(len(v))]
        else:
            heads.append(lab)
    out = [",".join(["index", "status", *heads, *METRICS, "error"])]
    for r in rows:
        cells = [str(r["index"]), r["status"]]
        for lab in labels:
            v = r["parameters"][lab]
            if isinstance(v, list) and v and isinstance(v[0], str):
                cells.append(">".join(v))
            elif isinstance(v, list):
                cells += [repr(float(x)) for x in v]
            else:
                cells.append(repr(float(v)))
        for m in METRICS:
            x = r.get(m)
            cells.append("" if x is None else str(x).lower() if isinstance(x, bool)
                         else repr(float(x)))
        err = (r.get("error") or "").replace('"', '""')
        cells.append(f'"{err}"' if err else "")
        out.append(",".join(cells))
    return "\n".join(out) + "\n"


def row(index: int, labels: list[str], values: list[Any], status: str,
        result: dict[str, Any] | None = None, error: str | None = None) -> dict[str, Any]:
    r: dict[str, Any] = {"index": index, "status": status,
                         "parameters": dict(zip(labels, values, strict=True))}
    r |= {m: (result or {}).get(m) for m in METRICS}
    r["error"] = error
    return r


# -- in the server ---------------------------------------------------------------------------


SweepStatus = Literal["running", "done", "cancelled"]


@dataclass
class Sweep:
    id: str
    owner: str
    mode: str
    labels: list[str]
    values: list[list[Any]]
    seed: int | None
    status: SweepStatus = "running"
    rows: list[dict[str, Any]] = field(default_factory=list)
    """Finished runs in the order they finished (a dashboard polls them by offset)."""
    pending: int = 0
    submitted: float = field(default_factory=time.time)
    finished: float | None = None
    futures: dict[int, Future[Any]] = field(default_factory=dict)
    document: dict[str, Future[Any]] | None = None
    """The plan document scattered to the cluster (a future per field), held until the last
    run is done: a
    scattered future released while its dependents wait gets them cancelled (dask/distributed
    #2039, #4612), which on a loaded machine lost every run of a sweep."""
    cancel_event: str = ""
    base: dict[str, Any] = field(default_factory=dict)
    """The plan document swept, and where each parameter goes in it (for :meth:`plan_of`)."""
    targets: list[Target] = field(default_factory=list)
    options: dict[str, Any] = field(default_factory=dict)
    """The keyword arguments of ``simulation.prepare`` of every run."""

    def plan_of(self, index: int) -> dict[str, Any]:
        """The plan document of run ``index``: the swept plan with the run's values."""
        return apply(self.base, self.targets, self.values[index])

    @property
    def total(self) -> int:
        return len(self.values)


class SweepManager:
    """Sweeps on the cluster: one Dask task per run, rows gathered as they finish."""

    def __init__(self, cluster: Cluster, max_active: int = 2, max_runs: int = 10_000,
                 keep_s: float = 86_400.0, keep: int = 100) -> None:
        self.cluster = cluster
        self.client = cluster.client
        self.max_active, self.max_runs, self.keep_s, self.keep = (
            max_active, max_runs, keep_s, keep)
        self._sweeps: OrderedDict[str, Sweep] = OrderedDict()
        self._lock = threading.Lock()

    def submit(self, spec: SweepSpec, base: dict[str, Any], ex: Expanded,
               options: dict[str, Any], owner: str) -> Sweep:
        """Start a sweep; :class:`~orbitwright.jobs.QueueFull` when the owner already runs
        ``max_active``."""
        with self._lock:
            self._evict()
            mine = sum(1 for s in self._sweeps.values()
                       if s.owner == owner and s.status == "running")
            if mine >= self.max_active:
                raise QueueFull(f"{mine} of your sweeps are running; the limit is "
                                f"{self.max_active} a client")
            sw = Sweep(id=str(uuid.uuid4()), owner=owner, mode=spec.mode, labels=ex.labels,
                       values=ex.values, seed=ex.seed, pending=len(ex.values), base=base,
                       targets=ex.targets, options=options)
            sw.cancel_event = f"orbitwright-sweep-cancel-{sw.id}"
            self._sweeps[sw.id] = sw
        futures, sw.document = submit_runs(self.client, base, ex.targets, ex.values, options,
                                           sw.cancel_event, f"sweep-{sw.id}")
        sw.futures = dict(enumerate(futures))
        for i, f in enumerate(futures):
            f.add_done_callback(lambda f, i=i: self._finished(sw, i, f))
        return sw

    def get(self, sweep_id: str) -> Sweep | None:
        with self._lock:
            self._evict()
            return self._sweeps.get(sweep_id)

    def snapshot(self, sw: Sweep, offset: int, limit: int) -> dict[str, Any]:
        """Progress, the rows finished from ``offset`` on and the aggregate so far."""
        with self._lock:
            rows = list(sw.rows)
            status, finished = sw.status, sw.finished
        return {"id": sw.id, "status": status, "mode": sw.mode, "seed": sw.seed,
                "parameters": sw.labels, "total": sw.total, "finished_runs": len(rows),
                "progress": len(rows) / sw.total, "submitted": sw.submitted,
                "finished": finished, "offset": offset,
                "next_offset": min(len(rows), offset + limit),
                "rows": rows[offset:offset + limit],
                "aggregate": aggregate(sw.mode, sw.labels, rows)}

    def cancel(self, sweep_id: str) -> Sweep | None:
        sw = self.get(sweep_id)
        if sw is None:
            return None
        with self._lock:
            if sw.status != "running":
                return sw
            sw.status, sw.finished = "cancelled", time.time()
            futures = list(sw.futures.values())
            sw.document = None
        Event(sw.cancel_event, client=self.client).set()
        self.client.cancel(futures)
        return sw

    def stop(self) -> None:
        for key in list(self._sweeps):
            self.cancel(key)

    def _finished(self, sw: Sweep, i: int, f: Future[Any]) -> None:
        r = to_row(i, sw.labels, sw.values[i], f)
        last = False
        with self._lock:
            sw.futures.pop(i, None)
            sw.pending -= 1
            if sw.status == "running":
                sw.rows.append(r)
            if sw.pending == 0 and sw.status == "running":
                sw.status, sw.finished = "done", time.time()
                sw.document = None
                last = True
        if last:
            clear_event(self.client, sw.cancel_event)

    def _evict(self) -> None:
        now = time.time()
        done = [k for k, s in self._sweeps.items() if s.status != "running"]
        for k in done[: max(0, len(done) - self.keep)]:
            del self._sweeps[k]
        for k in [k for k, s in self._sweeps.items() if s.finished is not None
                  and now - s.finished > self.keep_s]:
            del self._sweeps[k]


def submit_runs(client: Any, base: dict[str, Any], targets: list[Target],
                values: list[list[Any]], options: dict[str, Any], cancel: str | None,
                prefix: str) -> tuple[list[Future[Any]], dict[str, Future[Any]]]:
    """One task per run (the plan document sent to the cluster once), keys ``prefix-i``; and
    the scattered document, which the caller holds until every run is done (:class:`Sweep`'s
    ``document``)."""
    base_f = client.scatter(base, hash=False)
    n = len(values)
    futures: list[Future[Any]] = client.map(
        run_point, [base_f] * n, [targets] * n, values, [options] * n, [cancel] * n,
        key=[f"{prefix}-{i}" for i in range(n)], pure=False, retries=0)
    return futures, base_f


def to_row(i: int, labels: list[str], values: list[Any], f: Future[Any]) -> dict[str, Any]:
    """The table row of a finished run's future: *done*, or *failed* with the reason — also
    for a run the cluster cancelled or lost (a cancel of the sweep drops its rows before
    this matters: :meth:`SweepManager._finished`), never silently left out."""
    try:
        if f.status == "error":
            return row(i, labels, values, "failed", error=failure_reason(f.exception()))
        if f.status != "finished":
            return row(i, labels, values, "failed",
                       error=f"the cluster did not run it to the end (its task is {f.status})")
        out = f.result()
        if "error" in out:
            return row(i, labels, values, "failed", error=out["error"])
        return row(i, labels, values, "done", out)
    except Exception as exc:  # a result that could not be fetched
        return row(i, labels, values, "failed", error=failure_reason(exc))


def gather_rows(futures: list[Future[Any]], ex: Expanded,
                progress: Callable[[int], None] | None = None) -> list[dict[str, Any]]:
    """The rows of a sweep's futures as they finish (each released once read), by index."""
    index = {f.key: i for i, f in enumerate(futures)}
    rows = []
    for n, f in enumerate(as_completed(futures), 1):
        i = index[f.key]
        rows.append(to_row(i, ex.labels, ex.values[i], f))
        f.release()
        if progress is not None:
            progress(n)
    return sorted(rows, key=lambda r: r["index"])
