// The space environment's results (issue 11): the paper's Table 1 for the plan's structure
// step by step (POST /api/v1/disturbances) with the forced-resonance warning and Table 2's
// "control required" among its verdicts; the environment torques and the control law for the
// Simulation tab (a small component the Simulation form mounts); the eclipse bands of the time
// plots (eclipseShapes, from the result's in_shadow column).
import { ApiError, api } from "../api";
import type { App } from "../app";
import { clear, h } from "../dom";
import { describeErrors } from "../errors";
import type { components } from "../api/schema.gen";
import type { SimulationOptions } from "../api/types";

type DisturbancesResponse = components["schemas"]["DisturbancesResponse"];
type StepDisturbances = components["schemas"]["StepDisturbances"];
type ControlIn = components["schemas"]["MagneticControl"];

/** The torque models that need the plan's environment, with their labels. */
export const ENVIRONMENT_TORQUES: [string, string][] = [
  ["solar_pressure", "solar pressure"], ["aerodynamic", "aerodynamic drag"],
  ["magnetic_residual", "residual magnetic dipole"],
];

const fmt = (v: number | null | undefined, digits = 3): string =>
  v === null || v === undefined || !Number.isFinite(v) ? "—" : Number(v).toPrecision(digits);

/** Plotly shapes shading every interval where ``in_shadow`` is true, on the x values given
 * (one band per shadow, from its first to its last sample). */
export function eclipseShapes(result: object, x: number[]): Record<string, unknown>[] {
  const shadow = (result as Record<string, unknown>).in_shadow;
  if (!Array.isArray(shadow)) return [];
  const out: Record<string, unknown>[] = [];
  let start: number | null = null;
  for (let i = 0; i <= shadow.length; i++) {
    const dark = i < shadow.length && Boolean(shadow[i]);
    if (dark && start === null) start = i;
    if (!dark && start !== null) {
      out.push({ type: "rect", xref: "x", yref: "paper", x0: x[start], x1: x[Math.min(i, x.length - 1)],
        y0: 0, y1: 1, fillcolor: "rgba(60, 60, 90, 0.12)", line: { width: 0 }, layer: "below", name: "eclipse" });
      start = null;
    }
  }
  return out;
}

/** The environment torques and the control law of the Simulation form. */
export class EnvironmentChoices {
  readonly el: HTMLElement;
  private readonly law: HTMLSelectElement;
  private readonly gains: HTMLElement;

  constructor() {
    this.law = h("select", { id: "sim-control-law", onchange: () => this.show() },
      h("option", { value: "" }, "none"),
      h("option", { value: "paper_pitch" }, "paper's geomagnetic law (eqs. 28-29)"),
      h("option", { value: "cross_product" }, "three-axis cross-product PD"));
    const field = (id: string, label: string, unit: string, value: string) =>
      h("div", { class: "field" }, h("label", { for: id }, `${label} `, h("span", { class: "unit" }, unit)),
        h("input", { id, type: "text", inputmode: "decimal", value }));
    this.gains = h("div", { id: "sim-control-gains", hidden: true },
      field("sim-control-kp", "kp", "(N·m/rad)", "0"),
      field("sim-control-kd", "kd", "(N·m·s/rad)", "0"),
      field("sim-control-limit", "dipole limit", "(A·m² per axis)", "1e6"),
      field("sim-control-window", "window", "(deg about η = 90°, paper law)", "45"));
    this.el = h("fieldset", { id: "sim-environment" }, h("legend", {}, "environment (needs the plan's environment)"),
      ...ENVIRONMENT_TORQUES.map(([k, label]) => h("label", { class: "check" },
        h("input", { type: "checkbox", name: "torque", value: k, id: `sim-torque-${k}` }), ` ${label}`)),
      h("div", { class: "field" }, h("label", { for: "sim-control-law" }, "magnetic control"), this.law),
      this.gains);
  }

  private show(): void {
    this.gains.hidden = this.law.value === "";
  }

  /** Set from a run's options (a sweep's run opened in the Simulation tab). */
  set(options: SimulationOptions): void {
    const c = options.control ?? null;
    this.law.value = c ? c.law : "";
    if (c) {
      const set = (id: string, v: number | undefined) => { (document.getElementById(id) as HTMLInputElement).value = String(v ?? ""); };
      set("sim-control-kp", c.kp_n_m_rad);
      set("sim-control-kd", c.kd_n_m_s_rad);
      set("sim-control-limit", c.dipole_limit_A_m2);
      set("sim-control-window", c.window_deg);
    }
    this.show();
  }

  /** The control option (null: none), or a message naming the bad field. */
  control(): { ok: true; value: ControlIn | null } | { ok: false; message: string } {
    if (this.law.value === "") return { ok: true, value: null };
    const read = (id: string, what: string): number | string => {
      const t = (document.getElementById(id) as HTMLInputElement).value.trim();
      const v = Number(t);
      return t !== "" && Number.isFinite(v) ? v : `${what} must be a number`;
    };
    const vals = [read("sim-control-kp", "kp"), read("sim-control-kd", "kd"),
      read("sim-control-limit", "the dipole limit"), read("sim-control-window", "the window")];
    const bad = vals.find((v) => typeof v === "string");
    if (bad !== undefined) return { ok: false, message: String(bad) };
    const [kp, kd, limit, windowDeg] = vals as number[];
    return { ok: true, value: { law: this.law.value as ControlIn["law"], kp_n_m_rad: kp, kd_n_m_s_rad: kd,
      dipole_limit_A_m2: limit, window_deg: windowDeg } };
  }
}

