// The REST API of the backend, on the page's own origin: every request of the page is made
// here. Every call either returns the parsed answer or throws an ApiError that keeps the status
// and the located 422 details; with a token on the server, every call carries it (below).
import type {
  Analysis, Plan, PresetInfo, SimulationCheck, SimulationJob, SimulationOptions, StabilityMap, StoredPlan,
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

// -- the bearer token (ORBITWRIGHT_TOKEN) -----------------------------------------------------
// A server started with a token answers 401 to every API call without it (the page itself
// loads without one). On a 401 the page asks for the token (a TokenPrompt, see
// setTokenPrompt), checks it with GET /api/v1/auth, keeps it in this tab's sessionStorage
// and sends it as "Authorization: Bearer …" on every call. Without a token on the server
// nothing is ever asked.

const TOKEN_KEY = "orbitwright.token";
export const AUTH_PATH = "/api/v1/auth";

let memoryToken: string | null = null;

function session(): Storage | null {
  try { return globalThis.sessionStorage ?? null; } catch { return null; }
}

/** The token of this tab: sessionStorage (it goes with the tab; never localStorage), or
 * memory only when the browser refuses storage. */
export const tokenStore = {
  get(): string | null {
    try {
      const s = session();
      if (s) return s.getItem(TOKEN_KEY);
    } catch { /* storage refused: memory */ }
    return memoryToken;
  },
  set(token: string | null): void {
    memoryToken = token;
    try {
      const s = session();
      if (!s) return;
      if (token === null) s.removeItem(TOKEN_KEY); else s.setItem(TOKEN_KEY, token);
    } catch { /* storage refused: memory */ }
  },
};

/** How the page asks its user for the token (main.ts: a dialog). */
export interface TokenPrompt {
  /** Ask for the token; `error` says why the last one was refused (null the first time).
   * Resolves with what the user entered, or null when they give up. */
  ask(error: string | null): Promise<string | null>;
  /** The token was accepted, or the user gave up: put the prompt away. */
  close(): void;
}

let prompt: TokenPrompt | null = null;
let asking: Promise<string | null> | null = null;
let declined = false;

/** Install (or, with null, remove) the prompt; without one a 401 is thrown as it is. */
export function setTokenPrompt(p: TokenPrompt | null): void {
  prompt = p;
  declined = false;
}

/** Whether the user cancelled the prompt: from then on a 401 is thrown as it is (no prompt
 * after prompt) until they ask for it again with signIn(). */
export function tokenDeclined(): boolean {
  return declined;
}

/** Ask for the token again (after a cancel); true once one is accepted. */
export async function signIn(): Promise<boolean> {
  declined = false;
  return (await obtainToken(tokenStore.get() !== null)) !== null;
}

export const TOKEN_REFUSED = "The server did not accept this token.";

async function send(
  method: string, path: string, token: string | null,
  opts: { body?: unknown; signal?: AbortSignal; accept?: string; keepalive?: boolean } = {},
): Promise<Response> {
  const headers: Record<string, string> = { Accept: opts.accept ?? "application/json" };
  const init: RequestInit = { method, signal: opts.signal, headers };
  if (opts.body !== undefined) {
    init.body = JSON.stringify(opts.body);
    headers["Content-Type"] = "application/json";
  }
  if (token) headers.Authorization = `Bearer ${token}`;
  if (opts.keepalive) init.keepalive = true;
  return fetch(path, init);
}

/** Ask for a token until the server accepts one (checked with GET /api/v1/auth) or the user
 * gives up (null). Calls that meet a 401 at the same time share one prompt. */
function obtainToken(refused: boolean): Promise<string | null> {
  const p = prompt;
  if (!p) return Promise.resolve(null);
  asking ??= (async () => {
    let error: string | null = refused ? TOKEN_REFUSED : null;
    try {
      for (;;) {
        const given = await p.ask(error);
        if (given === null) { declined = true; return null; }
        const token = given.trim();
        if (!token) { error = "Enter the token."; continue; }
        let res: Response;
        try {
          res = await send("GET", AUTH_PATH, token);
        } catch (e) {
          error = `Cannot reach the server: ${e instanceof Error ? e.message : String(e)}`;
          continue;
        }
        if (res.status === 401) { error = TOKEN_REFUSED; continue; }
        tokenStore.set(token);
        return token;
      }
    } finally {
      asking = null;
      p.close();
    }
  })();
  return asking;
}

/** Send a call with the token; on a 401 get a (new) token and send it again. */
async function authorised(
  method: string, path: string,
  opts: { body?: unknown; signal?: AbortSignal; accept?: string } = {},
): Promise<Response> {
  let used = tokenStore.get();
  for (;;) {
    const res = await send(method, path, used, opts);
    if (res.status !== 401 || !prompt || declined) return res;
    const current = tokenStore.get();
    if (current !== null && current !== used) { used = current; continue; } // got one meanwhile
    const next = await obtainToken(used !== null);
    if (next === null) return res;
    used = next;
  }
}

async function failure(res: Response): Promise<ApiError> {
  const text = await res.text();
  let parsed: unknown = null;
  if (text) {
    try { parsed = JSON.parse(text); } catch { parsed = text; }
  }
  return new ApiError(res.status, parsed, messageOf(res.status, parsed));
}

export async function request<T>(
  method: string, path: string, body?: unknown, signal?: AbortSignal,
): Promise<T> {
  const res = await authorised(method, path, { body, signal });
  if (!res.ok) throw await failure(res);
  const text = await res.text();
  let parsed: unknown = null;
  if (text) {
    try { parsed = JSON.parse(text); } catch { parsed = text; }
  }
  return parsed as T;
}

/** A file from the API (e.g. a CSV export), fetched with the token, as a Blob: a plain link
 * cannot send the Authorization header. */
export async function download(path: string, accept = "*/*"): Promise<Blob> {
  const res = await authorised("GET", path, { accept });
  if (!res.ok) throw await failure(res);
  return res.blob();
}

/** Let the browser save a Blob under a file name. */
export function saveBlob(blob: Blob, filename: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = filename;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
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
  /** Validate a simulation request without running it (200, or the 422 a run would get). */
  checkSimulation: (plan: Plan, options: Partial<SimulationOptions>, signal?: AbortSignal) =>
    request<SimulationCheck>("POST", "/api/v1/simulations/check", { plan, options }, signal),
  simulation: (id: string) => request<SimulationJob>("GET", `/api/v1/simulations/${id}`),
  cancelSimulation: (id: string) => request<SimulationJob>("DELETE", `/api/v1/simulations/${id}`),
  simulationCsvUrl: (id: string) => `/api/v1/simulations/${encodeURIComponent(id)}/result.csv`,
  simulationCsv: (id: string) => download(api.simulationCsvUrl(id), "text/csv"),

  // viser 3D view
  viewer: () => request<ViewerInfo>("GET", "/api/v1/viewer"),
  createView: (plan: Plan, step_index: number, tau_s: number) =>
    request<ViewOut>("POST", "/api/v1/viewer/views", { plan, step_index, tau_s }),
  updateView: (id: string, body: Record<string, unknown>) =>
    request<ViewOut>("PATCH", `/api/v1/viewer/views/${id}`, body),
  /** Close a view as the page goes away (keepalive; the stored token, never a prompt). */
  closeView: (id: string) =>
    send("DELETE", `/api/v1/viewer/views/${encodeURIComponent(id)}`, tokenStore.get(), { keepalive: true })
      .then(() => undefined, () => undefined),
  auth: () => request<{ token_required: boolean }>("GET", AUTH_PATH),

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
