// Orbitwright planning dashboard: the plan editor on the left; the timeline strip, the
// stability map and verdicts, the 3D view and the simulation on the right. Everything shown
// comes from the REST API on this page's origin.
import "./style.css";
import {
  ApiError, api, conflictVersion, setTokenPrompt, signIn, storedPlanList, tokenDeclined, type TokenPrompt,
} from "./api";
import { App } from "./app";
import { clear, h } from "./dom";
import { emptyPlan } from "./planops";
import type { Plan, PresetInfo } from "./types";
import { parseUrl, type Tab } from "./url";
import { Editor } from "./views/editor";
import { MapView } from "./views/map";
import { SimulationView } from "./views/simulation";
import { TimelineStrip, VerdictsView } from "./views/verdicts";
import { Viewer3D } from "./views/viewer3d";

const TAB_LABELS: [Tab, string][] = [["stability", "Stability"], ["view3d", "3D view"], ["simulation", "Simulation"]];

function layout(): Record<string, HTMLElement> {
  const root = document.getElementById("app")!;
  const el = {
    header: h("header", { class: "topbar" }),
    editor: h("aside", { class: "editor", id: "editor", "aria-label": "plan editor" }),
    timeline: h("section", { class: "timeline card", "aria-label": "timeline" }),
    tabs: h("div", { class: "tabs", role: "tablist", "aria-label": "views" }),
    stability: h("section", { class: "panel", id: "panel-stability", role: "tabpanel", "aria-labelledby": "tab-stability" }),
    map: h("div", { class: "card map" }),
    verdicts: h("div", { class: "card verdicts-card" }),
    view3d: h("section", { class: "panel card", id: "panel-view3d", role: "tabpanel", "aria-labelledby": "tab-view3d" }),
    simulation: h("section", { class: "panel card", id: "panel-simulation", role: "tabpanel", "aria-labelledby": "tab-simulation" }),
    dialog: h("dialog", { id: "dialog", "aria-modal": "true" }),
  };
  el.stability.append(el.map, el.verdicts);
  root.append(el.header, h("main", { class: "layout" }, el.editor,
    h("div", { class: "views" }, el.timeline, el.tabs, el.stability, el.view3d, el.simulation)), el.dialog);
  return el;
}

/** The dialog that asks for the server's token (ORBITWRIGHT_TOKEN) when a call answers 401. It
 * stays open, with the reason, until the token is accepted or the user cancels (then
 * `onCancel`: the page offers to ask again). */
function tokenDialog(onCancel: () => void): TokenPrompt {
  const input = h("input", {
    id: "token-input", name: "token", type: "password", required: true, autocomplete: "current-password",
    spellcheck: "false", autocapitalize: "off", "aria-describedby": "token-help token-error",
  });
  const error = h("p", { id: "token-error", class: "field-error", role: "alert" });
  const submit = h("button", { type: "submit", id: "token-submit" }, "Continue");
  const cancel = h("button", { type: "button", id: "token-cancel" }, "Cancel");
  const form = h("form", { id: "token-form", novalidate: true },
    h("h2", { id: "token-title" }, "Access token required"),
    h("p", { id: "token-help" }, "This server asks for an access token (ORBITWRIGHT_TOKEN). It is kept in this browser tab only and forgotten when the tab closes."),
    h("div", { class: "field" }, h("label", { for: "token-input" }, "Access token"), input),
    error,
    h("div", { class: "row" }, submit, cancel));
  const d = h("dialog", { id: "token-dialog", "aria-labelledby": "token-title", "aria-describedby": "token-help" }, form);
  document.body.append(d);
  let answer: ((token: string | null) => void) | null = null;
  const reply = (token: string | null) => {
    const r = answer;
    answer = null;
    r?.(token);
  };
  form.addEventListener("submit", (e) => {
    e.preventDefault();
    if (!answer) return;
    submit.disabled = true;
    error.textContent = "";
    input.removeAttribute("aria-invalid");
    reply(input.value);
  });
  const cancelled = () => {
    if (!answer) return;
    reply(null);
    onCancel();
  };
  cancel.addEventListener("click", cancelled);
  d.addEventListener("cancel", (e) => { e.preventDefault(); cancelled(); }); // Escape
  return {
    ask(why) {
      error.textContent = why ?? "";
      if (why) input.setAttribute("aria-invalid", "true"); else input.removeAttribute("aria-invalid");
      submit.disabled = false;
      if (!d.open) d.showModal();
      input.focus();
      input.select();
      return new Promise((resolve) => { answer = resolve; });
    },
    close() {
      reply(null);
      input.value = "";
      if (d.open) d.close();
    },
  };
}

