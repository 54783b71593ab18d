// Columns of a simulation result (POST /api/v1/simulations) as the series the plots draw.
import type { SimulationDocument, Vec3 } from "./types";

export type Series = { name: string; y: number[] };

/** One list of series per plot; every `torque_<name>_n_m` column gives three. */
export function seriesOf(r: SimulationDocument["result"]): Record<string, Series[]> {
  const vec = (rows: Vec3[], prefix: string, names = ["x", "y", "z"]): Series[] =>
    names.map((n, j) => ({ name: `${prefix}${n}`, y: rows.map((v) => v[j]) }));
  const torques: Series[] = [];
  for (const [key, v] of Object.entries(r)) {
    const m = /^torque_(.+)_n_m$/.exec(key);
    if (m && Array.isArray(v)) torques.push(...vec(v as Vec3[], `${m[1]} `));
  }
  const inertia = r.inertia_kg_m2;
  return {
    attitude: [
      { name: "roll", y: r.roll_deg }, { name: "pitch", y: r.pitch_deg }, { name: "yaw", y: r.yaw_deg },
    ],
    rates: [
      { name: "ω_x", y: r.rate_x_deg_s }, { name: "ω_y", y: r.rate_y_deg_s }, { name: "ω_z", y: r.rate_z_deg_s },
    ],
    inertia: [
      { name: "Ixx", y: inertia.map((t) => t[0][0]) }, { name: "Iyy", y: inertia.map((t) => t[1][1]) },
      { name: "Izz", y: inertia.map((t) => t[2][2]) }, { name: "Ixy", y: inertia.map((t) => t[0][1]) },
      { name: "Ixz", y: inertia.map((t) => t[0][2]) }, { name: "Iyz", y: inertia.map((t) => t[1][2]) },
    ],
    offset: vec(r.principal_axis_offset_deg, "", ["roll", "pitch", "yaw"]),
    torques,
  };
}

