import { describe, expect, it } from "vitest";
import { describePath, fieldErrors, fieldPath, nearestShown } from "../src/errors";

describe("located 422 errors", () => {
  it("drops the union tag pydantic puts after an item", () => {
    expect(fieldPath(["body", "plan", "components", 0, "box", "mass_kg"])).toBe("components.0.mass_kg");
    expect(fieldPath(["body", "plan", "steps", 3, "actions", 1, "extend", "speed_m_s"])).toBe("steps.3.actions.1.speed_m_s");
    expect(fieldPath(["body", "plan", "steps", 0, "actions", 2, "add", "component", "plate", "size_m", 1]))
      .toBe("steps.0.actions.2.component.size_m.1");
  });
  it("keeps a field that happens to be named like a tag", () => {
    expect(fieldPath(["body", "plan", "orbit", "altitude_km"])).toBe("orbit.altitude_km");
    expect(fieldPath(["body", "plan", "steps", 0, "actions", 0, "move", "component_id"])).toBe("steps.0.actions.0.component_id");
  });
  it("sets apart errors that are not about the plan", () => {
    const fe = fieldErrors([
      { loc: ["body", "samples_per_step"], msg: "too many", type: "x" },
      { loc: ["body", "plan", "components", 0, "point", "mass_kg"], msg: "Input should be greater than 0", type: "greater_than" },
    ]);
    expect(fe.other).toEqual(["too many"]);
    expect(fe.byPath.get("components.0.mass_kg")).toEqual(["Input should be greater than 0"]);
  });
  it("shows an error on the nearest field that exists", () => {
    const shown = new Set(["steps.2.actions.0.path_m"]);
    expect(nearestShown("steps.2.actions.0.path_m.1.2", (p) => shown.has(p))).toBe("steps.2.actions.0.path_m");
    expect(nearestShown("steps.9.name", (p) => shown.has(p))).toBe("");
  });
  it("describes a path in words", () => {
    expect(describePath("steps.2.actions.0.speed_m_s")).toBe("step 2 › action 0 › speed_m_s");
    expect(describePath("")).toBe("plan");
  });
});
