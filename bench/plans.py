"""Plans for the benchmarks (generated, so the size is a parameter)."""

from __future__ import annotations

from typing import Any


def hundred_step_plan(steps: int = 100) -> dict[str, Any]:
    """A base with 20 moving parts and ``steps`` steps cycling through every action kind."""
    comps: list[dict[str, Any]] = [
        {"id": "base", "shape": "box", "mass_kg": 50000.0, "position_m": [0, 0, 0],
         "size_m": [40.0, 120.0, 30.0]},
    ]
    for k in range(8):
        comps.append({"id": f"cart{k}", "shape": "point", "mass_kg": 200.0,
                      "position_m": [0.0, -50.0 + 12.5 * k, 15.0]})
    for k in range(6):
        comps.append({"id": f"mast{k}", "shape": "rod", "mass_kg": 300.0,
                      "start_m": [-20.0 + 8 * k, 0.0, 15.0], "end_m": [-20.0 + 8 * k, 0.0, 20.0]})
    for k in range(6):
        comps.append({"id": f"arm{k}", "shape": "box", "mass_kg": 150.0,
                      "position_m": [20.0, -40.0 + 16 * k, 0.0], "size_m": [10.0, 1.0, 1.0]})
    out: list[dict[str, Any]] = []
    cart_pos = {f"cart{k}": [0.0, -50.0 + 12.5 * k, 15.0] for k in range(8)}
    mast_len = {f"mast{k}": 5.0 for k in range(6)}
    for i in range(steps):
        kind = i % 5
        if kind == 0:
            c = f"cart{(i // 5) % 8}"
            p0 = cart_pos[c]
            p1 = [p0[0] + (5.0 if (i // 5) % 2 == 0 else -5.0), p0[1], p0[2]]
            cart_pos[c] = p1
            acts: list[dict[str, Any]] = [{"kind": "move", "component_id": c,
                                           "path_m": [p0, [p0[0], p0[1] + 2.0, p0[2]], p1],
                                           "speed_m_s": 0.05}]
        elif kind == 1:
            m = f"mast{(i // 5) % 6}"
            to = 30.0 if mast_len[m] < 20 else 5.0
            mast_len[m] = to
            acts = [{"kind": "extend", "component_id": m, "to_length_m": to, "speed_m_s": 0.1}]
        elif kind == 2:
            a = f"arm{(i // 5) % 6}"
            acts = [{"kind": "rotate", "component_id": a, "axis": "y",
                     "pivot_m": [15.0, -40.0 + 16 * ((i // 5) % 6), 0.0],
                     "angle_deg": 45.0 if (i // 10) % 2 == 0 else -45.0, "rate_deg_s": 0.1}]
        elif kind == 3:
            acts = [{"kind": "wait", "duration_s": 300.0}]
        else:
            acts = [{"kind": "wait", "duration_s": 60.0},
                    {"kind": "add", "component": {"id": f"module{i}", "shape": "plate",
                                                  "mass_kg": 100.0, "position_m": [0, 0, -15],
                                                  "size_m": [30.0, 10.0], "normal": "z"}}]
        out.append({"name": f"step {i}", "actions": acts})
    return {"name": f"{steps}-step benchmark plan", "orbit": {"altitude_km": 1000.0},
            "components": comps, "steps": out}
