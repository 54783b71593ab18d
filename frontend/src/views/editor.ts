// Plan editor: orbit, initial attitude, components at t = 0 and the construction sequence.
//
// Fields commit on "change" (Enter or leaving the field) and the plan is re-analysed at once;
// the API's 422s come back located and are shown under the field they name. Steps and
// actions are added, duplicated, deleted and reordered with buttons (keyboard) or by dragging
// their handle. A component (at t = 0 or in an add action) can get a joint — parent, pivot,
// axis, springs and dampers of its slide and three hinges — for the dynamic model; a spring
// constant is a number or locked (null: the coordinate is rigid). Renaming a component renames
// the joints that hang on it too (one undo step); a plan with a joint is also checked against
// the dynamic model, whose refusals are shown at their fields like the analysis's.
import type { App } from "../app";
import { describePath, nearestShown } from "../errors";
import { ACTION_FIELDS, ACTION_TITLES, COMMON_COMPONENT_FIELDS, JOINT_FIELDS, SHAPE_FIELDS } from "../fields";
import { clear, fieldId, h } from "../dom";
import { duration, num, percent } from "../format";
import {
  addAction, addComponent, addStep, componentIds, defaultJoint, deleteAction, deleteComponent,
  deleteStep, duplicateAction, duplicateComponent, duplicateStep, getIn, moveAction,
  moveComponent, moveStep, remapIndex, renameComponent, setIn, transferAction,
} from "../planops";
import { timeline } from "../status";
import { field, type FieldHost } from "./fields";
import type { Action, ActionKind, Component, Plan, Shape, Status } from "../api/types";
import { shapeOf } from "../api/types";

const SHAPES: Shape[] = ["point", "rod", "box", "plate", "inertia"];
const KINDS: ActionKind[] = ["add", "remove", "move", "extend", "rotate", "wait"];

export class Editor {
  private expanded = new Set<number>();
  /** The structure at t = 0 is a collapsed section; its parts' forms are built when it is
   * opened (or an error is shown in it), not before the first verdict. */
  private componentsOpen = false;
  /** The editor column's scroll position, kept from its scroll events: render() puts it back
   * without asking the page for it (a read of scrollTop forces a layout of the whole page). */
  private scrollTop = 0;
  private localErrors = new Map<string, string>();
  /** The last spring constant typed for a joint coordinate (editor path), given back when the
   * planner unlocks it again. */
  private lastStiffness = new Map<string, number>();
  private dragging: { type: "step" | "action" | "component"; step: number; index: number } | null = null;

  /** How the field components commit to the plan and report what cannot be read. */
  private readonly host: FieldHost;

  constructor(private readonly root: HTMLElement, private readonly app: App) {
    this.host = {
      get plan() { return app.plan; },
      set: (path, value) => this.setField(path, value),
      commit: (path, parsed, errorPath = path) => {
        if (!parsed.ok) { this.fail(errorPath, parsed.message); return; }
        this.localErrors.delete(errorPath);
        this.setField(path, parsed.value);
      },
      fail: (path, message) => this.fail(path, message),
      rename: (path, id) => {
        // a component's id: the joints that name it as parent follow (same undo step)
        this.localErrors.delete(path);
        this.commit(renameComponent(this.app.plan, path, id));
      },
      lastStiffness: this.lastStiffness,
    };
    this.watchPending();
    const scroller = this.scroller();
    scroller.addEventListener("scroll", () => { this.scrollTop = scroller.scrollTop; }, { passive: true });
    app.on((what) => {
      if (what === "structure" || what === "source") this.render();
      if (what === "plan") this.refreshHeads();
      if (what === "analysis" || (what === "busy" && !app.busy)) this.clearWaiting();
      if (what === "analysis") this.showAnalysis();
      if (what === "check") this.showErrors();
      if (what === "selection") this.showSelection(true);
    });
    this.render();
  }

  // -- edits --------------------------------------------------------------------------------

  private commit(next: Plan, structural = false): void {
    this.app.edit(next, structural);
  }

  private setField(path: string, value: unknown): void {
    this.localErrors.delete(path);
    this.commit(setIn(this.app.plan, path, value));
  }

  private fail(path: string, message: string): void {
    this.localErrors.set(path, message);
    this.showErrors();
  }

  private structural(next: Plan): void {
    this.commit(next, true);
  }

  // -- typed, committed, analysed ------------------------------------------------------------