async function main(): Promise<void> {
  const el = layout();
  // with a token on the server: asked for on the first 401; after a cancel, this button asks
  // again, and the page reloads with it (its state is in the URL, the token in the tab)
  const tokenButton = h("button", { type: "button", id: "token-open", hidden: true, onclick: () => {
    signIn().then((ok) => { if (ok) window.location.reload(); }, () => undefined);
  } }, "Enter access token");
  setTokenPrompt(tokenDialog(() => { tokenButton.hidden = false; }));
  // after a cancel, every call meets its 401: expected, not an error of the page (some views
  // start a call without a catch)
  window.addEventListener("unhandledrejection", (e) => {
    if (e.reason instanceof ApiError && e.reason.status === 401 && tokenDeclined()) e.preventDefault();
  });
  const url = parseUrl(window.location.search);
  const app = new App(emptyPlan());
  app.tab = url.tab;
  (window as unknown as { orbitwright: App }).orbitwright = app;

  // -- header: plan source, store, files, undo --------------------------------------------
  const title = h("span", { class: "plan-title", id: "plan-title" });
  const busy = h("span", { class: "busy", id: "busy", role: "status", "aria-live": "polite" });
  const presetSel = h("select", { id: "preset", "aria-label": "preset plan" }, h("option", { value: "" }, "Load a preset…"));
  const undo = h("button", { type: "button", id: "undo", title: "Undo (Ctrl+Z)", onclick: () => app.undo() }, "↶ Undo");
  const redo = h("button", { type: "button", id: "redo", title: "Redo (Ctrl+Shift+Z)", onclick: () => app.redo() }, "↷ Redo");
  const save = h("button", { type: "button", id: "save", onclick: () => void saveToStore() }, "Save");
  const open = h("button", { type: "button", id: "open", onclick: () => void openFromStore() }, "Open…");
  const fileInput = h("input", { type: "file", accept: "application/json,.json", id: "import-file", class: "visually-hidden", "aria-label": "import plan JSON" });
  const importBtn = h("button", { type: "button", id: "import", onclick: () => fileInput.click() }, "Import JSON");
  const exportBtn = h("button", { type: "button", id: "export", onclick: () => exportJson() }, "Export JSON");
  const storeNote = h("span", { class: "note", id: "store-note" });
  el.header.append(
    h("h1", {}, "Orbitwright"), title, busy,
    h("span", { class: "row toolbar" }, tokenButton, presetSel, undo, redo, open, save, importBtn, exportBtn, fileInput, storeNote),
  );

  const refreshHeader = () => {
    title.textContent = `${app.plan.name}${app.dirty ? " •" : ""}`;
    title.title = app.source.kind === "stored" ? `stored plan ${app.source.id}, version ${app.source.version}` : app.source.kind;
    undo.disabled = !app.history.canUndo;
    redo.disabled = !app.history.canRedo;
    busy.textContent = app.busy ? "analysing…" : app.errors ? "plan has problems" : app.requestError ? `error: ${app.requestError}` : "";
    busy.className = `busy${app.errors || app.requestError ? " bad" : ""}`;
  };
  app.on(() => refreshHeader());

  // -- tabs --------------------------------------------------------------------------------
  const tabButtons = TAB_LABELS.map(([t, label]) => {
    const b = h("button", { type: "button", role: "tab", id: `tab-${t}`, "aria-controls": `panel-${t}`, onclick: () => app.setTab(t) }, label);
    b.addEventListener("keydown", (e) => {
      const i = TAB_LABELS.findIndex(([x]) => x === t);
      const d = e.key === "ArrowRight" ? 1 : e.key === "ArrowLeft" ? -1 : 0;
      if (!d) return;
      const next = TAB_LABELS[(i + d + TAB_LABELS.length) % TAB_LABELS.length][0];
      app.setTab(next);
      document.getElementById(`tab-${next}`)?.focus();
    });
    return b;
  });
  el.tabs.append(...tabButtons);
  const showTab = () => {
    for (const [t] of TAB_LABELS) {
      const on = app.tab === t;
      const b = document.getElementById(`tab-${t}`)!;
      b.setAttribute("aria-selected", String(on));
      b.tabIndex = on ? 0 : -1;
      el[t].classList.toggle("active", on);
    }
  };
  app.on((w) => { if (w === "tab") showTab(); });
  showTab();

  // -- views -------------------------------------------------------------------------------
  new Editor(el.editor, app);
  new TimelineStrip(el.timeline, app);
  const map = new MapView(el.map, app);
  new VerdictsView(el.verdicts, app);
  const viewer = new Viewer3D(el.view3d, app);
  new SimulationView(el.simulation, app, viewer);

  // -- keyboard ----------------------------------------------------------------------------
  document.addEventListener("keydown", (e) => {
    const target = e.target as HTMLElement;
    const typing = target.matches("input[type=text],textarea");
    if (!(e.ctrlKey || e.metaKey) || typing) return;
    if (e.key.toLowerCase() === "z" && !e.shiftKey) { e.preventDefault(); app.undo(); }
    else if ((e.key.toLowerCase() === "z" && e.shiftKey) || e.key.toLowerCase() === "y") { e.preventDefault(); app.redo(); }
  });

  // -- presets -----------------------------------------------------------------------------
  let presets: PresetInfo[] = [];
  try { presets = await api.presets(); } catch { presets = []; }
  for (const p of presets) presetSel.append(h("option", { value: p.name }, p.title));
  map.setPresets(presets);
  presetSel.addEventListener("change", () => {
    const name = presetSel.value;
    presetSel.value = "";
    if (name) {
      loadPreset(name).catch((e: unknown) => {
        storeNote.textContent = `cannot load ${name}: ${e instanceof Error ? e.message : String(e)}`;
      });
    }
  });
  async function loadPreset(name: string, selection?: { step: number | null; instant: number | null }) {
    if (app.dirty && app.history.canUndo && !window.confirm("Replace the plan you are editing? Unsaved edits are lost.")) return;
    const plan = await api.preset(name);
    app.load(plan, { kind: "preset", name, id: null, version: null, savedPlan: plan }, selection);
  }

  // -- plan store --------------------------------------------------------------------------
  let storeAvailable = false;
  try {
    const spec = await api.openapi();
    storeAvailable = Boolean(spec.paths["/api/v1/plans"]);
  } catch { storeAvailable = false; }
  if (!storeAvailable) {
    save.disabled = true;
    open.disabled = true;
    storeNote.textContent = "plan store not available";
  }

  /** Run an async action from a button; a failure is said in the header, not thrown. */
  const guard = (fn: () => Promise<void>) => () => {
    fn().catch((e: unknown) => { storeNote.textContent = e instanceof Error ? e.message : String(e); });
  };

  function dialog(titleText: string, ...body: (HTMLElement | string)[]): HTMLDialogElement {
    const d = el.dialog as HTMLDialogElement;
    clear(d);
    d.append(h("h2", {}, titleText), ...body,
      h("div", { class: "row" }, h("button", { type: "button", id: "dialog-close", onclick: () => d.close() }, "Close")));
    if (!d.open) d.showModal();
    return d;
  }

  async function saveToStore(): Promise<void> {
    const plan = app.plan;
    try {
      const r = app.source.kind === "stored" && app.source.id
        ? await api.updatePlan(app.source.id, plan, app.source.version ?? 0)
        : await api.createPlan(plan);
      app.markSaved(r.id, r.version);
      storeNote.textContent = `saved as version ${r.version}`;
    } catch (e) {
      if (e instanceof ApiError && e.status === 409) conflict(plan, e.body);
      else if (e instanceof ApiError && e.status === 422) storeNote.textContent = `not saved: ${e.message}`;
      else storeNote.textContent = `not saved: ${e instanceof Error ? e.message : String(e)}`;
    }
  }

  function conflict(mine: Plan, body: unknown): void {
    const id = app.source.id!;
    const theirs = conflictVersion(body);
    const d = dialog("This plan was changed elsewhere",
      h("p", {}, `Your edits are based on version ${app.source.version}; the store now holds version ${theirs ?? "newer"}. Choose what to keep:`),
      h("div", { class: "row" },
        h("button", { type: "button", id: "conflict-theirs", onclick: guard(async () => {
          const cur = await api.getPlan(id);
          app.load(cur.plan, { kind: "stored", name: null, id, version: cur.version, savedPlan: cur.plan });
          d.close();
        }) }, "Load their version (drop mine)"),
        h("button", { type: "button", id: "conflict-mine", onclick: guard(async () => {
          const cur = await api.getPlan(id);
          const r = await api.updatePlan(id, mine, cur.version);
          app.markSaved(r.id, r.version);
          storeNote.textContent = `saved over version ${cur.version} as version ${r.version}`;
          d.close();
        }) }, "Overwrite with mine"),
        h("button", { type: "button", id: "conflict-copy", onclick: guard(async () => {
          const r = await api.createPlan({ ...mine, name: `${mine.name} (my copy)` });
          app.markSaved(r.id, r.version);
          storeNote.textContent = `saved as a new plan ${r.id}`;
          d.close();
        }) }, "Save mine as a copy")));
    void d;
  }

  async function openFromStore(): Promise<void> {
    let list;
    try { list = storedPlanList(await api.listPlans()); } catch (e) {
      storeNote.textContent = `cannot list plans: ${e instanceof Error ? e.message : String(e)}`;
      return;
    }
    const d = dialog("Open a stored plan",
      list.length ? h("ul", { class: "plan-list" }, ...list.map((p) => h("li", {},
        h("button", { type: "button", onclick: guard(async () => { d.close(); await openStored(p.id); }) }, p.name),
        h("span", { class: "note" }, ` version ${p.version}${p.updated ? ` · ${p.updated}` : ""}`))))
        : h("p", {}, "No plans stored yet."));
  }

  async function openStored(id: string, selection?: { step: number | null; instant: number | null }): Promise<void> {
    const r = await api.getPlan(id);
    app.load(r.plan, { kind: "stored", name: null, id: r.id, version: r.version, savedPlan: r.plan }, selection);
  }

  // -- files -------------------------------------------------------------------------------
  function exportJson(): void {
    const blob = new Blob([JSON.stringify(app.plan, null, 2)], { type: "application/json" });
    const a = h("a", { href: URL.createObjectURL(blob), download: `${app.plan.name.replace(/[^\w.-]+/g, "_") || "plan"}.json` });
    document.body.append(a);
    a.click();
    a.remove();
  }
  fileInput.addEventListener("change", async () => {
    const f = fileInput.files?.[0];
    fileInput.value = "";
    if (!f) return;
    try {
      const plan = JSON.parse(await f.text()) as Plan;
      app.load(plan, { kind: "file", name: f.name, id: null, version: null, savedPlan: null });
    } catch (e) {
      storeNote.textContent = `cannot import ${f.name}: ${e instanceof Error ? e.message : String(e)}`;
    }
  });

  // -- start from the URL ------------------------------------------------------------------
  const selection = { step: url.step, instant: url.instant };
  try {
    if (url.plan && storeAvailable) await openStored(url.plan, selection);
    else if (url.preset) await loadPreset(url.preset, selection);
    else if (presets.length) await loadPreset(presets[0].name, selection);
    else app.load(emptyPlan(), { kind: "new", name: null, id: null, version: null, savedPlan: null }, selection);
  } catch (e) {
    storeNote.textContent = `could not open the plan of this link: ${e instanceof Error ? e.message : String(e)}`;
    app.load(emptyPlan(), { kind: "new", name: null, id: null, version: null, savedPlan: null });
  }
  refreshHeader();
}

void main();
