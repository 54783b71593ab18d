// Located API errors (422) → the editor's field paths.
//
// FastAPI reports a field as a location such as
//   ["body", "plan", "steps", 0, "actions", 1, "extend", "speed_m_s"];
// the editor names the same field "steps.0.actions.1.speed_m_s". The tag of a discriminated
// union ("extend", "box" …) that pydantic inserts after the item is dropped.
import type { ErrorDetail } from "./api";

const TAGS = new Set([
  "point", "rod", "box", "plate", "inertia",
  "add", "remove", "move", "extend", "rotate", "wait",
  "tensor", "diagonal",
]);
const PLAN_PREFIX = ["body", "plan"];

/** The editor path of a located error, or null when it is not about the plan. */
export function fieldPath(loc: (string | number)[]): string | null {
  if (loc.length < 2 || loc[0] !== PLAN_PREFIX[0] || loc[1] !== PLAN_PREFIX[1]) return null;
  const out: (string | number)[] = [];
  const rest = loc.slice(2);
  for (let i = 0; i < rest.length; i++) {
    const part = rest[i];
    const prev = out[out.length - 1];
    // a union tag follows an index (components.3.box…) or "component" (add actions)
    if (typeof part === "string" && TAGS.has(part) && (typeof prev === "number" || prev === "component")) {
      continue;
    }
    out.push(part);
  }
  return out.join(".");
}

export interface FieldErrors {
  /** path → messages; "" holds errors about the whole plan */
  byPath: Map<string, string[]>;
  /** errors not about the plan (e.g. samples_per_step) */
  other: string[];
}

export function fieldErrors(details: ErrorDetail[]): FieldErrors {
  const byPath = new Map<string, string[]>();
  const other: string[] = [];
  for (const d of details) {
    const p = fieldPath(d.loc);
    if (p === null) {
      other.push(d.msg);
      continue;
    }
    const list = byPath.get(p) ?? [];
    list.push(d.msg);
    byPath.set(p, list);
  }
  return { byPath, other };
}

/** The nearest path that the editor shows: an error on "steps.2.actions.0.path_m.1.2" is
 * shown on "steps.2.actions.0.path_m" when only that field exists. */
export function nearestShown(path: string, shown: (p: string) => boolean): string {
  const parts = path.split(".");
  while (parts.length) {
    const p = parts.join(".");
    if (shown(p)) return p;
    parts.pop();
  }
  return "";
}

/** Words for a path: "steps.2.actions.0.speed_m_s" → "step 2 › action 0 › speed_m_s". */
export function describePath(path: string): string {
  if (!path) return "plan";
  const parts = path.split(".");
  const words: string[] = [];
  for (let i = 0; i < parts.length; i++) {
    const p = parts[i];
    const next = parts[i + 1];
    const singular: Record<string, string> = { steps: "step", actions: "action", components: "component" };
    if (singular[p] && next !== undefined && /^\d+$/.test(next)) {
      words.push(`${singular[p]} ${next}`);
      i++;
    } else {
      words.push(p);
    }
  }
  return words.join(" › ");
}

/** A 422's messages in one line, each prefixed with the plan field it names in words
 * ("component 1 › joint › parent: unknown parent …"). */
export function describeErrors(details: ErrorDetail[]): string {
  return details.map((d) => {
    const p = fieldPath(d.loc);
    return p ? `${describePath(p)}: ${d.msg}` : d.msg;
  }).join("; ");
}