  /** A field being typed in says its value is not applied yet; once committed, that the map
   * and verdicts are being brought up to it, until the analysis of the edit is in. */
  private watchPending(): void {
    const box = (e: Event) => (e.target as HTMLElement).closest<HTMLElement>(".field[data-field]");
    const say = (field: HTMLElement, text: string) => {
      const el = field.querySelector<HTMLElement>(":scope > .pending");
      if (el) el.textContent = text;
    };
    this.root.addEventListener("input", (e) => {
      const field = box(e);
      if (!field || (e.target as HTMLElement).matches("select,input[type=checkbox]")) return;
      field.classList.remove("waiting");
      field.classList.add("typing");
      say(field, "not applied yet: press Enter or leave the field");
    });
    this.root.addEventListener("change", (e) => {
      const field = box(e);
      if (!field) return;
      field.classList.remove("typing");
      // the field's own listener ran first: an accepted value has started an analysis
      if (this.app.busy && this.app.analysedPlan !== this.app.plan) {
        field.classList.add("waiting");
        say(field, "applied: updating the map and verdicts…");
      } else {
        say(field, "");
      }
    });
  }

  private clearWaiting(): void {
    this.root.querySelectorAll<HTMLElement>(".field.waiting").forEach((f) => {
      f.classList.remove("waiting");
      const el = f.querySelector<HTMLElement>(":scope > .pending");
      if (el) el.textContent = "";
    });
  }

  // -- rendering ----------------------------------------------------------------------------

  /** The scrolling box: the editor column, which also holds panels of its own (the space
   * environment); only this form's element is rebuilt. */
  private scroller(): HTMLElement {
    return this.root.closest<HTMLElement>(".editor") ?? this.root;
  }

  render(): void {
    const active = document.activeElement;
    const focused = active && this.root.contains(active) ? active.id : null;
    clear(this.root);
    const plan = this.app.plan;
    this.root.append(
      h("div", { class: "error-summary", id: "error-summary", role: "alert", hidden: true }),
      this.planSection(plan),
      this.componentsSection(plan),
      this.stepsSection(plan),
      h("datalist", { id: "component-ids" }, ...componentIds(plan).map((id) => h("option", { value: id }))),
    );
    this.showAnalysis();
    this.showSelection(false);
    if (this.scrollTop > 0) this.scroller().scrollTop = this.scrollTop;
    if (focused) document.getElementById(focused)?.focus();
  }

  private planSection(plan: Plan): HTMLElement {
    return h("section", { class: "card", "aria-labelledby": "plan-h" },
      h("h2", { id: "plan-h" }, "Plan"),
      h("div", { class: "grid2" },
        field(this.host, "name", { key: "name", label: "name", type: "text" }, plan.name),
        field(this.host, "orbit.altitude_km", { key: "altitude_km", label: "orbit altitude", type: "number", unit: "km" }, plan.orbit.altitude_km),
        field(this.host, "orbit.inclination_deg", { key: "inclination_deg", label: "inclination", type: "number", unit: "deg" }, plan.orbit.inclination_deg ?? 0),
      ),
      field(this.host, "description", { key: "description", label: "description (assumptions)", type: "text" }, plan.description ?? "", true),
      h("fieldset", { class: "attitude" },
        h("legend", {}, "Initial attitude relative to LVLH (3-2-1)"),
        field(this.host, "initial_attitude.angles_deg", { key: "angles_deg", label: "angles", type: "vec3", unit: "deg", axes: ["roll", "pitch", "yaw"] }, plan.initial_attitude?.angles_deg ?? [0, 0, 0]),
        field(this.host, "initial_attitude.rates_deg_s", { key: "rates_deg_s", label: "rates (body axes)", type: "vec3", unit: "deg/s", axes: ["x", "y", "z"] }, plan.initial_attitude?.rates_deg_s ?? [0, 0, 0]),
      ),
    );
  }

