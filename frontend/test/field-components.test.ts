// @vitest-environment happy-dom
// @vitest-environment-options {"url": "http://localhost/"}
// The editor's field components in a DOM: what a planner types is committed to the plan at the
// field's path (one undo step), what cannot be read is said under the field, a stiffness is
// locked and unlocked by its checkbox, and renaming a component moves the joints on it.
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import { api } from "../src/api";
import { App } from "../src/app";
import { UNLOCKED_STIFFNESS } from "../src/planops";
import { Editor } from "../src/views/editor";
import type { Plan } from "../src/api/types";

function plan(): Plan {
  return {
    name: "p", orbit: { altitude_km: 1000 },
    components: [
      { id: "base", shape: "box", mass_kg: 1000, position_m: [0, 0, 0], size_m: [2, 2, 2] },
      { id: "arm", shape: "point", mass_kg: 10, position_m: [0, 0, 20], joint: {
        parent: "mast", anchor_m: [0, 0, 5], axis: "z",
        stiffness: { translation_n_m: null, rotation_n_m_rad: [null, 50, null] } } },
    ],
    steps: [{ name: "wait", actions: [{ kind: "wait", duration_s: 60 }] }],
  };
}

function withMast(): Plan {
  const p = plan();
  return {
    ...p,
    components: [...p.components, { id: "mast", shape: "rod", mass_kg: 50, start_m: [0, 0, 0], end_m: [0, 0, 5] }],
  };
}

let app: App;

function input(id: string): HTMLInputElement {
  const el = document.getElementById(id);
  if (!el) throw new Error(`no #${id}`);
  return el as HTMLInputElement;
}

function type(id: string, text: string): void {
  const el = input(id);
  el.value = text;
  el.dispatchEvent(new Event("change", { bubbles: true }));
}

function click(id: string): void {
  const el = input(id);
  el.checked = !el.checked;
  el.dispatchEvent(new Event("change", { bubbles: true }));
}

beforeEach(() => {
  // the API does not answer here: every analysis and check stays pending
  vi.spyOn(api, "analyze").mockReturnValue(new Promise(() => undefined));
  vi.spyOn(api, "checkSimulation").mockReturnValue(new Promise(() => undefined));
  document.body.innerHTML = "<aside id=editor></aside>";
  vi.stubGlobal("fetch", (url: unknown) => { throw new Error(`no server here: ${String(url)}`); });
  app = new App(withMast());
  app.load(withMast(), { kind: "new", name: null, id: null, version: null, savedPlan: null });
  new Editor(document.getElementById("editor")!, app);
  openStructure();
});

/** Open the collapsed structure at t = 0, as a planner's click or Enter on its summary does:
 * its parts' forms are built then. */
function openStructure(): void {
  const details = document.getElementById("components") as HTMLDetailsElement;
  details.open = true;
  details.dispatchEvent(new Event("toggle"));
}

afterEach(() => {
  vi.restoreAllMocks();
  vi.unstubAllGlobals();
});

describe("field components", () => {
  it("the structure's forms are built when it is opened, once", () => {
    document.body.innerHTML = "<aside id=editor></aside>";
    new Editor(document.getElementById("editor")!, app);
    expect(document.getElementById("f-components_0_mass_kg")).toBeNull();
    expect(document.querySelector("#components summary")?.textContent).toContain("3 components");
    openStructure();
    openStructure();
    expect(document.querySelectorAll('#components li[data-kind="component"]').length).toBe(3);
    expect(input("f-components_0_mass_kg").value).toBe("1000");
  });

  it("a number is committed at its path, with an undo step", () => {
    type("f-components_0_mass_kg", " 1200 ");
    expect(app.plan.components[0].mass_kg).toBe(1200);
    app.undo();
    expect(app.plan.components[0].mass_kg).toBe(1000);
  });

  it("what is not a number stays out of the plan and is said under the field", () => {
    type("f-orbit_altitude_km", "high");
    expect(app.plan.orbit.altitude_km).toBe(1000);
    expect(input("f-orbit_altitude_km-err").textContent).toBe('"high" is not a number');
    type("f-orbit_altitude_km", "1100");
    expect(app.plan.orbit.altitude_km).toBe(1100);
  });

  it("a vector's entry changes that entry only; its error goes under the vector", () => {
    type("f-components_1_position_m_2", "25");
    expect(app.plan.components[1]).toMatchObject({ position_m: [0, 0, 25] });
    type("f-components_1_position_m_0", "x");
    expect(input("f-components_1_position_m-err").textContent).toBe('"x" is not a number');
    expect(app.plan.components[1]).toMatchObject({ position_m: [0, 0, 25] });
  });

  it("an optional text left empty is removed from the plan", () => {
    type("f-components_1_label", "tip mass");
    expect(app.plan.components[1].label).toBe("tip mass");
    type("f-components_1_label", "");
    expect("label" in app.plan.components[1]).toBe(false);
  });

  it("an axis is a name or a vector", () => {
    type("f-components_1_joint_axis", "0, 1, 0");
    expect(app.plan.components[1].joint?.axis).toEqual([0, 1, 0]);
    type("f-components_1_joint_axis", "north");
    expect(input("f-components_1_joint_axis-err").textContent).toBe("an axis name (x, -y, z …) or three numbers");
  });

  it("a stiffness is locked by its checkbox or an empty entry, and unlocked with the last value", () => {
    const hinge = "f-components_1_joint_stiffness_rotation_n_m_rad";
    expect(input(`${hinge}_1-locked`).checked).toBe(false);
    click(`${hinge}_1-locked`);
    expect(app.plan.components[1].joint?.stiffness.rotation_n_m_rad).toEqual([null, null, null]);
    expect(input(`${hinge}_1`).value).toBe("");
    click(`${hinge}_1-locked`);
    expect(app.plan.components[1].joint?.stiffness.rotation_n_m_rad).toEqual([null, 50, null]);
    click(`${hinge}_0-locked`);
    expect(app.plan.components[1].joint?.stiffness.rotation_n_m_rad).toEqual([UNLOCKED_STIFFNESS, 50, null]);
    type(`${hinge}_0`, "");
    expect(app.plan.components[1].joint?.stiffness.rotation_n_m_rad).toEqual([null, 50, null]);
    expect(input(`${hinge}_0-locked`).checked).toBe(true);
    type(`${hinge}_0`, "stiff");
    expect(input(`${hinge}-err`).textContent).toBe('"stiff" is not a number (empty: locked)');
  });

  it("renaming a component renames the joints on it, in one undo step", () => {
    type("f-components_2_id", "tower");
    expect(app.plan.components[2].id).toBe("tower");
    expect(app.plan.components[1].joint?.parent).toBe("tower");
    app.undo();
    expect(app.plan.components[1].joint?.parent).toBe("mast");
  });

  it("the joint's parent is a select of the components it may hang on", () => {
    const sel = document.getElementById("f-components_1_joint_parent") as HTMLSelectElement;
    expect([...sel.options].map((o) => o.value)).toEqual(["base", "mast"]);
    expect(sel.value).toBe("mast");
    sel.value = "base";
    sel.dispatchEvent(new Event("change", { bubbles: true }));
    expect(app.plan.components[1].joint?.parent).toBe("base");
  });
});
