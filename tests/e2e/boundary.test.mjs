// End-to-end tests of the page against hostile input ("every accepted input finishes in bounded time
// and memory, or is refused with a message a person understands"): hostile run files refused at
// import (and the page still works), warnings shown next to the headline and kept in exports,
// the optional ("auto") grid fields in the form, the URL and exports, a trapped compute Worker or
// main-thread wasm instance replaced with a clear message, and runs above the browser's budget held.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { open, settled, runs, ink, showTab, TARGET } from "./helpers.mjs";

let b;
let page;
const SHORT = "simulation.duration_s=0.2";
const current = (expr) => page.evaluate(`(() => { const s = window.rollnoise.state; return ${expr}; })()`);
const text = (id) => page.textContent(`#${id}`);

before(async () => {
  b = await open();
  page = b.page;
});
after(async () => b?.close());

/** Export the current run and return the parsed file. */
async function exportRun(name) {
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#export")]);
  const path = join(TARGET, name);
  await dl.saveAs(path);
  return JSON.parse(readFileSync(path, "utf8"));
}

function writeRun(name, doc) {
  const path = join(TARGET, name);
  writeFileSync(path, JSON.stringify(doc));
  return path;
}

async function importFile(path) {
  await page.evaluate(() => {
    document.getElementById("stage").textContent = "";
    document.getElementById("error").textContent = "";
  });
  await page.setInputFiles("#import-file", path);
  await page.waitForFunction(() => /Import/.test(document.getElementById("stage").textContent + document.getElementById("error").textContent));
}

test("hostile run files are refused at import with a clear message; the page keeps working", async () => {
  await page.goto(`${b.server.url}?${SHORT}`);
  const s = await settled(page);
  assert.equal(s.status, "done", `${s.stage} ${s.error}`);
  const doc = await exportRun("e2e-boundary-run.json");
  const lwa = await text("h-lwa-time");
  const before = await ink(page, "chart-receptance");

  const cases = [
    ["e2e-hostile-empty-frequency.json", (d) => (d.simulation.frequency_hz = []), /simulation report: frequency_hz is empty/],
    ["e2e-hostile-short-irf.json", (d) => (d.track.moving_irf.midspan_m_per_n_s = d.track.moving_irf.midspan_m_per_n_s.slice(0, 7)),
      /track report: moving_irf\.midspan_m_per_n_s has 7 values but its axis moving_irf\.time_s has \d+/],
    ["e2e-hostile-null-number.json", (d) => (d.simulation.mean_force_n = null), /simulation report: mean_force_n: invalid type: null/],
    ["e2e-hostile-warnings.json", (d) => (d.simulation.warnings = "none"), /simulation report: warnings/],
  ];
  for (const [name, spoil, message] of cases) {
    const bad = structuredClone(doc);
    spoil(bad);
    bad.params.roughness.offset_db = -3; // to see that the parameters (only) were imported
    await importFile(writeRun(name, bad));
    const error = await text("error");
    assert.match(error, /^Import: the results in e2e-hostile-.*\.json cannot be shown \(the file is damaged, or from another version\) and were not loaded: /, error);
    assert.match(error, message, error);
    assert.match(error, /Its parameters are in the form: press Run/);
    assert.equal(await page.inputValue("#f-roughness-offset_db"), "-3", "the parameters were imported");
    assert.equal(await text("h-lwa-time"), lwa, "the results on screen are the last good ones");
    assert.equal(await current("s.current.simulation.frequency_hz.length > 0"), true);
    assert.equal(await page.getAttribute("body", "data-stale"), "true");
    // Every chart still draws (the damaged report is not the faint reference).
    for (const tab of ["track", "moving", "force"]) await showTab(page, tab);
    assert.doesNotMatch(await text("error"), /Drawing/);
    await page.fill("#f-roughness-offset_db", "0");
  }
  await showTab(page, "track");
  const after = await ink(page, "chart-receptance");
  assert.ok(after.visible && after.count > 3000);
  assert.equal(after.hash, before.hash, "the receptance chart is the last good run's");

  // The page still works: a run succeeds, and the good export still imports.
  await page.fill("#f-roughness-offset_db", "-2");
  await runs(page, () => page.click("#run"));
  assert.equal(await current("s.current.params.roughness.offset_db"), -2);
  assert.equal(await text("error"), "");
  await importFile(join(TARGET, "e2e-boundary-run.json"));
  assert.match(await text("stage"), /parameters and results restored/);
  assert.deepEqual(b.problems, [], "no console errors (no panic in the wasm)");
});

