"""Benchmark: the Table 1 calculator (``physics.disturbances.table1``) on the finished SPS2000.

Target (issue 11): the disturbance table of the SPS2000 preset in ≤ 200 ms. The structure is
the last instant of the ``sps2000-c1-c2-c3`` preset: its composite inertia and CG, surfaces
from its 48 plates (arrays: solar cells, two-sided; antenna panels: ``antenna_panel``) and its
124 rods (truss, an assumed 0.2 m tube diameter: the preset gives none). Orbit 1000 km
equatorial, epoch the March equinox 2025 (the Sun in the orbit plane), conical eclipse, the
paper's 11.4° dipole, NRLMSIS 2.1 at F10.7 = F10.7a = 150, Ap = 15, a 1000 A·m² residual
dipole along z, 180 samples per orbit. The baseline, timed in the same run, is one batched
``numpy.linalg.eigh`` of 10,001 3×3 matrices (as in ``bench_analyze.py``); the ratio is what to
compare across machines. Also prints the table itself (the levels in N·m).

Second part (issue 11, wired): ``POST /api/v1/disturbances``'s computation for the preset
with an environment (every step, target ≤ 200 ms), and the engine's cost with every
disturbance and the control law on against gravity gradient alone, rigid (the finished
SPS2000, 2 orbits) and kinematic (the preset's first 1.5 orbits: C1, C2, C3 moving), ratio in
the same run (target ≤ 2×).

Run: ``.venv/bin/python bench/bench_disturbances.py [--wired-only]``
"""

from __future__ import annotations

import math
import os
import platform
import sys
import time
from datetime import datetime
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orbitwright.physics import mass_properties as mp
from orbitwright.physics.control.geomagnetic import paper_pitch_law
from orbitwright.physics.disturbances import surfaces as sf
from orbitwright.physics.disturbances import table1
from orbitwright.physics.environment import geomagnetic
from orbitwright.physics.environment.circular_orbit import (
    eci_to_lvlh_matrix,
    position_velocity_eci,
)
from orbitwright.physics.environment.earth_orientation import julian_date
from orbitwright.physics.orbit import CircularOrbit
from orbitwright.plan import convert, presets
from orbitwright.plan import schema as s

from bench.bench_analyze import best_of

ROD_DIAMETER_M = 0.2
EPOCH = datetime(2025, 3, 20, 9, 0)


def finished_sps2000() -> tuple[mp.MassProperties, sf.Surfaces]:
    """Mass properties and surfaces of the preset's structure after its last step."""
    plan = presets.load_preset("sps2000-c1-c2-c3")
    seq = convert.sequence(plan)
    bodies = seq.bodies_at(len(seq.steps) - 1, math.inf)
    props = mp.composite(bodies.values())
    plates: dict[str, s.PlateComponent] = {c.id: c for c in plan.components
                                           if isinstance(c, s.PlateComponent)}
    for st in plan.steps:
        for a in st.actions:
            if isinstance(a, s.AddAction) and isinstance(a.component, s.PlateComponent):
                plates[a.component.id] = a.component
    parts = []
    for cid, body in bodies.items():
        if isinstance(body, mp.Rod):
            parts.append(sf.rod(body.start_m, body.end_m, ROD_DIAMETER_M, sf.MATERIALS["truss"]))
        elif cid in plates:
            p = plates[cid]
            material = sf.MATERIALS["antenna_panel" if "antenna" in cid else "solar_cell"]
            normal = np.array(s.axis_vector(p.normal))
            parts.append(sf.plate(p.position_m, normal, p.size_m[0] * p.size_m[1], material))
    return props, sf.concatenate(parts)