  private componentsSection(plan: Plan): HTMLElement {
    const shapeSel = h("select", { id: "new-component-shape", "aria-label": "shape of the new component" },
      ...SHAPES.map((s) => h("option", { value: s }, s)));
    const list = h("ol", { class: "components" });
    const fill = () => {
      const cur = this.app.plan;
      list.append(...cur.components.map((c, i) => this.componentCard(c, i, cur.components.length)));
    };
    if (this.componentsOpen) fill();
    const details = h("details", { class: "card", id: "components", open: this.componentsOpen },
      h("summary", {}, h("h2", { class: "inline" }, `Structure at t = 0 · ${plan.components.length} components`)),
      list,
      h("div", { class: "row" }, shapeSel,
        h("button", { type: "button", onclick: () => this.structural(addComponent(this.app.plan, shapeSel.value as Shape)) }, "Add component")),
    );
    details.addEventListener("toggle", () => {
      this.componentsOpen = details.open;
      if (details.open && !list.hasChildNodes()) {
        fill();
        this.showErrors();
      }
    });
    return details;
  }

  private componentCard(c: Component, i: number, n: number): HTMLElement {
    const base = `components.${i}`;
    const card = h("li", { class: "item", dataset: { kind: "component", index: String(i) } },
      h("div", { class: "item-head" },
        this.handle("component", -1, i, `component ${c.id}`),
        h("span", { class: "tag" }, shapeOf(c)),
        h("strong", {}, c.id),
        this.buttons(
          () => this.structural(moveComponent(this.app.plan, i, i - 1)), i > 0,
          () => this.structural(moveComponent(this.app.plan, i, i + 1)), i < n - 1,
          () => this.structural(duplicateComponent(this.app.plan, i)),
          () => this.structural(deleteComponent(this.app.plan, i)), `component ${c.id}`),
      ),
      this.componentFields(c, base),
    );
    this.dropTarget(card, "component", -1, i);
    return card;
  }

  private componentFields(c: Component, base: string): HTMLElement {
    const defs = [...COMMON_COMPONENT_FIELDS, ...SHAPE_FIELDS[shapeOf(c)]];
    return h("div", { class: "fields" },
      ...defs.map((d) => field(this.host, `${base}.${d.key}`, d, (c as unknown as Record<string, unknown>)[d.key])),
      this.jointSection(c, base));
  }

  /** The component's joint: its fields and a button to remove it, or a button to add one. */
  private jointSection(c: Component, base: string): HTMLElement {
    const path = `${base}.joint`;
    const id = fieldId(path);
    const err = h("div", { class: "field-error", id: `${id}-err`, "aria-live": "polite" });
    const joint = c.joint;
    if (!joint) {
      return h("div", { class: "joint joint-none", id, dataset: { field: path } },
        h("button", {
          type: "button", id: `${id}-add`, "aria-label": `add a joint to component ${c.id}`,
          onclick: () => {
            const cur = getIn(this.app.plan, base) as Component;
            this.structural(setIn(this.app.plan, path, defaultJoint(cur)));
          },
        }, "Add a joint"),
        h("small", { class: "hint" }, " dynamic model: hang this part on a compliant joint"),
        err);
    }
    const fallback = defaultJoint(c);
    return h("fieldset", { class: "joint", id, dataset: { field: path }, "aria-describedby": `${id}-err` },
      h("legend", {}, "joint (dynamic model) ",
        h("button", {
          type: "button", class: "small danger", id: `${id}-remove`, "aria-label": `remove the joint of component ${c.id}`,
          onclick: () => this.structural(setIn(this.app.plan, path, undefined)),
        }, "remove joint")),
      h("div", { class: "fields" }, ...JOINT_FIELDS.map((d) =>
        field(this.host, `${path}.${d.key}`, d, getIn(joint, d.key) ?? getIn(fallback, d.key)))),
      err);
  }

  private stepsSection(plan: Plan): HTMLElement {
    return h("section", { class: "card", "aria-labelledby": "steps-h" },
      h("h2", { id: "steps-h" }, `Construction sequence · ${plan.steps.length} steps`),
      h("ol", { class: "steps", id: "steps" }, ...plan.steps.map((_, k) => this.stepCard(plan, k))),
      h("button", { type: "button", id: "add-step", onclick: () => {
        const at = this.app.plan.steps.length;
        this.expanded.add(at);
        this.structural(addStep(this.app.plan));
        this.app.select(at);
      } }, "Add step"),
    );
  }