/** The disturbance table of the plan, on demand, with its verdicts. */
export class DisturbancesView {
  private readonly out: HTMLElement;
  private readonly message: HTMLElement;
  private readonly button: HTMLButtonElement;
  private readonly limit: HTMLInputElement;

  constructor(root: HTMLElement, private readonly app: App) {
    this.button = h("button", { type: "button", id: "dist-run", onclick: () => void this.run() }, "Compute disturbances");
    this.limit = h("input", { id: "dist-limit", type: "text", inputmode: "decimal", placeholder: "none" });
    this.message = h("div", { class: "field-error", id: "dist-message", role: "status" });
    this.out = h("div", { id: "dist-table" });
    root.append(h("div", { class: "panel-head" }, h("h2", {}, "Disturbances (paper Table 1)")),
      h("div", { class: "row" }, this.button,
        h("label", { for: "dist-limit" }, " dipole limit ", h("span", { class: "unit" }, "(A·m²)")), this.limit),
      this.message, this.out);
    app.on((what) => { if (what === "plan" || what === "source") this.stale(); });
  }

  private stale(): void {
    if (this.out.firstChild) this.out.classList.add("stale");
  }

  async run(): Promise<void> {
    this.message.textContent = "";
    const plan = this.app.plan;
    if (!plan.environment) {
      this.message.textContent = "the disturbance table needs the plan's environment: open “Space environment” in the editor";
      return;
    }
    const text = this.limit.value.trim();
    const limit = text === "" ? null : Number(text);
    if (limit !== null && !(Number.isFinite(limit) && limit > 0)) {
      this.message.textContent = "the dipole limit must be a positive number";
      return;
    }
    this.button.disabled = true;
    try {
      this.draw((await api.disturbances(plan, limit)) as DisturbancesResponse);
    } catch (e) {
      this.message.textContent = e instanceof ApiError
        ? (e.details.length ? describeErrors(e.details) : e.message) : String(e);
    } finally {
      this.button.disabled = false;
    }
  }

  private draw(b: DisturbancesResponse): void {
    clear(this.out);
    this.out.classList.remove("stale");
    const names = [...new Set(b.steps.flatMap((s) => Object.keys(s.disturbances)))];
    const head = h("tr", {}, h("th", {}, "step"), h("th", {}, "k_pitch"), h("th", {}, "GG pitch at ", String(b.deviation_deg), "° (N·m)"),
      ...names.map((n) => h("th", {}, `${n.replace("_", " ")} peak pitch (N·m)`)),
      h("th", {}, "1st harmonic (N·m)"), h("th", {}, "eclipse"), h("th", {}, "forced pitch (deg)"),
      h("th", {}, "×"), h("th", {}, "control"), h("th", {}, "dipole needed (A·m²)"));
    const rows = b.steps.map((s: StepDisturbances) => h("tr", { class: s.resonance_warning ? "warn" : "", title: s.verdict },
      h("td", {}, s.name), h("td", {}, fmt(s.k_pitch)), h("td", {}, fmt(s.gravity_gradient_n_m[1])),
      ...names.map((n) => h("td", {}, fmt(s.disturbances[n]?.peak_n_m[1]))),
      h("td", {}, fmt(s.pitch_first_harmonic_n_m)), h("td", {}, `${Math.round(100 * s.eclipse_fraction)} %`),
      h("td", {}, fmt(s.forced_pitch_amplitude_deg)), h("td", {}, fmt(s.amplification)),
      h("td", {}, s.control_required ? "required" : "—"),
      h("td", {}, fmt(s.paper_law_dipole_A_m2) + (s.dipole_limit_suffices === false ? " (over the limit)" : ""))));
    const resonant = b.steps.filter((s) => s.resonance_warning);
    const control = b.steps.filter((s) => s.control_required);
    const verdicts = h("ul", { class: "verdicts", id: "dist-verdicts" },
      h("li", { class: resonant.length ? "warn" : "pass", id: "dist-resonance" },
        resonant.length
          ? `Forced pitch resonance: k_pitch within ${fmt(b.resonance_band_k_pitch[0])}-${fmt(b.resonance_band_k_pitch[1])} at ${resonant.map((s) => s.name).join(", ")} — the orbit-rate disturbance is amplified ≥ 10×`
          : "No step is near the forced pitch resonance (k_pitch = 1/3)"),
      h("li", { class: control.length ? "fail" : "pass", id: "dist-control" },
        control.length
          ? `Control required (Table 2, last row) at ${control.length} of ${b.steps.length} configurations: a disturbance exceeds the gravity-gradient torque`
          : "No disturbance exceeds the gravity-gradient restoring torque"));
    this.out.append(verdicts, h("table", { class: "dist" }, h("thead", {}, head), h("tbody", {}, ...rows)),
      h("p", { class: "note" }, b.scope));
  }
}
