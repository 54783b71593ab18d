// The dashboard's state: the plan being edited (with undo), its latest analysis, the selected
// step and instant, and where the plan came from. Views subscribe to changes; only this module
// talks to the analysis endpoint, so every edit re-analyses exactly once (older requests are
// aborted).
import { ApiError, api } from "./api";
import { fieldErrors, type FieldErrors } from "./errors";
import { History } from "./history";
import { stepEndSample } from "./trajectory";
import type { Analysis, Plan } from "./types";
import { formatUrl, type Tab, type UrlState } from "./url";

export type Change = "plan" | "structure" | "analysis" | "selection" | "source" | "tab" | "busy";
type Listener = (what: Change) => void;

export interface Source {
  kind: "new" | "preset" | "stored" | "file";
  name: string | null; // preset name or file name
  id: string | null; // plan-store id
  version: number | null; // plan-store version this edit is based on
  savedPlan: Plan | null; // the plan as last saved/opened (for "unsaved changes")
}

export interface RoundTrip { seq: number; ms: number; edit_at: number }

export class App {
  readonly history: History<Plan>;
  analysis: Analysis | null = null;
  analysedPlan: Plan | null = null;
  errors: FieldErrors | null = null;
  requestError: string | null = null;
  busy = false;
  selectedStep: number | null = null;
  instant: number | null = null; // sample index of the analysis
  tab: Tab = "stability";
  source: Source = { kind: "new", name: null, id: null, version: null, savedPlan: null };
  readonly roundTrips: RoundTrip[] = [];

  private listeners: Listener[] = [];
  private inflight: AbortController | null = null;
  private seq = 0;
  private editAt = 0;

  constructor(initial: Plan) {
    this.history = new History(initial);
  }

  get plan(): Plan {
    return this.history.value;
  }

  on(fn: Listener): void {
    this.listeners.push(fn);
  }

  emit(what: Change): void {
    for (const fn of this.listeners) fn(what);
  }

  /** Replace the plan by an edit. `structural` edits (steps added, moved, removed, undo)
   * make the editor redraw; a field edit leaves its form as the planner typed it. */
  edit(next: Plan, structural = false): void {
    if (next === this.plan) return;
    this.history.push(next);
    this.afterChange(structural ? "structure" : "plan");
  }

  undo(): void {
    if (!this.history.canUndo) return;
    this.history.undo();
    this.afterChange("structure");
  }

  redo(): void {
    if (!this.history.canRedo) return;
    this.history.redo();
    this.afterChange("structure");
  }

  /** A plan from elsewhere (preset, store, file): a fresh history. */
  load(plan: Plan, source: Source, selection?: { step: number | null; instant: number | null }): void {
    this.history.reset(plan);
    this.source = source;
    this.selectedStep = selection?.step ?? null;
    this.instant = selection?.instant ?? null;
    this.analysis = null;
    this.emit("source");
    this.afterChange("structure");
  }

  get dirty(): boolean {
    return this.source.savedPlan !== this.plan;
  }

  private afterChange(what: Change): void {
    this.editAt = performance.now();
    this.emit(what);
    this.writeUrl();
    void this.analyse();
  }

  /** Analyse the current plan; stale answers are dropped. */
  async analyse(): Promise<void> {
    const plan = this.plan;
    const seq = ++this.seq;
    const editAt = this.editAt;
    this.inflight?.abort();
    const ctrl = new AbortController();
    this.inflight = ctrl;
    this.busy = true;
    this.emit("busy");
    try {
      const a = await api.analyze(plan, ctrl.signal);
      if (seq !== this.seq) return;
      this.analysis = a;
      this.analysedPlan = plan;
      this.errors = null;
      this.requestError = null;
      this.clampSelection();
    } catch (e) {
      if (seq !== this.seq || (e instanceof DOMException && e.name === "AbortError")) return;
      if (e instanceof ApiError && e.status === 422) {
        this.errors = fieldErrors(e.details);
        this.requestError = null;
      } else {
        this.requestError = e instanceof Error ? e.message : String(e);
      }
    } finally {
      if (seq === this.seq) {
        this.busy = false;
        this.inflight = null;
      }
    }
    if (seq !== this.seq) return;
    this.emit("analysis");
    this.emit("busy");
    // the edit-to-verdict round trip: from the edit to the verdicts drawn (views draw
    // synchronously on "analysis"); kept for the benchmark (bench/bench_frontend.py)
    const ms = performance.now() - editAt;
    this.roundTrips.push({ seq, ms, edit_at: editAt });
    if (this.roundTrips.length > 1000) this.roundTrips.shift();
    document.body.dataset.analysisSeq = String(seq);
  }

  private clampSelection(): void {
    const a = this.analysis;
    if (!a) return;
    if (this.selectedStep !== null && this.selectedStep >= a.steps.length) {
      this.selectedStep = a.steps.length ? a.steps.length - 1 : null;
    }
    const n = a.samples.t_s.length;
    if (this.instant !== null && this.instant >= n) this.instant = n - 1;
    if (this.instant === null) {
      // a link with a step but no instant shows the step's end; nothing selected: the end
      const end = this.selectedStep !== null ? stepEndSample(a, this.selectedStep) : -1;
      this.instant = end >= 0 ? end : n - 1;
    }
  }

  /** Select a step (its end instant unless `instant` is given); null clears it. */
  select(step: number | null, instant?: number): void {
    this.selectedStep = step;
    if (instant !== undefined) this.instant = instant;
    else if (step !== null && this.analysis) {
      const i = stepEndSample(this.analysis, step);
      this.instant = i >= 0 ? i : this.instant;
    }
    this.emit("selection");
    this.writeUrl();
  }

  /** Move the instant (sample index) and select its step. */
  setInstant(i: number): void {
    const a = this.analysis;
    if (!a) return;
    const n = a.samples.t_s.length;
    this.instant = Math.max(0, Math.min(n - 1, i));
    const k = a.samples.step_index[this.instant];
    this.selectedStep = k >= 0 ? k : null;
    this.emit("selection");
    this.writeUrl();
  }

  setTab(tab: Tab): void {
    this.tab = tab;
    this.emit("tab");
    this.writeUrl();
  }

  markSaved(id: string, version: number): void {
    this.source = { kind: "stored", name: null, id, version, savedPlan: this.plan };
    this.emit("source");
    this.writeUrl();
  }

  urlState(): UrlState {
    return {
      plan: this.source.kind === "stored" ? this.source.id : null,
      preset: this.source.kind === "preset" ? this.source.name : null,
      step: this.selectedStep,
      instant: this.instant,
      tab: this.tab,
    };
  }

  writeUrl(): void {
    const url = formatUrl(this.urlState());
    if (url !== window.location.search) {
      window.history.replaceState(null, "", `${window.location.pathname}${url}`);
    }
  }
}