  private stepCard(plan: Plan, k: number): HTMLElement {
    const step = plan.steps[k];
    const open = this.expanded.has(k);
    const n = plan.steps.length;
    const toggle = h("button", {
      type: "button", class: "expand", "aria-expanded": String(open), "aria-controls": `step-body-${k}`,
      "aria-label": `${open ? "collapse" : "expand"} step ${k}`,
      onclick: () => {
        if (this.expanded.has(k)) this.expanded.delete(k); else this.expanded.add(k);
        this.replaceStep(k);
      },
    }, open ? "▾" : "▸");
    const title = h("button", {
      type: "button", class: "step-title", "aria-label": `select step ${k}: ${step.name}`,
      onclick: () => this.app.select(k),
    }, h("span", { class: "step-line" }, h("span", { class: "step-no" }, String(k)), " ", h("span", { class: "step-name" }, step.name)),
    h("span", { class: "step-info", dataset: { stepInfo: String(k) } }));
    const card = h("li", { class: "step", id: `step-${k}`, dataset: { index: String(k) } },
      h("div", { class: "item-head" },
        this.handle("step", k, k, `step ${k}`),
        toggle,
        h("span", { class: "chip", dataset: { stepChip: String(k) } }),
        title,
        this.buttons(
          () => { this.remapExpanded(k, k - 1); this.structural(moveStep(this.app.plan, k, k - 1)); this.followMove(k, k - 1); }, k > 0,
          () => { this.remapExpanded(k, k + 1); this.structural(moveStep(this.app.plan, k, k + 1)); this.followMove(k, k + 1); }, k < n - 1,
          () => { this.structural(duplicateStep(this.app.plan, k)); },
          () => { this.expanded.delete(k); this.structural(deleteStep(this.app.plan, k)); }, `step ${k}`),
      ),
      open ? this.stepBody(step.name, step.actions, k) : null,
    );
    this.dropTarget(card, "step", k, k);
    return card;
  }

  private followMove(from: number, to: number): void {
    const sel = this.app.selectedStep;
    if (sel !== null) this.app.select(remapIndex(sel, from, to));
    document.querySelector<HTMLElement>(`#step-${to} .step-title`)?.focus();
  }

  private remapExpanded(from: number, to: number): void {
    this.expanded = new Set([...this.expanded].map((i) => remapIndex(i, from, to)));
  }

  private replaceStep(k: number): void {
    const old = document.getElementById(`step-${k}`);
    if (!old) return;
    const fresh = this.stepCard(this.app.plan, k);
    old.replaceWith(fresh);
    this.showAnalysis();
    this.showSelection(false);
    fresh.querySelector<HTMLElement>(".expand")?.focus();
  }

  private stepBody(name: string, actions: Action[], k: number): HTMLElement {
    const kindSel = h("select", { id: `new-action-kind-${k}`, "aria-label": `kind of the new action in step ${k}` },
      ...KINDS.map((x) => h("option", { value: x }, ACTION_TITLES[x])));
    return h("div", { class: "step-body", id: `step-body-${k}` },
      field(this.host, `steps.${k}.name`, { key: "name", label: "step name", type: "text" }, name),
      h("ol", { class: "actions" }, ...actions.map((a, i) => this.actionCard(a, k, i, actions.length))),
      h("div", { class: "row" }, kindSel,
        h("button", { type: "button", onclick: () => this.structural(addAction(this.app.plan, k, kindSel.value as ActionKind)) }, "Add action")),
    );
  }

  private actionCard(a: Action, k: number, i: number, n: number): HTMLElement {
    const base = `steps.${k}.actions.${i}`;
    const what = a.kind === "add" ? `${shapeOf(a.component)} ${a.component.id}`
      : "component_id" in a ? a.component_id : "";
    const fields = a.kind === "add"
      ? this.componentFields(a.component, `${base}.component`)
      : h("div", { class: "fields" }, ...ACTION_FIELDS[a.kind].map((d) =>
        field(this.host, `${base}.${d.key}`, d, (a as unknown as Record<string, unknown>)[d.key])));
    const card = h("li", { class: "item action", dataset: { kind: "action", step: String(k), index: String(i) } },
      h("div", { class: "item-head" },
        this.handle("action", k, i, `action ${i} of step ${k}`),
        h("span", { class: "tag" }, a.kind),
        h("span", {}, what),
        this.buttons(
          () => this.structural(moveAction(this.app.plan, k, i, i - 1)), i > 0,
          () => this.structural(moveAction(this.app.plan, k, i, i + 1)), i < n - 1,
          () => this.structural(duplicateAction(this.app.plan, k, i)),
          () => this.structural(deleteAction(this.app.plan, k, i)), `action ${i} of step ${k}`),
      ),
      fields,
    );
    this.dropTarget(card, "action", k, i);
    return card;
  }