def pitch_under_control(tab: table1.DisturbanceTable, iy: float, k_pitch: float,
                        epoch_jd: float, limit_a_m2: float | None, orbits: int = 30,
                        window_rad: float = math.radians(45.0)) -> tuple[float, float]:
    """Linear pitch (paper eq. 25) from rest under the table's solar-pressure pitch torque
    (periodic in the orbit), with the paper's law (eqs. 28-29) on, or off for ``limit_a_m2``
    None; classical RK4 at 720 steps an orbit.

    Returns the largest |θ| over the last five orbits, rad, and the largest roll side-effect
    torque :math:`-M_z B_y` of the law, N·m. Gains: k_p = 0 (the law switches in and out of
    its ±45° window, and switched stiffness would pump the libration), k_d for a damping
    ratio of 0.5 while it acts (``window_rad`` π/2: always, but where B_x = 0); the field is
    the paper's 11.4° dipole turning with the Earth.
    """
    orbit = CircularOrbit(1000e3)
    rate, period = orbit.rate_rad_s, orbit.period_s
    kd = 2.0 * 0.5 * iy * rate * math.sqrt(3.0 * k_pitch)
    steps = orbits * 720
    h = orbits * period / steps
    grid = np.arange(2 * steps + 1) * (h / 2)  # every half step
    r, _ = position_velocity_eci(orbit.radius_m, rate, 0.0, 0.0, rate * grid)
    b = geomagnetic.field_lvlh("tilted_dipole", epoch_jd + grid / 86400.0, r,
                               eci_to_lvlh_matrix(0.0, 0.0, rate * grid),
                               pole_longitude_rad=table1.IGRF_2025_POLE_LONGITUDE_RAD)
    srp = np.interp(grid % period, tab.t_s, tab.torques_n_m["solar_pressure"][:, 1],
                    period=period)
    w2 = 3.0 * rate**2 * k_pitch

    def accel(j: int, theta: float, rate_: float) -> tuple[float, float]:
        mz = 0.0
        if limit_a_m2 is not None:
            mz = float(paper_pitch_law(theta, rate_, b[j], 0.0, kd, limit_a_m2,
                                       window_rad)[2])
        return (srp[j] + mz * b[j, 0]) / iy - w2 * theta, abs(mz * b[j, 1])

    theta, dtheta = 0.0, 0.0
    peak, roll = 0.0, 0.0
    for n in range(steps):
        j = 2 * n
        a1, r1 = accel(j, theta, dtheta)
        a2, _ = accel(j + 1, theta + 0.5 * h * dtheta, dtheta + 0.5 * h * a1)
        a3, _ = accel(j + 1, theta + 0.5 * h * (dtheta + 0.5 * h * a1), dtheta + 0.5 * h * a2)
        a4, _ = accel(j + 2, theta + h * (dtheta + 0.5 * h * a2), dtheta + h * a3)
        theta, dtheta = (theta + h * (dtheta + h * (a1 + a2 + a3) / 6.0),
                         dtheta + h * (a1 + 2 * a2 + 2 * a3 + a4) / 6.0)
        if n >= steps - 5 * 720:
            peak, roll = max(peak, abs(theta)), max(roll, r1)
    return peak, roll


def main() -> None:
    props, surfaces = finished_sps2000()
    orbit = table1.OrbitGeometry(1000e3)
    env = table1.Environment(julian_date(EPOCH), residual_dipole_a_m2=(0.0, 0.0, 1000.0))
    env_igrf = table1.Environment(julian_date(EPOCH), magnetic_field="igrf",
                                  residual_dipole_a_m2=(0.0, 0.0, 1000.0))
    matrices = np.random.default_rng(0).normal(size=(10_001, 3, 3))
    matrices = matrices + np.swapaxes(matrices, 1, 2)

    def run(e: table1.Environment) -> table1.DisturbanceTable:
        return table1.disturbance_table(props.inertia_kg_m2, props.cg_m, surfaces, orbit, e)

    run(env)
    run(env_igrf)  # warm the imports
    base = best_of(lambda: np.linalg.eigh(matrices), 5)
    t_default = best_of(lambda: run(env), 5)
    t_igrf = best_of(lambda: run(env_igrf), 3)
    tab = run(env)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, Python "
          f"{platform.python_version()}, numpy {np.__version__}")
    print(f"SPS2000 finished: {surfaces.count} surfaces, mass {props.mass_kg / 1e3:.1f} t, "
          f"diag(I) = {np.diag(props.inertia_kg_m2)} kg m²")
    print(f"baseline eigh(10,001 3×3): {base * 1e3:.1f} ms")
    print(f"table, tilted dipole + NRLMSIS: {t_default * 1e3:.1f} ms "
          f"({t_default / base:.2f}× baseline)")
    print(f"table, IGRF + NRLMSIS:          {t_igrf * 1e3:.1f} ms ({t_igrf / base:.2f}×)")
    gg = tab.gravity_gradient_n_m
    print(f"GG restoring at 1°: roll {gg[0]:.3g}, pitch {gg[1]:.3g} N·m")
    for name, lv in tab.levels.items():
        print(f"{name:18s} peak {np.array2string(lv.peak_n_m, precision=3)} "
              f"mean {np.array2string(lv.mean_n_m, precision=3)} "
              f"pitch 1st harmonic {lv.pitch_first_harmonic_n_m:.3g} N·m; exceeds GG: "
              f"{tab.exceeds_gravity_gradient[name]}")
    print(f"eclipse fraction {tab.eclipse_fraction:.4f}; k_pitch {tab.k_pitch:.4f}, "
          f"amplification {tab.amplification:.2f}, resonance warning {tab.resonance_warning}")
    print(f"pitch first harmonic (all) {tab.pitch_first_harmonic_n_m:.3g} N·m -> eq. (26) "
          f"amplitude {math.degrees(tab.forced_pitch_amplitude_rad):.3g}°; paper-law dipole "
          f"≥ {tab.paper_law_dipole_a_m2:.3g} A·m²")
    iy = float(props.inertia_kg_m2[1, 1])
    t0 = time.perf_counter()
    free, _ = pitch_under_control(tab, iy, tab.k_pitch, env.epoch_jd, None)
    print(f"paper's law (paper §IV.B), linear pitch from rest under the SRP torque, 30 orbits;"
          f" max |θ| over the last 5: no control {math.degrees(free):.3g}° (eq. 26 alone: "
          f"{math.degrees(tab.forced_pitch_amplitude_rad):.3g}°)")
    for limit, window in ((1e5, 45.0), (1e6, 45.0), (1e7, 45.0), (1e7, 90.0)):
        on, roll = pitch_under_control(tab, iy, tab.k_pitch, env.epoch_jd, limit,
                                       window_rad=math.radians(window))
        print(f"  limit {limit:.0e} A·m², window ±{window:.0f}°: {math.degrees(on):.3g}° "
              f"(cut {free / on:.2f}×), "
              f"roll side effect ≤ {roll:.3g} N·m (GG roll restoring at 1°: {gg[0]:.3g})")
    print(f"  ({time.perf_counter() - t0:.1f} s)")


