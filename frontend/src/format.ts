// Numbers for people: units always shown, precision that fits the magnitude.

export function num(x: number | null | undefined, digits = 4): string {
  if (x === null || x === undefined || Number.isNaN(x)) return "—";
  if (!Number.isFinite(x)) return x > 0 ? "∞" : "−∞";
  if (x === 0) return "0";
  const a = Math.abs(x);
  const s = a >= 1e6 || a < 1e-3 ? x.toExponential(digits - 1) : Number(x.toPrecision(digits)).toString();
  return s.replace("-", "−");
}

/** A duration in the unit that reads best: s, min or h. */
export function duration(s: number): string {
  if (!Number.isFinite(s)) return "—";
  if (Math.abs(s) < 120) return `${num(s, 3)} s`;
  if (Math.abs(s) < 7200) return `${num(s / 60, 3)} min`;
  return `${num(s / 3600, 4)} h`;
}

/** Absolute plan time with orbits: "1.52 h (0.87 orbits)". */
export function planTime(t_s: number, period_s: number): string {
  return `${duration(t_s)} (${num(t_s / period_s, 3)} orbits)`;
}

export function percent(x: number): string {
  return `${num(100 * x, 3)} %`;
}
