// Unit tests of the status line's progress text (www/status.js) and the verdict of the browser's
// budget on a run (www/budget.js budgetVerdict, with stand-ins for wasm costEstimate).
// Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { progressText, durationText, PART_LABELS } from "../../www/status.js";
import { budgetVerdict, overBudget } from "../../www/budget.js";
import { current } from "../../www/wasm.js";

test("progress text: the part's label, the wasm stage and whole percent", () => {
  assert.deepEqual(PART_LABELS, { track: "track", wheel: "wheel", simulation: "rolling simulation" });
  assert.equal(progressText({ part: "simulation", stage: "time stepping", fraction: 0.456 }), "rolling simulation: time stepping … 46 %");
  assert.equal(progressText({ part: "track", stage: "ESD1", fraction: 0 }), "track: ESD1 … 0 %");
  assert.equal(progressText({ part: null, stage: "validating", fraction: 1 }), "validating … 100 %", "no part before the first");
  assert.equal(progressText({ part: "wheel", stage: "modes", fraction: 0.5 }, "Fig. 7, smooth rail (1/3): "), "Fig. 7, smooth rail (1/3): wheel: modes … 50 %");
});

test("budget: within the budget, or no cost model, is no verdict", () => {
  assert.equal(budgetVerdict(null, {}), null, "a build without costEstimate");
  assert.equal(budgetVerdict(() => ({ ok: true, seconds: 3 }), {}), null);
  assert.equal(budgetVerdict(() => undefined, {}), null, "only ok: false holds a run");
  assert.equal(overBudget({}), null, "no wasm loaded in node: no cost model");
});

test("budget: above it, the core's message and the estimate", () => {
  const seen = [];
  const cost = { ok: false, message: "about 900 s and 3.1 GB; lower simulation.duration_s" };
  const v = budgetVerdict((p) => (seen.push(p), cost), { speed_m_s: 30 });
  assert.deepEqual(v, { text: "about 900 s and 3.1 GB; lower simulation.duration_s", cost });
  assert.deepEqual(seen, [{ speed_m_s: 30 }], "asked once, with the parameters");
  for (const message of [undefined, "", 42]) {
    assert.deepEqual(budgetVerdict(() => ({ ok: false, message }), {}), { text: "it is above what this browser tab may compute", cost: { ok: false, message } }, String(message));
  }
});

test("budget: an estimate that throws holds the run with its message", () => {
  assert.deepEqual(budgetVerdict(() => { throw new Error("costEstimate: params must be an object"); }, 5), { text: "its cost could not be estimated (costEstimate: params must be an object)" });
  assert.deepEqual(budgetVerdict(() => { throw "busy"; }, {}), { text: "its cost could not be estimated (busy)" });
});

test("overBudget asks the page's wasm instance, if it has costEstimate", () => {
  const saved = current.api;
  try {
    current.api = { validate() {} }; // an older build without a cost model
    assert.equal(overBudget({ speed_m_s: 30 }), null);
    const cost = { ok: false, message: "above 60 s" };
    current.api = { costEstimate: (p) => (p.speed_m_s > 50 ? cost : { ok: true }) };
    assert.equal(overBudget({ speed_m_s: 30 }), null);
    assert.deepEqual(overBudget({ speed_m_s: 80 }), { text: "above 60 s", cost });
  } finally {
    current.api = saved;
  }
});

test("a run's duration: milliseconds under a second (a rerun), else tenths of seconds", () => {
  assert.equal(durationText(48.4), "48 ms");
  assert.equal(durationText(999.4), "999 ms");
  assert.equal(durationText(1000), "1.0 s");
  assert.equal(durationText(2750), "2.8 s");
});
