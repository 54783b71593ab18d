// The REST API of the backend, on the page's own origin: every request of the page is made
// here, through a client typed by the generated OpenAPI schema (openapi-fetch over
// schema.gen.ts: paths, bodies and answers are the server's). Every call either returns the
// parsed answer or throws an ApiError that keeps the status and the located 422 details; with
// a token on the server, every call carries it (below).
import createClient from "openapi-fetch";
import type {
  AdviceRequest, AuthOut, Conflict, Plan, SimulationOptions, StoredPlan, SweepRequest, ValidationError, ViewUpdate, paths,
} from "./types";

/** One located error of a 422 (FastAPI's ValidationError). */
export type ErrorDetail = ValidationError;

export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly body: unknown,
    message: string,
    /** The answer's Retry-After, s (429, 503), when it gave one. */
    readonly retryAfterS: number | null = null,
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

/** Retry-After in seconds: delta-seconds or an HTTP date (RFC 9110 §10.2.3); null without
 * one or when it cannot be read. */
export function retryAfterSeconds(value: string | null, now = Date.now()): number | null {
  if (value === null) return null;
  const v = value.trim();
  if (/^\d+$/.test(v)) return Number(v);
  if (!/^[A-Za-z]{3}, /.test(v)) return null; // an IMF-fixdate ("Thu, 17 Dec 2026 13:00:12 GMT")
  const at = Date.parse(v);
  return Number.isNaN(at) ? null : Math.max(0, Math.ceil((at - now) / 1000));
}

/** The ApiError of a failed answer (its body parsed). A 429 (this client's queue of jobs or
 * sweeps is full) says when to try again. */
function failure(res: Response, parsed: unknown): ApiError {
  const after = retryAfterSeconds(res.headers.get("Retry-After"));
  let message = messageOf(res.status, parsed);
  if (res.status === 429) {
    message = `the queue is full, retry in ${after ?? "a few"} s` + (message === "HTTP 429" ? "" : ` (${message})`);
  }
  return new ApiError(res.status, parsed, message, after);
}

/** A 503 with Retry-After (a busy server: every heavy request slot taken, often by this very
 * page's own analyses) is sent again after a delay, for as long as the waits add up to at most
 * BUSY_BUDGET_S before it is shown as an error; a Retry-After above BUSY_MAX_WAIT_S is not
 * waited for. The k-th wait (k = 0, 1, …) is busyDelayS(k, Retry-After): the server's delay,
 * doubled from 1 s so that a loaded server is not asked every second. */
export const BUSY_BUDGET_S = 120;
export const BUSY_MAX_WAIT_S = 30;

/** The k-th wait before a 503 is sent again, s: at least the server's Retry-After, at least
 * 2^k s, at most BUSY_MAX_WAIT_S. */
export function busyDelayS(k: number, afterS: number): number {
  return Math.min(BUSY_MAX_WAIT_S, Math.max(afterS, 2 ** k));
}

const wait = (s: number) => new Promise<void>((resolve) => setTimeout(resolve, s * 1000));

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

/** The page's origin (a fixed one outside a browser, for the tests). */
const ORIGIN = globalThis.location?.origin ?? "http://localhost";

function get(path: string, accept = "application/json"): Request {
  return new Request(`${ORIGIN}${path}`, { headers: { Accept: accept } });
}

/** Send a request with `token` (when there is one) as its bearer token; its body, read once
 * by the caller, goes as the text it is (a request may be sent again with another token). */
