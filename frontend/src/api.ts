// The REST API of the backend, on the page's own origin. Every call either returns the parsed
// answer or throws an ApiError that keeps the status and the located 422 details.
import type {
  Analysis, Plan, PresetInfo, SimulationJob, SimulationOptions, StabilityMap, StoredPlan,
  StoredPlanInfo, ViewerInfo, ViewOut,
} from "./types";

export interface ErrorDetail { loc: (string | number)[]; msg: string; type: string }

export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly body: unknown,
    message: string,
  ) {
    super(message);
  }

  /** The located errors of a 422 (FastAPI's {"detail": [{loc, msg, type}]}). */
  get details(): ErrorDetail[] {
    const d = (this.body as { detail?: unknown } | null)?.detail;
    return Array.isArray(d) ? (d as ErrorDetail[]) : [];
  }
}

function messageOf(status: number, body: unknown): string {
  const d = (body as { detail?: unknown } | null)?.detail;
  if (typeof d === "string") return d;
  if (Array.isArray(d) && d.length) return d.map((e: ErrorDetail) => e.msg).join("; ");
  if (d && typeof d === "object" && "message" in d) return String((d as { message: unknown }).message);
  return `HTTP ${status}`;
}

export async function request<T>(
  method: string, path: string, body?: unknown, signal?: AbortSignal,
): Promise<T> {
  const init: RequestInit = { method, signal, headers: { Accept: "application/json" } };
  if (body !== undefined) {
    init.body = JSON.stringify(body);
    (init.headers as Record<string, string>)["Content-Type"] = "application/json";
  }
  const res = await fetch(path, init);
  const text = await res.text();
  let parsed: unknown = null;
  if (text) {
    try { parsed = JSON.parse(text); } catch { parsed = text; }
  }
  if (!res.ok) throw new ApiError(res.status, parsed, messageOf(res.status, parsed));
  return parsed as T;
}

export const api = {
  analyze: (plan: Plan, signal?: AbortSignal, samples_per_step = 50) =>
    request<Analysis>("POST", "/api/v1/analyze", { plan, samples_per_step }, signal),
  stabilityMap: () => request<StabilityMap>("GET", "/api/v1/stability-map?points=400"),
  presets: () => request<PresetInfo[]>("GET", "/api/v1/presets"),
  preset: (name: string) => request<Plan>("GET", `/api/v1/presets/${encodeURIComponent(name)}`),

  // plan store (POST → 201 {id, version, plan}; PUT {plan, version} → 409 when stale)
  listPlans: () => request<unknown>("GET", "/api/v1/plans"),
  getPlan: (id: string) => request<StoredPlan>("GET", `/api/v1/plans/${encodeURIComponent(id)}`),
  createPlan: (plan: Plan) => request<StoredPlan>("POST", "/api/v1/plans", { plan }),
  updatePlan: (id: string, plan: Plan, version: number) =>
    request<StoredPlan>("PUT", `/api/v1/plans/${encodeURIComponent(id)}`, { plan, version }),

  // simulation jobs
  submitSimulation: (plan: Plan, options: SimulationOptions) =>
    request<SimulationJob>("POST", "/api/v1/simulations", { plan, options }),
  simulation: (id: string) => request<SimulationJob>("GET", `/api/v1/simulations/${id}`),
  cancelSimulation: (id: string) => request<SimulationJob>("DELETE", `/api/v1/simulations/${id}`),
  simulationCsvUrl: (id: string) => `/api/v1/simulations/${id}/result.csv`,

  // viser 3D view
  viewer: () => request<ViewerInfo>("GET", "/api/v1/viewer"),
  createView: (plan: Plan, step_index: number, tau_s: number) =>
    request<ViewOut>("POST", "/api/v1/viewer/views", { plan, step_index, tau_s }),
  updateView: (id: string, body: Record<string, unknown>) =>
    request<ViewOut>("PATCH", `/api/v1/viewer/views/${id}`, body),

  openapi: () => request<{ paths: Record<string, Record<string, unknown>> }>("GET", "/openapi.json"),
};

/** Normalise the plan store's list answer ({data, count}; or a list) to one shape. */
export function storedPlanList(body: unknown): StoredPlanInfo[] {
  const o = body as { data?: unknown[]; items?: unknown[]; plans?: unknown[] } | null;
  const raw = Array.isArray(body) ? body : (o?.data ?? o?.items ?? o?.plans ?? []);
  return (raw as Record<string, unknown>[]).map((r) => {
    const plan = r.plan as { name?: string } | undefined;
    return {
      id: String(r.id),
      version: Number(r.version ?? 0),
      name: String(r.name ?? plan?.name ?? r.id),
      updated: (r.updated_at ?? r.updated ?? r.modified_at) as string | undefined,
    };
  });
}

/** The store's current version from a 409 body ({detail: {current_version}} or similar). */
export function conflictVersion(body: unknown): number | null {
  const seen = new Set<unknown>();
  const walk = (v: unknown): number | null => {
    if (!v || typeof v !== "object" || seen.has(v)) return null;
    seen.add(v);
    const o = v as Record<string, unknown>;
    for (const k of ["current_version", "version", "latest_version"]) {
      if (typeof o[k] === "number") return o[k] as number;
    }
    for (const x of Object.values(o)) {
      const r = walk(x);
      if (r !== null) return r;
    }
    return null;
  };
  return walk(body);
}