  private buttons(up: () => void, canUp: boolean, down: () => void, canDown: boolean,
    dup: () => void, del: () => void, what: string): HTMLElement {
    return h("span", { class: "buttons" },
      h("button", { type: "button", class: "icon", title: "move up", "aria-label": `move ${what} up`, disabled: !canUp, onclick: up }, "↑"),
      h("button", { type: "button", class: "icon", title: "move down", "aria-label": `move ${what} down`, disabled: !canDown, onclick: down }, "↓"),
      h("button", { type: "button", class: "icon", title: "duplicate", "aria-label": `duplicate ${what}`, onclick: dup }, "copy"),
      h("button", { type: "button", class: "icon danger", title: "delete", "aria-label": `delete ${what}`, onclick: del }, "✕"),
    );
  }

  // -- drag and drop ------------------------------------------------------------------------

  private handle(type: "step" | "action" | "component", step: number, index: number, what: string): HTMLElement {
    const el = h("span", { class: "handle", draggable: "true", title: `drag to reorder ${what}`, "aria-hidden": "true" }, "⠿");
    el.addEventListener("dragstart", (e) => {
      this.dragging = { type, step, index };
      e.dataTransfer?.setData("text/plain", `${type}:${step}:${index}`);
      if (e.dataTransfer) e.dataTransfer.effectAllowed = "move";
      const card = el.closest("li");
      if (card && e.dataTransfer) e.dataTransfer.setDragImage(card, 10, 10);
    });
    el.addEventListener("dragend", () => { this.dragging = null; });
    return el;
  }

  private dropTarget(card: HTMLElement, type: "step" | "action" | "component", step: number, index: number): void {
    const accepts = () => {
      const d = this.dragging;
      if (!d) return false;
      if (type === "step") return d.type === "step" || d.type === "action";
      return d.type === type;
    };
    card.addEventListener("dragover", (e) => {
      if (!accepts()) return;
      e.preventDefault();
      e.stopPropagation();
      card.classList.add("drop");
    });
    card.addEventListener("dragleave", () => card.classList.remove("drop"));
    card.addEventListener("drop", (e) => {
      card.classList.remove("drop");
      const d = this.dragging;
      if (!d || !accepts()) return;
      e.preventDefault();
      e.stopPropagation();
      this.dragging = null;
      const plan = this.app.plan;
      if (d.type === "step" && type === "step") {
        if (d.index === index) return;
        this.remapExpanded(d.index, index);
        this.structural(moveStep(plan, d.index, index));
        this.followMove(d.index, index);
      } else if (d.type === "action" && type === "action") {
        this.structural(transferAction(plan, d.step, d.index, step, index));
      } else if (d.type === "action" && type === "step") {
        this.structural(transferAction(plan, d.step, d.index, step, plan.steps[step].actions.length - (d.step === step ? 1 : 0)));
      } else if (d.type === "component") {
        this.structural(moveComponent(plan, d.index, index));
      }
    });
  }

  /** After a field edit: the names shown in the step and component headers. */
  private refreshHeads(): void {
    const plan = this.app.plan;
    plan.steps.forEach((st, k) => {
      const el = document.querySelector(`#step-${k} .step-name`);
      if (el && el.textContent !== st.name) {
        el.textContent = st.name;
        el.closest("button")?.setAttribute("aria-label", `select step ${k}: ${st.name}`);
      }
    });
    plan.components.forEach((c, i) => {
      const el = this.root.querySelector(`li[data-kind="component"][data-index="${i}"] .item-head strong`);
      if (el && el.textContent !== c.id) el.textContent = c.id;
    });
    // a rename moves the joints that hung on the old id: their parent selects follow
    this.root.querySelectorAll<HTMLSelectElement>("select[data-path$='.joint.parent']").forEach((sel) => {
      const cur = getIn(plan, sel.dataset.path ?? "");
      if (typeof cur !== "string" || sel.value === cur) return;
      if (![...sel.options].some((o) => o.value === cur)) sel.append(h("option", { value: cur }, cur));
      sel.value = cur;
    });
  }

  // -- analysis feedback --------------------------------------------------------------------

