import { describe, expect, it } from "vitest";
import { History } from "../src/history";

describe("undo and redo", () => {
  it("walks back and forth through the edits", () => {
    const h = new History("a");
    h.push("b");
    h.push("c");
    expect(h.undo()).toBe("b");
    expect(h.undo()).toBe("a");
    expect(h.canUndo).toBe(false);
    expect(h.undo()).toBe("a");
    expect(h.redo()).toBe("b");
    expect(h.canRedo).toBe(true);
  });
  it("forgets the redo branch after a new edit", () => {
    const h = new History(1);
    h.push(2);
    h.undo();
    h.push(3);
    expect(h.canRedo).toBe(false);
    expect(h.undo()).toBe(1);
  });
  it("keeps at most its limit of past states", () => {
    const h = new History(0, 3);
    for (let i = 1; i <= 10; i++) h.push(i);
    let n = 0;
    while (h.canUndo) { h.undo(); n++; }
    expect(n).toBe(3);
    expect(h.value).toBe(7);
  });
  it("forgets everything on reset", () => {
    const h = new History("a");
    h.push("b");
    h.reset("z");
    expect(h.canUndo || h.canRedo).toBe(false);
    expect(h.value).toBe("z");
  });
});
