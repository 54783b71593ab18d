// A busy server in api.ts: a 503 with Retry-After is sent again after the stated delay (a few
// times) before it is an error; a 429 on submit says that the queue is full and when to retry.
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import { ApiError, BUSY_BUDGET_S, BUSY_MAX_WAIT_S, api, busyDelayS, request, retryAfterSeconds } from "../src/api";
import type { Plan } from "../src/api/types";

interface Sent { at: number; method: string; path: string; body: string | null }

/** A fake server answering each call with the next of `answers` (the last one again). */
function server(answers: (() => Response)[]) {
  const sent: Sent[] = [];
  vi.stubGlobal("fetch", vi.fn(async (url: string, init: RequestInit = {}) => {
    const u = new URL(url);
    sent.push({ at: Date.now(), method: init.method ?? "GET", path: u.pathname, body: (init.body as string | undefined) ?? null });
    return answers[Math.min(sent.length - 1, answers.length - 1)]();
  }));
  return sent;
}

const json = (body: unknown, status = 200, headers: Record<string, string> = {}) => () =>
  new Response(JSON.stringify(body), { status, headers: { "Content-Type": "application/json", ...headers } });
const busy = (after: string | null) => json({ detail: "the server is busy" }, 503, after === null ? {} : { "Retry-After": after });

const plan: Plan = { name: "p", orbit: { altitude_km: 1000 }, components: [{ id: "a", shape: "point", mass_kg: 1, position_m: [0, 0, 0] }], steps: [] };

beforeEach(() => {
  vi.useFakeTimers({ now: 1_000_000 });
});

afterEach(() => {
  vi.useRealTimers();
  vi.unstubAllGlobals();
});

describe("Retry-After", () => {
  it("reads delta-seconds and HTTP dates", () => {
    expect(retryAfterSeconds("7")).toBe(7);
    expect(retryAfterSeconds(" 0 ")).toBe(0);
    const now = Date.parse("Thu, 17 Dec 2026 13:00:00 GMT");
    expect(retryAfterSeconds("Thu, 17 Dec 2026 13:00:12 GMT", now)).toBe(12);
    expect(retryAfterSeconds("Thu, 17 Dec 2026 12:00:00 GMT", now)).toBe(0); // past: now
    expect(retryAfterSeconds(null)).toBeNull();
    expect(retryAfterSeconds("soon")).toBeNull();
    expect(retryAfterSeconds("-3")).toBeNull();
  });
});

describe("a 503 with Retry-After", () => {
  it("is sent again, body and all, after the stated delay and then answered", async () => {
    const sent = server([busy("2"), busy("3"), json({ ok: true })]);
    const call = request("POST", "/api/v1/analyze", { plan });
    await vi.advanceTimersByTimeAsync(1999);
    expect(sent).toHaveLength(1); // not before the delay
    await vi.advanceTimersByTimeAsync(1);
    expect(sent).toHaveLength(2);
    await vi.advanceTimersByTimeAsync(3000);
    expect(await call).toEqual({ ok: true });
    expect(sent.map((s) => s.at - sent[0].at)).toEqual([0, 2000, 5000]);
    expect(new Set(sent.map((s) => s.body))).toEqual(new Set([JSON.stringify({ plan })]));
  });

  it("waits at least the stated delay, doubling from 1 s, never more than the cap", () => {
    expect([0, 1, 2, 3, 4, 5, 6].map((k) => busyDelayS(k, 1))).toEqual([1, 2, 4, 8, 16, 30, 30]);
    expect(busyDelayS(0, 7)).toBe(7);
    expect(busyDelayS(3, 7)).toBe(8);
  });

  it(`is an error once the waits would pass ${BUSY_BUDGET_S} s`, async () => {
    const sent = server([busy("1")]);
    const call = api.presets().catch((e: unknown) => e);
    await vi.advanceTimersByTimeAsync(BUSY_BUDGET_S * 1000);
    const err = await call;
    // 1 + 2 + 4 + 8 + 16 + 30 + 30 = 91 s waited; one more 30 s wait would pass 120 s
    expect(sent.map((s) => (s.at - sent[0].at) / 1000)).toEqual([0, 1, 3, 7, 15, 31, 61, 91]);
    expect(err).toBeInstanceOf(ApiError);
    expect((err as ApiError).status).toBe(503);
    expect((err as ApiError).message).toBe("the server is busy");
    expect((err as ApiError).retryAfterS).toBe(1);
  });

  it("is an error at once without Retry-After, or with a delay too long to wait", async () => {
    for (const after of [null, String(BUSY_MAX_WAIT_S + 1)]) {
      const sent = server([busy(after), json({ ok: true })]);
      const err = await api.presets().catch((e: unknown) => e);
      expect((err as ApiError).status).toBe(503);
      expect(sent).toHaveLength(1);
    }
  });
});

describe("a 429 on submit", () => {
  const full = json({ detail: "2 of your sweeps are running; the limit is 2 a client" }, 429, { "Retry-After": "5" });
  const sweep = { plan, parameters: [{ path: "components.0.mass_kg", values: [1, 2] }] };

  it("says the queue is full and when to retry, with the server's reason, and is not retried", async () => {
    const sent = server([full]);
    const err = await api.submitSweep(sweep).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ApiError);
    expect((err as ApiError).status).toBe(429);
    expect((err as ApiError).retryAfterS).toBe(5);
    expect((err as ApiError).message).toBe("the queue is full, retry in 5 s (2 of your sweeps are running; the limit is 2 a client)");
    expect(sent).toHaveLength(1);
  });

  it("says so for a simulation job too", async () => {
    server([json({ detail: "3 jobs queued" }, 429, { "Retry-After": "12" })]);
    const err = await api.submitSimulation(plan, {}).catch((e: unknown) => e);
    expect((err as ApiError).message).toMatch(/^the queue is full, retry in 12 s/);
  });
});