  private showAnalysis(): void {
    const a = this.app.analysis;
    const stale = this.app.analysedPlan !== this.app.plan;
    const statuses: Map<number, Status> = new Map();
    if (a) for (const st of timeline(a).steps) statuses.set(st.index, st.status);
    document.querySelectorAll<HTMLElement>("[data-step-chip]").forEach((el) => {
      const k = Number(el.dataset.stepChip);
      const s = statuses.get(k);
      el.className = `chip ${s ?? "none"}${stale ? " stale" : ""}`;
      el.textContent = s ? s.toUpperCase() : "…";
      el.title = s ? `step ${k}: ${s}` : "not analysed";
    });
    document.querySelectorAll<HTMLElement>("[data-step-info]").forEach((el) => {
      const k = Number(el.dataset.stepInfo);
      const st = a?.steps[k];
      el.textContent = st ? `${duration(st.duration_s)} · stable ${percent(st.share_stable)} · margin ${num(st.min_margin, 3)}` : "";
    });
    this.showErrors();
  }

  private showErrors(): void {
    this.root.querySelectorAll(".field-error").forEach((el) => { el.textContent = ""; });
    this.root.querySelectorAll("[aria-invalid]").forEach((el) => el.removeAttribute("aria-invalid"));
    const all = new Map<string, string[]>();
    for (const [p, msg] of this.localErrors) all.set(p, [msg]);
    const fe = this.app.errors;
    if (fe) for (const [p, msgs] of fe.byPath) all.set(p, [...(all.get(p) ?? []), ...msgs]);
    // open the steps and components the errors are in, so their fields exist
    let reopened = false;
    for (const p of all.keys()) {
      const m = /^steps\.(\d+)\.actions/.exec(p);
      if (m && !this.expanded.has(Number(m[1]))) { this.expanded.add(Number(m[1])); reopened = true; }
      if (p.startsWith("components.") && !this.componentsOpen) { this.componentsOpen = true; reopened = true; }
    }
    if (reopened) { this.render(); return; }
    const summary = document.getElementById("error-summary");
    const items: HTMLElement[] = [];
    for (const [p, msgs] of all) {
      // the message goes under the nearest field with an error line; the entry it names (one
      // number of a vector, say) is marked when it has its own input
      const shown = nearestShown(p, (q) => document.getElementById(`${fieldId(q)}-err`) !== null);
      const exact = nearestShown(p, (q) => document.getElementById(fieldId(q)) !== null);
      const target = shown ? document.getElementById(fieldId(shown)) : null;
      const entry = exact && exact !== shown ? document.getElementById(fieldId(exact)) : null;
      const err = shown ? document.getElementById(`${fieldId(shown)}-err`) : null;
      if (err) err.textContent = [err.textContent, ...msgs].filter(Boolean).join("; ");
      target?.setAttribute("aria-invalid", "true");
      if (entry?.matches("input,select,textarea")) entry.setAttribute("aria-invalid", "true");
      else target?.querySelectorAll("input[type=text],select,textarea").forEach((i) => i.setAttribute("aria-invalid", "true"));
      const focusTarget = entry ?? target;
      items.push(h("li", {}, h("a", { href: `#${shown ? fieldId(shown) : "plan-h"}`, onclick: (e: Event) => {
        e.preventDefault();
        const el = focusTarget;
        const focusable = el?.matches("input,textarea,select") ? el : el?.querySelector<HTMLElement>("input,textarea,select");
        focusable?.focus();
        el?.scrollIntoView({ block: "center" });
      } }, describePath(p)), `: ${msgs.join("; ")}`));
    }
    for (const msg of fe?.other ?? []) items.push(h("li", {}, msg));
    if (summary) {
      clear(summary);
      summary.hidden = items.length === 0;
      const what = this.app.errorsAreDynamic
        ? "for the dynamic model — the map and verdicts are up to date"
        : "in the plan — the map and verdicts show the last valid plan";
      if (items.length) summary.append(h("strong", {}, `${items.length} problem${items.length > 1 ? "s" : ""} ${what}`), h("ul", {}, ...items));
    }
  }

  private showSelection(scroll: boolean): void {
    const k = this.app.selectedStep;
    this.root.querySelectorAll(".step.selected").forEach((el) => el.classList.remove("selected"));
    if (k === null) return;
    const card = document.getElementById(`step-${k}`);
    if (!card) return;
    card.classList.add("selected");
    if (scroll) card.scrollIntoView({ block: "nearest" });
  }
}