test("warnings are shown next to the headline, kept in exports, and absent from older exports", async () => {
  // A rough rail at the default load: the wheel loses contact (the core's warnings).
  await page.goto(`${b.server.url}?roughness.offset_db=15&${SHORT}`);
  const s = await settled(page);
  assert.equal(s.status, "done", `${s.stage} ${s.error}`);
  const box = page.locator("#warnings");
  assert.equal(await box.getAttribute("role"), "status");
  assert.match(await page.textContent("#warnings-title"), /^\d+ warnings? about these results$/);
  const items = await page.locator("#warnings-list li").evaluateAll((lis) => lis.map((li) => ({ code: li.dataset.code, text: li.textContent })));
  const codes = items.map((w) => w.code);
  assert.ok(codes.includes("contact_loss"), JSON.stringify(items));
  assert.match(items.find((w) => w.code === "contact_loss").text, /lost contact/);
  assert.equal(await box.isVisible(), true);
  const headline = await page.locator("#headline").boundingBox();
  const warnings = await box.boundingBox();
  assert.ok(warnings.y >= headline.y + headline.height - 1 && warnings.y - (headline.y + headline.height) < 40, "right under the headline");
  await page.screenshot({ path: join(TARGET, "screenshot-warnings.png") });

  const doc = await exportRun("e2e-warnings-run.json");
  assert.deepEqual(doc.simulation.warnings.map((w) => w.code), codes, "kept in the export");

  // A calm run clears them.
  await page.fill("#f-roughness-offset_db", "0");
  await runs(page, () => page.click("#run"));
  assert.equal(await current("s.current.simulation.warnings.length"), 0);
  assert.equal(await page.textContent("#warnings"), "");

  // Importing the export brings them back; an older export without the field shows none.
  await importFile(join(TARGET, "e2e-warnings-run.json"));
  assert.match(await text("stage"), /parameters and results restored/);
  assert.equal(await page.locator("#warnings-list li").count(), items.length);
  const old = structuredClone(doc);
  delete old.simulation.warnings;
  delete old.track.warnings;
  await importFile(writeRun("e2e-old-run.json", old));
  assert.match(await text("stage"), /parameters and results restored/, await text("error"));
  assert.equal(await page.textContent("#warnings"), "");
  // A made-up warning in a file is shown as such.
  const made = structuredClone(old);
  made.simulation.warnings = [{ code: "peak_force", message: "the contact force peaks at 999 kN (made up)" }];
  await importFile(writeRun("e2e-made-up-warning.json", made));
  assert.equal(await page.textContent("#warnings-title"), "1 warning about these results");
  assert.equal(await page.textContent("#warnings-list li"), "the contact force peaks at 999 kN (made up)");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("optional grid fields: empty means automatic, a value overrides, in the form, the link and exports", async () => {
  const d = await page.evaluate(() => window.rollnoise.state.defaults.simulation);
  for (const k of ["steps_per_bay", "irf_positions_per_bay", "irf_length_s", "irf_frequency_step_hz"]) {
    assert.equal(d[k], null, `the core defaults simulation.${k} to null (automatic)`);
  }
  await page.goto(`${b.server.url}?simulation.steps_per_bay=256&${SHORT}`);
  const s = await settled(page);
  assert.equal(s.status, "done", `${s.stage} ${s.error}`);
  await page.click("#group-simulation summary");
  assert.equal(await page.inputValue("#f-simulation-steps_per_bay"), "256");
  assert.equal(await page.inputValue("#f-simulation-irf_length_s"), "", "automatic: an empty box");
  assert.match(await page.getAttribute("#f-simulation-irf_length_s", "placeholder"), /^auto \(last run: [\d.]+\)$/);
  assert.equal(await current("s.current.params.simulation.steps_per_bay"), 256);
  assert.equal(await current("s.current.params.simulation.irf_length_s"), null);
  assert.equal(await current("s.current.simulation.grid.steps_per_bay"), 256, "the override was used");

  // Clearing the box makes it automatic again: the link drops the key.
  await page.fill("#f-simulation-steps_per_bay", "");
  await page.waitForFunction(() => !location.search.includes("steps_per_bay"));
  assert.equal(await page.getAttribute("#f-simulation-steps_per_bay", "aria-invalid"), null);
  await runs(page, () => page.click("#run"));
  assert.equal(await current("s.current.params.simulation.steps_per_bay"), null);
  const auto = await current("s.current.simulation.grid.steps_per_bay");
  assert.ok(Number.isInteger(auto) && auto > 0);
  assert.equal(await page.getAttribute("#f-simulation-steps_per_bay", "placeholder"), `auto (last run: ${auto})`);

  // An override of the IRF length in ms; the link holds it in SI, and "auto" in a link is automatic.
  await page.fill("#f-simulation-irf_length_s", "80");
  await page.waitForFunction(() => location.search.includes("simulation.irf_length_s=0.08"));
  const doc = await exportRun("e2e-auto-run.json");
  assert.equal(doc.params.simulation.steps_per_bay, null, "null in the export");
  await page.goto(`${b.server.url}?simulation.steps_per_bay=auto&simulation.irf_length_s=0.08&${SHORT}`);
  await settled(page);
  await page.click("#group-simulation summary");
  assert.equal(await current("s.current.params.simulation.steps_per_bay"), null);
  assert.equal(await current("s.current.params.simulation.irf_length_s"), 0.08);
  assert.equal(await page.inputValue("#f-simulation-irf_length_s"), "80");
  // An import restores nulls and overrides alike.
  await page.fill("#f-simulation-irf_length_s", "");
  await importFile(join(TARGET, "e2e-auto-run.json"));
  assert.equal(await page.inputValue("#f-simulation-steps_per_bay"), "");
  assert.equal(await current("s.current.params.simulation.steps_per_bay"), null);
  assert.deepEqual(b.problems, [], "no console errors");
});

test("a kernel helper that stopped does not hold a run up: its share is built by the compute Worker, to the same result", async (t) => {
  await page.goto(`${b.server.url}?${SHORT}`);
  await settled(page);
  if ((await page.evaluate(() => window.rollnoise.runner.helpers.length)) === 0) {
    t.skip("one core: no kernel helpers");
    return;
  }
  // The helper stops without a word (as a crashed or killed Worker would), then a track change.
  await page.evaluate(() => window.rollnoise.runner.helpers.forEach((h) => h.worker.terminate()));
  await runs(page, async () => {
    await page.fill("#f-support-pad_stiffness_n_m", "700");
    await page.click("#run");
  });
  assert.equal(await current("s.current.timings.kernel_workers"), 1 + (await page.evaluate(() => window.rollnoise.runner.helpers.length)));
  assert.equal(await current("s.current.timings.track_on_helper ?? false"), false, "no helper left to compute the track report");
  const lwa = await current("s.current.simulation.lwa_time_db");
  // The track report without its timings, as JSON: every number to the last bit.
  const trackJson = "JSON.stringify({ ...s.current.track, timings_s: null })";
  const track = await current(trackJson);
  // A clean page with live helpers: the same result, to the bit, and the track report, which a
  // helper computed while the compute Worker ran the simulation, too.
  await page.goto(`${b.server.url}?${SHORT}&support.pad_stiffness_n_m=700000000`);
  await settled(page);
  assert.equal(await current("s.current.simulation.lwa_time_db"), lwa);
  assert.equal(await current("s.current.timings.track_on_helper ?? false"), true, "a helper computed the track report");
  assert.ok((await current(trackJson)) === track, "the helper's track report is the compute Worker's, to the bit");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("a trapped compute Worker is replaced by a fresh one, with a message a person understands", async () => {
  await page.goto(`${b.server.url}?${SHORT}`);
  await settled(page);
  for (const [message, want] of [
    ["unreachable", /The compute worker failed: the computation stopped its WebAssembly instance: it ran out of memory or hit an internal error \(unreachable\)\. A fresh compute worker has taken its place/],
    ["busy: another computation is running in this instance", /was left unusable by an earlier failure/],
  ]) {
    const lwa = await text("h-lwa-time");
    await page.fill("#f-support-pad_stiffness_n_m", String(700 + Math.round(200 * Math.random()))); // a new track: seconds
    const replaced = await page.evaluate(() => window.rollnoise.runner.replacements);
    await page.click("#run");
    // What worker.js posts when the wasm trapped (a RuntimeError, or a cache a trap left borrowed),
    // as soon as the run is in the Worker.
    await page.evaluate((message) => new Promise((resolve) => {
      const tick = () => {
        const w = window.rollnoise.runner.active;
        if (!w?.job) return setTimeout(tick, 5);
        w.worker.dispatchEvent(new MessageEvent("message", { data: { type: "error", id: w.job.id, part: "simulation", message, fatal: true } }));
        resolve();
      };
      tick();
    }), message);
    await page.waitForFunction(() => window.rollnoise.state.status === "failed");
    const error = await text("error");
    assert.match(error, want, error);
    assert.doesNotMatch(error, /trapped/);
    assert.equal(await page.evaluate(() => window.rollnoise.runner.replacements), replaced + 1);
    assert.equal(await page.evaluate(() => window.rollnoise.runner.active?.dead), false, "a live Worker is in place");
    assert.equal(await text("h-lwa-time"), lwa, "the previous results stay");
    await runs(page, () => page.click("#run"));
    assert.equal(await text("error"), "");
  }
  assert.deepEqual(b.problems, [], "no console errors");
});

test("a trap of the page's own wasm instance: a clear message, a fresh instance, the charts drawn again", async () => {
  await showTab(page, "track");
  const before = await ink(page, "chart-receptance");
  assert.equal(await page.evaluate(() => window.rollnoise.wasm.generation), 1);
  // Stand in for a drawing that traps (a Rust panic or out of memory while the page draws a report's
  // chart, with or without a reference run).
  await page.evaluate(() => {
    const api = window.rollnoise.wasm.api;
    api.drawReportChart = api.drawReportChartWithReference = () => {
      throw new WebAssembly.RuntimeError("unreachable");
    };
  });
  await page.setViewportSize({ width: 1200, height: 720 }); // every visible chart is drawn again
  await page.waitForFunction(() => /Drawing/.test(document.getElementById("error").textContent));
  const error = await text("error");
  assert.match(error, /^Drawing .* failed: the page's WebAssembly module stopped \(it ran out of memory or hit an internal error: unreachable\); it has been restarted and the charts are drawn again\.$/, error);
  await page.waitForFunction(() => window.rollnoise.wasm.generation === 2);
  await settled(page);
  const after = await ink(page, "chart-receptance");
  assert.ok(after.visible && after.count > 3000, "drawn by the new instance");
  assert.ok(after.width < before.width, "at the new size");
  await page.setViewportSize({ width: 1280, height: 720 });
  await settled(page);
  // The new instance validates and draws; a run works.
  await page.fill("#f-roughness-offset_db", "-6");
  await runs(page, () => page.click("#run"));
  assert.equal(await current("s.current.params.roughness.offset_db"), -6);
  assert.deepEqual(b.problems, [], "no console errors");
});

// The core's cost model (wasm costEstimate(params) → {ok, message, memory_bytes, seconds_estimate}):
// in the browser 30 s and 400 MB; a 0.4 s IRF is about 130 s of computing.
const EXPENSIVE = "simulation.irf_length_s=0.4";

test("a run above the browser's budget is never started: not from a link, Run, a preset, Fig. 7 or a sweep", async () => {
  await page.goto(`${b.server.url}?${EXPENSIVE}&${SHORT}`);
  const s = await settled(page);
  assert.equal(s.status, "held", `${s.stage} ${s.error}`);
  assert.equal(s.runs, 0, "nothing ran");
  assert.equal(await current("s.current"), null);
  const held = await text("budget");
  assert.match(held, /^This run was not started: this run would need about [\d.]+ s of computing \(budget 30 s\); lower simulation\.irf_length_s, /, held);
  assert.match(held, /simulation\.duration_s/);
  assert.equal(await page.getAttribute("#budget", "role"), "alert");
  assert.match(await text("stage"), /Not run: above this browser's budget/);
  assert.equal(await page.inputValue("#f-simulation-irf_length_s"), "400", "the link's parameters are in the form");
  const est = await page.evaluate(() => window.rollnoise.wasm.api.costEstimate(window.rollnoise.state.defaults));
  assert.equal(est.ok, true, "the defaults fit");
  assert.ok(est.seconds_estimate > 0 && est.memory_bytes > 0 && est.budget.max_memory_bytes === 4e8, JSON.stringify(est));

  // Run (by keyboard too) does not start it either; the message stays until the parameters fit.
  await page.focus("#run");
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => window.rollnoise.state.status === "held");
  assert.equal(await current("s.job"), null);
  await page.click("#budget-dismiss");
  assert.equal(await text("budget"), "");
  assert.equal(await page.evaluate(() => document.activeElement.id), "run");
  await page.click("#preset-tsi-10");
  await page.waitForFunction(() => window.rollnoise.state.status === "held" && document.getElementById("budget").textContent.length > 0);
  await showTab(page, "force");
  await page.click("#fig7-run");
  await page.waitForFunction(() => /^The Fig\. 7 comparison \(three runs like this one\) was not started: /.test(document.getElementById("budget").textContent));
  assert.equal(await current("s.job"), null);

  // The sweep: a value above the budget holds the whole sweep.
  await page.click("#group-simulation summary");
  await page.fill("#f-simulation-irf_length_s", "");
  await page.waitForFunction(() => document.getElementById("budget").textContent === "", null, { timeout: 5000 });
  await showTab(page, "sweep");
  await page.selectOption("#sweep-key", "simulation.irf_length_s");
  await page.fill("#sweep-lo", "50");
  await page.fill("#sweep-hi", "400");
  await page.fill("#sweep-n", "2");
  await page.click("#sweep-run");
  await page.waitForFunction(() => /^Not started: at IRF length = 400 ms this run would need about/.test(document.getElementById("sweep-error").textContent));
  assert.equal(await page.evaluate(() => document.querySelector("[data-sweep]").dataset.sweep), "idle");

  // Within the budget it runs; the core refuses what the page would not start, with the same message.
  await runs(page, () => page.click("#run"));
  assert.equal(await current("s.current.params.simulation.irf_length_s"), null);
  const refused = await page.evaluate(() => {
    const p = structuredClone(window.rollnoise.state.current.params);
    p.simulation.irf_length_s = 0.4;
    return window.rollnoise.runner.active.run(p, ["simulation"]).then(() => "ran", (e) => e.message);
  });
  assert.match(refused, /^this run would need about [\d.]+ s of computing \(budget 30 s\)/);
  assert.deepEqual(b.problems, [], "no console errors");
});
