import { describe, expect, it } from "vitest";
import { formatUrl, parseUrl } from "../src/url";

describe("shareable URL", () => {
  it("round-trips plan, step, instant and tab", () => {
    const s = { plan: "abc-123", preset: null, step: 4, instant: 120, tab: "view3d" as const };
    expect(formatUrl(s)).toBe("?plan=abc-123&step=4&i=120&tab=view3d");
    expect(parseUrl(formatUrl(s))).toEqual(s);
  });
  it("names a preset when there is no stored plan", () => {
    expect(parseUrl("?preset=sps2000-c3-c1-c2&step=2")).toEqual(
      { plan: null, preset: "sps2000-c3-c1-c2", step: 2, instant: null, tab: "stability" });
  });
  it("ignores what it does not understand", () => {
    expect(parseUrl("?step=x&tab=nope&i=-3")).toEqual(
      { plan: null, preset: null, step: null, instant: -3, tab: "stability" });
    expect(formatUrl({ plan: null, preset: null, step: null, instant: null, tab: "stability" })).toBe("");
  });
});