ENVIRONMENT = {"epoch_utc": "2025-03-20T09:00:00Z", "eclipse": "conical",
               "residual_dipole_A_m2": [0.0, 0.0, 1000.0],
               "atmosphere": {"model": "nrlmsis", "f107_sfu": 150.0, "f107a_sfu": 150.0,
                              "ap": 15.0}}
ALL_TORQUES = ("gravity_gradient", "solar_pressure", "aerodynamic", "magnetic_residual")
CONTROL = {"law": "paper_pitch", "kp_n_m_rad": 0.0, "kd_n_m_s_rad": 1.0e6,
           "dipole_limit_A_m2": 1.0e7}


def wired() -> None:
    """The endpoint's table and the engine with every disturbance (module docstring)."""
    from orbitwright import simulation
    from orbitwright.api.routes.disturbances import DisturbancesRequest, disturbances
    from orbitwright.plan import sps2000

    doc = presets.load_preset("sps2000-c1-c2-c3").model_dump(mode="json", exclude_none=True)
    doc["environment"] = ENVIRONMENT
    req = DisturbancesRequest.model_validate({"plan": doc})
    from orbitwright.analysis import analyze

    disturbances(req)
    analyze(req.plan)
    matrices = np.random.default_rng(0).normal(size=(10_001, 3, 3))
    matrices = matrices + np.swapaxes(matrices, 1, 2)
    base = best_of(lambda: np.linalg.eigh(matrices), 5)
    t_analyze = best_of(lambda: analyze(req.plan), 5)
    t_table = best_of(lambda: disturbances(req), 5)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    print(f"baseline eigh(10,001 3×3): {base * 1e3:.1f} ms; /analyze of the same plan "
          f"{t_analyze * 1e3:.0f} ms")
    print(f"POST /api/v1/disturbances computation, SPS2000 preset ({len(doc['steps']) + 1} "
          f"configurations): {t_table * 1e3:.0f} ms ({t_table / base:.1f}× eigh, "
          f"{t_table / t_analyze:.2f}× /analyze)")
    final = s.Plan.model_validate({
        "name": "SPS2000 finished", "orbit": {"altitude_km": 1000.0},
        "components": [c.model_dump(exclude_none=True) for c in sps2000.final_structure(300.0)],
        "environment": ENVIRONMENT})
    period = CircularOrbit(1000e3).period_s
    kinematic = s.Plan.model_validate(doc)
    plan_end = convert.sequence(kinematic).t_end_s
    # the lengths a planner runs: the default (the plan's end + 2 orbits; the finished
    # structure has no steps: 2 orbits) and 10 orbits; from rest, and with the seeded offset
    # of the verdict's runs (orbitwright.assess.PERTURBATION)
    cases = (("rigid", final, 2.0 * period), ("rigid", final, 10.0 * period),
             ("kinematic", kinematic, plan_end + 2.0 * period),
             ("kinematic", kinematic, 10.0 * period))
    offset = simulation.Perturbation(angle_deg=0.01, rate_deg_s=1e-5, seed=0)
    for model, plan, t_end in cases:
        for perturbation in (None, offset):
            def run(torques: tuple[str, ...], control: dict[str, object] | None,
                    plan: s.Plan = plan, model: str = model, t_end: float = t_end,
                    perturbation: simulation.Perturbation | None = perturbation
                    ) -> tuple[float, int, int]:
                p = simulation.prepare(plan, model=model,  # type: ignore[arg-type]
                                       torques=torques, t_end_s=t_end, control=control,
                                       perturbation=perturbation)
                t0 = time.process_time()  # this process's CPU: the other agents' load
                r = simulation.run(p)  # inflates wall time by 2-5× on this machine
                return time.process_time() - t0, r.rhs_evaluations, len(r.segments_s)
            gg = min(run(("gravity_gradient",), None) for _ in range(REPEATS))
            every = min(run(ALL_TORQUES, CONTROL) for _ in range(REPEATS))
            print(f"{model} {t_end / period:.2f} orbits, "
                  f"{'offset' if perturbation else 'from rest'}: GG alone {gg[0]:.3f} s "
                  f"({gg[1]} evaluations, {gg[2]} segments), every disturbance + control "
                  f"{every[0]:.3f} s ({every[1]} evaluations, {every[2]} segments): "
                  f"{every[0] / gg[0]:.2f}× (evaluations {every[1] / gg[1]:.1f}×)")
    print(f"load average {os.getloadavg()[0]:.2f}")


REPEATS = 3
"""Best of this many runs of each engine case."""

if __name__ == "__main__":
    if "--wired-only" not in sys.argv:
        main()
    wired()
