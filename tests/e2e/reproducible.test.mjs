// A shared link reproduces exactly what its sender saw: the same parameters give the same result
// in a fresh tab as after any other run in the same tab (the caches are keyed by everything they
// depend on). 150 km/h once failed in a fresh tab and gave 104.2 dB(A) after a 300 km/h run.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { open, settled, runs } from "./helpers.mjs";

let b;
const SHORT = "simulation.duration_s=0.2";
const V150 = 150 / 3.6;
const result = (page) =>
  page.evaluate(() => {
    const s = window.rollnoise.state.current.simulation;
    return { lwa: [s.lwa_time_db, s.lwa_freq_db, s.lwa_local_db, s.lwa_smooth_db], steps: s.grid?.steps_per_bay, warnings: s.warnings };
  });

before(async () => {
  b = await open();
});
after(async () => b?.close());

test("a 150 km/h link gives the same L_WA in a fresh tab as after a 300 km/h run", async () => {
  const fresh = await b.context.newPage();
  await fresh.goto(`${b.server.url}?speed_m_s=${V150}&${SHORT}`);
  const s = await settled(fresh);
  assert.equal(s.status, "done", s.error);
  const a = await result(fresh);
  await fresh.close();
  for (const l of a.lwa) assert.ok(Number.isFinite(l) && l > 0 && l < 140, `L_WA ${a.lwa}`);

  const page = b.page;
  await page.goto(`${b.server.url}?${SHORT}`);
  assert.equal((await settled(page)).status, "done");
  const at300 = await result(page);
  assert.notDeepEqual(at300.lwa, a.lwa);
  await runs(page, async () => {
    await page.fill("#f-speed_m_s", "150");
    await page.click("#run");
  });
  const after300 = await result(page);
  assert.deepEqual(after300.lwa, a.lwa, "same parameters, same result to the last bit");
  assert.equal(after300.steps, a.steps);
});