function send(req: Request, token: string | null, body?: string): Promise<Response> {
  const headers = new Headers(req.headers);
  if (token) headers.set("Authorization", `Bearer ${token}`);
  return fetch(req.url, { method: req.method, headers, body, signal: req.signal, keepalive: req.keepalive });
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
          res = await send(get(AUTH_PATH), token);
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

/** Send a call with the token; on a 401 get a (new) token and send it again; a 503 with
 * Retry-After is sent again after busyDelayS (within BUSY_BUDGET_S in all). `payload` is the
 * request's body as text (read from the request when not given). */
async function authorised(req: Request, payload?: string): Promise<Response> {
  if (payload === undefined && req.body !== null) payload = await req.text();
  let used = tokenStore.get();
  let busy = 0;
  let waitedS = 0;
  for (;;) {
    const res = await send(req, used, payload);
    if (res.status === 503) {
      const after = retryAfterSeconds(res.headers.get("Retry-After"));
      const delay = after === null ? null : busyDelayS(busy, after);
      if (after !== null && after <= BUSY_MAX_WAIT_S && delay !== null
          && waitedS + delay <= BUSY_BUDGET_S && !req.signal.aborted) {
        busy += 1;
        waitedS += delay;
        await wait(delay);
        if (req.signal.aborted) return res;
        continue;
      }
    }
    if (res.status !== 401 || !prompt || declined) return res;
    const current = tokenStore.get();
    if (current !== null && current !== used) { used = current; continue; } // got one meanwhile
    const next = await obtainToken(used !== null);
    if (next === null) return res;
    used = next;
  }
}

async function body(res: Response): Promise<unknown> {
  const text = await res.text();
  if (!text) return null;
  try { return JSON.parse(text) as unknown; } catch { return text; }
}

/** An untyped call (the OpenAPI document itself, which is not among its paths). */
export async function request<T>(method: string, path: string, payload?: unknown): Promise<T> {
  const init: RequestInit = { method, headers: { Accept: "application/json" } };
  if (payload !== undefined) {
    init.body = JSON.stringify(payload);
    (init.headers as Record<string, string>)["Content-Type"] = "application/json";
  }
  const res = await authorised(new Request(`${ORIGIN}${path}`, init));
  const parsed = await body(res);
  if (!res.ok) throw failure(res, parsed);
  return parsed as T;
}

// The JSON of the body openapi-fetch is sending: it serializes the body and hands the request
// to `fetch` in one synchronous run, so the string goes out as it is (not read back from the
// request, a copy of the whole plan on every edit).
let serialized: string | undefined;
const client = createClient<paths>({
  baseUrl: ORIGIN,
  headers: { Accept: "application/json" },
  bodySerializer: (body: unknown) => (serialized = JSON.stringify(body)),
  fetch: (req: Request) => {
    const payload = req.body === null ? undefined : serialized;
    serialized = undefined;
    return authorised(req, payload);
  },
});

/** The answer of a typed call, or its failure as an ApiError. */
async function answer<T>(call: Promise<{ data?: T; error?: unknown; response: Response }>): Promise<T> {
  const { data, error, response } = await call;
  if (!response.ok) {
    const parsed = error === "" || error === undefined ? null : error;
    throw failure(response, parsed);
  }
  return data as T;
}

/** A file from the API (e.g. a CSV export), fetched with the token, as a Blob: a plain link
 * cannot send the Authorization header. */
export async function download(path: string, accept = "*/*"): Promise<Blob> {
  const res = await authorised(get(path, accept));
  if (!res.ok) throw failure(res, await body(res));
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

/** A plan from the server (the schema's Plan; openapi-fetch's answer types widen its
 * tuples to arrays) as the dashboard holds it: with its steps (the server always sends them;
 * the schema's default is none). */
export function asPlan(p: { steps?: readonly unknown[] }): Plan {
  return (p.steps ? p : { ...p, steps: [] }) as Plan;
}

const stored = (r: Omit<StoredPlan, "plan"> & { plan: { steps?: readonly unknown[] } }): StoredPlan =>
  ({ ...r, plan: asPlan(r.plan) });
const id = (value: string) => ({ params: { path: { plan_id: value } } });
let spec: Promise<{ paths: Record<string, unknown> }> | null = null;
let specGate: Promise<unknown> = Promise.resolve();

/** Fetch the OpenAPI document (280 kB, for hasPath) only once `until` has settled (main.ts:
 * the first verdict, unless the page opens a stored plan and must know the store exists). */
export function deferSpec(until: Promise<unknown>): void {
  specGate = until.then(() => undefined, () => undefined);
}

export const api = {
  analyze: (plan: Plan, signal?: AbortSignal, samples_per_step = 50) =>
    answer(client.POST("/api/v1/analyze", { body: { plan, samples_per_step }, signal })),
  stabilityMap: () => answer(client.GET("/api/v1/stability-map", { params: { query: { points: 400 } } })),
  presets: () => answer(client.GET("/api/v1/presets")),
  preset: (name: string) =>
    answer(client.GET("/api/v1/presets/{name}", { params: { path: { name } } })).then(asPlan),

  // plan store (POST → 201 {id, version, plan}; PUT {plan, version} → 409 when stale)
  listPlans: () => answer(client.GET("/api/v1/plans")),
  getPlan: (plan_id: string) => answer(client.GET("/api/v1/plans/{plan_id}", id(plan_id))).then(stored),
  createPlan: (plan: Plan) => answer(client.POST("/api/v1/plans", { body: { plan } })).then(stored),
  updatePlan: (plan_id: string, plan: Plan, version: number) =>
    answer(client.PUT("/api/v1/plans/{plan_id}", { ...id(plan_id), body: { plan, version } })).then(stored),
  /** Remove a plan from the list (its revisions stay in the database); refused (409) when it
   * is no longer at `version`. */
  deletePlan: (plan_id: string, version: number) =>
    answer(client.DELETE("/api/v1/plans/{plan_id}", { params: { path: { plan_id }, header: { "if-match": `"${version}"` } } })),
  revisions: (plan_id: string) => answer(client.GET("/api/v1/plans/{plan_id}/revisions", id(plan_id))),
  revision: (plan_id: string, version: number) =>
    answer(client.GET("/api/v1/plans/{plan_id}/revisions/{version}", { params: { path: { plan_id, version } } }))
      .then((r) => ({ ...r, plan: asPlan(r.plan) })),
  /** Save revision `version` again as the newest (made from the plan's `current` version). */
  restoreRevision: (plan_id: string, version: number, current: number) =>
    answer(client.POST("/api/v1/plans/{plan_id}/revisions/{version}/restore", { params: { path: { plan_id, version } }, body: { version: current } })).then(stored),

  /** The paper's Table 1 for the plan's structure, step by step (needs plan.environment). */
  disturbances: (plan: Plan, dipole_limit_A_m2: number | null = null) =>
    answer(client.POST("/api/v1/disturbances", { body: { plan, dipole_limit_A_m2 } })),

  // simulation jobs
  submitSimulation: (plan: Plan, options: SimulationOptions) =>
    answer(client.POST("/api/v1/simulations", { body: { plan, options } })),
  /** Validate a simulation request without running it (200, or the 422 a run would get). */
  checkSimulation: (plan: Plan, options: SimulationOptions, signal?: AbortSignal) =>
    answer(client.POST("/api/v1/simulations/check", { body: { plan, options }, signal })),
  simulation: (job_id: string) =>
    answer(client.GET("/api/v1/simulations/{job_id}", { params: { path: { job_id } } })),
  cancelSimulation: (job_id: string) =>
    answer(client.DELETE("/api/v1/simulations/{job_id}", { params: { path: { job_id } } })),
  simulationCsvUrl: (id: string) => `/api/v1/simulations/${encodeURIComponent(id)}/result.csv`,
  simulationCsv: (id: string) => download(api.simulationCsvUrl(id), "text/csv"),

  // assessment jobs: the complete verdict table of a plan
  submitAssessment: (plan: Plan) => answer(client.POST("/api/v1/assess", { body: { plan } })),
  assessment: (job_id: string) =>
    answer(client.GET("/api/v1/assess/{job_id}", { params: { path: { job_id } } })),
  cancelAssessment: (job_id: string) =>
    answer(client.DELETE("/api/v1/assess/{job_id}", { params: { path: { job_id } } })),

  // sweeps (POST → 202 with the id; GET ?offset=N → the runs finished since the N-th)
  submitSweep: (body: SweepRequest) => answer(client.POST("/api/v1/sweeps", { body })),
  sweep: (sweep_id: string, offset: number) =>
    answer(client.GET("/api/v1/sweeps/{sweep_id}", { params: { path: { sweep_id }, query: { offset } } })),
  cancelSweep: (sweep_id: string) =>
    answer(client.DELETE("/api/v1/sweeps/{sweep_id}", { params: { path: { sweep_id } } })),
  /** One run's parameters, plan and options (to simulate it alone). */
  sweepRun: (sweep_id: string, index: number) =>
    answer(client.GET("/api/v1/sweeps/{sweep_id}/runs/{index}", { params: { path: { sweep_id, index } } })),
  sweepCsv: (id: string) => download(`/api/v1/sweeps/${encodeURIComponent(id)}/table.csv`, "text/csv"),

  // advice (POST → 202 with the id; GET → progress and, when done, the suggestions)
  submitAdvice: (body: AdviceRequest) => answer(client.POST("/api/v1/advice", { body })),
  advice: (job_id: string) => answer(client.GET("/api/v1/advice/{job_id}", { params: { path: { job_id } } })),
  cancelAdvice: (job_id: string) => answer(client.DELETE("/api/v1/advice/{job_id}", { params: { path: { job_id } } })),
  /** The report of a stored plan version (fetch it with `download`: it needs the token). */
  reportUrl: (plan_id: string, version: number, format: "html" | "pdf") =>
    `/api/v1/plans/${encodeURIComponent(plan_id)}/report?version=${version}&format=${format}`,

  // viser 3D view
  viewer: () => answer(client.GET("/api/v1/viewer")),
  createView: (plan: Plan, step_index: number, tau_s: number) =>
    answer(client.POST("/api/v1/viewer/views", { body: { plan, step_index, tau_s } })),
  updateView: (view_id: string, update: ViewUpdate) =>
    answer(client.PATCH("/api/v1/viewer/views/{view_id}", { params: { path: { view_id } }, body: update })),
  /** Close a view as the page goes away (keepalive; the stored token, never a prompt). */
  closeView: (id: string) =>
    send(new Request(`${ORIGIN}/api/v1/viewer/views/${encodeURIComponent(id)}`, {
      method: "DELETE", keepalive: true, headers: { Accept: "application/json" },
    }), tokenStore.get()).then(() => undefined, () => undefined),
  auth: (): Promise<AuthOut> => answer(client.GET("/api/v1/auth")),

  openapi: () => request<{ paths: Record<string, unknown> }>("GET", "/openapi.json"),
  /** Whether the server's OpenAPI document has a path (a service the page may offer);
   * asked once per page, false when it cannot be read. */
  hasPath: async (path: string): Promise<boolean> => {
    spec ??= specGate.then(() => api.openapi());
    try { return Boolean((await spec).paths[path]); } catch { return false; }
  },
};

/** The store's current version from the 409 of a save (plans.py's Conflict). */
export function conflictVersion(e: ApiError): number | undefined {
  return (e.body as Conflict | null)?.detail?.current_version;
}
