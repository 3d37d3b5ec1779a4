// End-to-end tests of the page's what-if tools in headless Chromium: shared URLs, presets, invalid
// values, the keyboard, Cancel (offline, too), a failed run, and the parallel sweep. Short
// simulations (duration_s = 0.2 s) keep them quick; page.test.mjs has the full default run.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { open, settled, runs, ink, showTab, TARGET } from "./helpers.mjs";

let b;
let page;
const SHORT = "simulation.duration_s=0.2";
const PAD = "#f-support-pad_stiffness_n_m";
const current = (expr) => page.evaluate(`(() => { const s = window.rollnoise.state; return ${expr}; })()`);

before(async () => {
  b = await open();
  page = b.page;
});
after(async () => b?.close());

test("an invalid link shows its error and keeps the defaults", async () => {
  await page.goto(`${b.server.url}?support.pad_stiffness_n_m=-5&${SHORT}`);
  await page.waitForFunction(() => document.getElementById("notice").textContent.length > 0);
  const notice = await page.textContent("#notice");
  assert.match(notice, /support\.pad_stiffness_n_m = -5 N\/m is out of range/, notice);
  assert.equal(await page.inputValue(PAD), "1000", "defaults kept");
  assert.equal(await page.inputValue("#f-simulation-duration_s"), "1", "defaults kept in full");
  await page.goto(`${b.server.url}?rail.colour=3`);
  await page.waitForFunction(() => document.getElementById("notice").textContent.length > 0);
  assert.match(await page.textContent("#notice"), /rail\.colour: no such parameter/);
});

test("a shared URL restores the parameters (and the tab)", async () => {
  const q = `?support.pad_stiffness_n_m=300000000&roughness.spectrum=smooth&wheel.rigid=true&${SHORT}#wheel`;
  await page.goto(`${b.server.url}${q}`);
  const s = await settled(page);
  assert.equal(s.status, "done", s.error);
  assert.equal(await page.inputValue(PAD), "300");
  assert.equal(await page.inputValue("#f-roughness-spectrum"), "smooth");
  assert.equal(await page.isChecked("#f-wheel-rigid"), true);
  assert.equal(await page.inputValue("#f-simulation-duration_s"), "0.2");
  assert.equal(await page.getAttribute("#tab-wheel", "aria-selected"), "true");
  assert.equal(await current("s.current.params.support.pad_stiffness_n_m"), 3e8);
  assert.equal(await current("s.current.params.wheel.rigid"), true);
  assert.equal((await ink(page, "chart-wheel_receptance")).visible, true);
  assert.equal(await page.textContent("#notice"), "");
  // Edits go into the URL at once, so the address bar is always a link to the form's state.
  await page.fill(PAD, "400");
  await page.waitForFunction(() => location.search.includes("support.pad_stiffness_n_m=400000000"));
  const url = new URL(page.url());
  assert.equal(url.searchParams.get("roughness.spectrum"), "smooth");
  assert.equal(url.searchParams.get("simulation.duration_s"), "0.2");
});

test("presets fill the form and run", async () => {
  await page.goto(`${b.server.url}?${SHORT}`);
  await settled(page);
  const fpp = await page.textContent("#h-fpp");
  await runs(page, () => page.click("#preset-soft"));
  assert.equal(await page.inputValue(PAD), "100");
  assert.deepEqual(await current("s.current.timings.parts"), ["track", "simulation"], "a new track, the same wheel");
  assert.notEqual(await page.textContent("#h-fpp"), fpp, "softer pads move f_pp");
  assert.ok(page.url().includes("support.pad_stiffness_n_m=100000000"));

  await runs(page, () => page.click("#preset-tsi-10"));
  assert.equal(await page.inputValue("#f-roughness-offset_db"), "-10");
  assert.equal(await page.inputValue(PAD), "100", "roughness presets keep the track");
  assert.deepEqual(await current("s.current.timings.parts"), ["simulation"]);

  await runs(page, () => page.click("#preset-smooth"));
  assert.equal(await page.inputValue("#f-roughness-spectrum"), "smooth");

  await runs(page, () => page.click("#preset-table1"));
  assert.equal(await page.inputValue(PAD), "1000");
  assert.equal(await page.inputValue("#f-roughness-spectrum"), "smooth", "Table 1 keeps the roughness");
  assert.equal(await page.inputValue("#f-simulation-duration_s"), "0.2", "and the numerics");

  await runs(page, () => page.click("#reset"));
  assert.equal(await page.inputValue("#f-roughness-spectrum"), "iso3095");
  assert.equal(await page.inputValue("#f-simulation-duration_s"), "1");
  assert.equal(new URL(page.url()).search, "", "defaults: an empty query");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("an invalid value is marked in place; the previous results stay", async () => {
  await page.goto(`${b.server.url}?${SHORT}`);
  await settled(page);
  const before = await ink(page, "chart-receptance");
  await page.fill(PAD, "-1");
  await page.waitForFunction((sel) => document.querySelector(sel).getAttribute("aria-invalid") === "true", PAD);
  const msg = await page.textContent("#f-support-pad_stiffness_n_m-msg");
  // In the form's units (the structured error of src/schema.rs), not the command line's SI.
  assert.equal(msg, "Pad stiffness K_p = -1 MN/m is out of range: allowed 10 … 10000 MN/m");
  assert.equal(await page.getAttribute(PAD, "aria-describedby"), "f-support-pad_stiffness_n_m-msg");
  await page.press(PAD, "Enter");
  await page.waitForFunction(() => window.rollnoise.state.status === "invalid");
  assert.equal(await page.evaluate(() => document.activeElement.id), "f-support-pad_stiffness_n_m", "focus on the bad field");
  const after = await ink(page, "chart-receptance");
  assert.ok(after.visible && after.hash === before.hash, "the last results are still shown");
  await page.screenshot({ path: join(TARGET, "screenshot-invalid.png") });

  await page.fill(PAD, "");
  await page.waitForFunction(() => /enter a number \(in MN\/m\)/.test(document.getElementById("f-support-pad_stiffness_n_m-msg").textContent));
  await page.fill(PAD, "1000");
  await page.click("#group-simulation summary");
  await page.fill("#f-simulation-steps_per_bay", "12.5");
  await page.waitForFunction(() => /whole number/.test(document.getElementById("f-simulation-steps_per_bay-msg").textContent));
  assert.equal(await page.getAttribute(PAD, "aria-invalid"), null, "the fixed field is no longer marked");
  await page.fill("#f-simulation-irf_positions_per_bay", "32");
  await page.fill("#f-simulation-steps_per_bay", "100"); // 32 IRF positions per bay do not divide 100 steps
  await page.waitForFunction(() => /must be at least 4 and divide the 100 time steps per bay/.test(document.getElementById("f-simulation-irf_positions_per_bay-msg").textContent));
  // Both back to automatic (empty boxes): the parameters of the results shown.
  await page.fill("#f-simulation-steps_per_bay", "");
  await page.fill("#f-simulation-irf_positions_per_bay", "");
  await page.waitForFunction(() => !document.querySelector("[aria-invalid=true]"));
  assert.equal(await page.getAttribute("body", "data-stale"), "false", "back to the shown parameters");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("keyboard only: Enter runs, arrow keys switch tabs, Tab reaches the buttons", async () => {
  await page.focus("#f-roughness-offset_db");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("-4");
  await runs(page, () => page.keyboard.press("Enter"));
  assert.equal(await current("s.current.params.roughness.offset_db"), -4);
  await page.focus("#tab-track");
  await page.keyboard.press("ArrowRight");
  assert.equal(await page.evaluate(() => document.activeElement.id), "tab-moving");
  assert.equal(await page.getAttribute("#tab-moving", "aria-selected"), "true");
  await page.keyboard.press("ArrowLeft");
  // From the Run button, Tab goes on to the presets (Cancel is disabled when idle).
  await page.focus("#run");
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.id), "preset-table1");
  // Arrow keys in a number box step by the field's own step in its display unit (not by 1).
  for (const [id, up] of [["#f-rail-loss_factor", "0.025"], [PAD, "1050"], ["#f-wheel-preload_n", "90"]]) {
    const was = await page.inputValue(id);
    await page.focus(id);
    await page.keyboard.press("ArrowUp");
    assert.equal(await page.inputValue(id), up, id);
    await page.keyboard.press("ArrowDown");
    assert.equal(await page.inputValue(id), was, id);
  }
});

test("Cancel stops a run at once, keeps the results, and the next run works (offline too)", async () => {
  const shown = await page.textContent("#h-fpp");
  const lwa = await current("s.current.simulation.lwa_time_db");
  await b.context.setOffline(true); // nothing is fetched at run time
  await page.fill(PAD, "150"); // a new track: a run of several seconds
  await page.click("#run");
  await page.waitForFunction(() => /moving impulse response/.test(document.getElementById("stage").textContent));
  const t0 = Date.now();
  await page.click("#cancel");
  await page.waitForFunction(() => window.rollnoise.state.status === "cancelled");
  const ms = Date.now() - t0;
  assert.ok(ms < 1000, `cancelled in ${ms} ms`);
  assert.equal(await page.textContent("#h-fpp"), shown, "the previous results stay");
  assert.equal(await current("s.current.simulation.lwa_time_db"), lwa);
  assert.equal(await page.getAttribute("body", "data-stale"), "true");
  assert.equal(await page.isDisabled("#cancel"), true);

  const s = await runs(page, () => page.click("#run"));
  assert.match(s.stage, /Done/);
  assert.equal(await current("s.current.params.support.pad_stiffness_n_m"), 150e6);
  assert.notEqual(await page.textContent("#h-fpp"), shown);
  await b.context.setOffline(false);
  b.problems.length = 0; // offline: the page could not fetch a new spare Worker, as expected
});

test("a failed run says what happened and keeps the previous results", async () => {
  const lwa = await page.textContent("#h-lwa-time");
  const offset = await page.inputValue("#f-roughness-offset_db");
  await page.fill("#f-wheel-preload_n", "1"); // 1 kN (the least allowed) on a rail 30 dB rougher than TSI:
  await page.fill("#f-roughness-offset_db", "30"); // the wheel lifts off for the whole run
  await runs(page, () => page.click("#run"), "failed");
  const error = await page.textContent("#error");
  assert.match(error, /lost contact for the whole run/, error);
  assert.match(error, /previous results are kept/);
  assert.equal(await page.textContent("#h-lwa-time"), lwa);
  assert.equal((await ink(page, "chart-receptance")).visible, true);
  await page.fill("#f-wheel-preload_n", "85");
  await page.fill("#f-roughness-offset_db", offset);
  await page.waitForFunction(() => document.body.dataset.stale === "false");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("a crashed Worker (error or messageerror event) ends the run with a message; the page stays usable", async () => {
  const lwa = await page.textContent("#h-lwa-time");
  await page.fill(PAD, "160");
  for (const [event, text] of [
    ['new ErrorEvent("error", { message: "out of memory (simulated)" })', /compute worker failed: the compute worker stopped: out of memory \(simulated\)/],
    ['new MessageEvent("messageerror")', /compute worker failed: a message from the compute worker could not be read/],
  ]) {
    await page.click("#run");
    await page.waitForFunction(() => window.rollnoise.state.job === "run");
    await page.evaluate(`window.rollnoise.runner.active.worker.dispatchEvent(${event})`);
    await page.waitForFunction(() => window.rollnoise.state.status === "failed");
    assert.match(await page.textContent("#error"), text);
    assert.equal(await page.textContent("#h-lwa-time"), lwa, "the previous results stay");
    assert.equal(await page.isDisabled("#run"), false);
  }
  await runs(page, () => page.click("#run")); // a fresh Worker
  assert.equal(await current("s.current.params.support.pad_stiffness_n_m"), 160e6);
  assert.equal(await page.textContent("#error"), "");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("a sweep runs in parallel Workers and plots L_WA against the parameter", async () => {
  await showTab(page, "sweep");
  assert.equal((await ink(page, "chart-sweep")).visible, false, "no sweep yet");
  await page.selectOption("#sweep-key", "roughness.offset_db");
  await page.fill("#sweep-lo", "-10");
  await page.fill("#sweep-hi", "0");
  await page.fill("#sweep-n", "3");
  const t0 = Date.now();
  await page.click("#sweep-run");
  await page.waitForFunction(() => document.querySelector("[data-sweep]").dataset.sweep === "running");
  await page.waitForFunction(() => /Sweep done/.test(document.getElementById("sweep-status").textContent), null, { timeout: 90_000 });
  const ms = Date.now() - t0;
  await settled(page);
  const c = await ink(page, "chart-sweep");
  assert.ok(c.visible && c.count > 3000, `sweep chart: ${c.count} pixels`);
  const rows = await page.locator("#sweep-table tbody tr").allTextContents();
  assert.equal(rows.length, 3);
  const r = await page.evaluate(() => {
    const v = window.rollnoise.views.find((x) => x.id === "sweep");
    const chart = v.source().chart;
    return { x: chart.series[0].x, time: chart.series[0].y, label: chart.x_label, names: chart.series.map((s) => s.name), csv: v.csvText() };
  });
  const csv = r.csv.trim().split("\n");
  assert.equal(csv[0], 'series,"Offset to the TSI limit (dB)","L_WA (dB(A) re 1 pW)"');
  assert.equal(csv.length, 1 + 4 * 3, "four models of three runs");
  assert.match(csv[1], /^"\(c\) time domain",-10,\d/);
  assert.deepEqual(r.x, [-10, -5, 0]);
  assert.equal(r.label, "Offset to the TSI limit (dB)");
  assert.deepEqual(r.names, ["(c) time domain", "(a) frequency domain", "(b) local receptance", "(d) smooth rail"]);
  assert.ok(r.time[0] < r.time[1] && r.time[1] < r.time[2], `L_WA rises with roughness: ${r.time}`);
  await page.screenshot({ path: join(TARGET, "screenshot-sweep.png") });
  console.log(`e2e timings: sweep of 3 values (0.2 s each) in ${ms} ms`);

  // A sweep can be cancelled. (Of pad stiffnesses: the sweep's Workers kept their tracks, so a
  // sweep of roughness offsets again would be over before the click.)
  await page.selectOption("#sweep-key", "support.pad_stiffness_n_m");
  await page.fill("#sweep-lo", "200");
  await page.fill("#sweep-hi", "2000");
  await page.fill("#sweep-n", "4");
  await page.click("#sweep-run");
  await page.waitForFunction(() => document.querySelector("[data-sweep]").dataset.sweep === "running");
  await page.click("#sweep-cancel");
  await page.waitForFunction(() => /cancelled/.test(document.getElementById("sweep-status").textContent));
  assert.equal(await page.isDisabled("#sweep-run"), false);
  // Long main-thread tasks are load-sensitive: reported here, measured by scripts/bench-page.mjs.
  const long = await current("s.longTasks.filter((x) => x.during && x.duration > 100)");
  if (long.length) console.log(`e2e: main-thread tasks over 100 ms during runs of this file: ${JSON.stringify(long)}`);
  assert.deepEqual(b.problems, [], "no console errors");
  assert.deepEqual(b.foreign, [], "no request leaves the page's origin");
});

test("a live slider reruns while it is dragged, never queues stale runs, and ends on a clean run's result", async () => {
  await page.goto(`${b.server.url}?${SHORT}`);
  await settled(page);
  const slider = "#f-roughness-offset_db-slider";
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).labels[0].textContent, slider), "Offset to the TSI limit (dB), live: reruns as it moves");
  assert.equal(await page.inputValue(slider), "525", "the slider shows the default +3 dB");
  assert.equal(await page.$("#f-support-pad_stiffness_n_m-slider"), null, "a field that changes the track has no live slider");
  const runsBefore = await current("s.runs");
  // Drag: 26 moves, 60 ms apart, from +3 dB to +10 dB; count the headline's updates meanwhile.
  const moves = await page.evaluate(async (sel) => {
    const s = document.querySelector(sel);
    const headline = document.getElementById("h-lwa-time");
    let updates = 0;
    const watch = new MutationObserver(() => updates++);
    watch.observe(headline, { childList: true, characterData: true, subtree: true });
    let n = 0;
    for (let pos = 525; pos <= 583; pos += 2.3) {
      s.value = String(Math.round(pos));
      s.dispatchEvent(new Event("input", { bubbles: true }));
      n++;
      await new Promise((r) => setTimeout(r, 60));
    }
    s.value = "583";
    s.dispatchEvent(new Event("input", { bubbles: true }));
    s.dispatchEvent(new Event("change", { bubbles: true }));
    window.__updatesDuringDrag = updates;
    setTimeout(() => watch.disconnect(), 0);
    return n + 1;
  }, slider);
  await settled(page);
  const runsAfter = await current("s.runs");
  const during = await page.evaluate(() => window.__updatesDuringDrag);
  assert.ok(runsAfter - runsBefore >= 2, `runs while dragging: ${runsAfter - runsBefore}`);
  assert.ok(runsAfter - runsBefore < moves, `coalesced: ${runsAfter - runsBefore} runs for ${moves} moves`);
  assert.ok(during >= 1, "the headline updated during the drag");
  // +10 dB: the box, the URL, the last run's parameters; nothing stale.
  assert.equal(await page.inputValue("#f-roughness-offset_db"), "10");
  assert.equal(await current("s.current.params.roughness.offset_db"), 10);
  assert.equal(new URL(page.url()).searchParams.get("roughness.offset_db"), "10");
  assert.equal(await page.evaluate(() => document.body.dataset.stale), "false");
  const live = await current("s.current.simulation.lwa_time_db");
  const shown = await page.textContent("#h-lwa-time");
  // A clean page at the released value: the same result, to the bit.
  await page.goto(`${b.server.url}?${SHORT}&roughness.offset_db=10`);
  await settled(page);
  assert.equal(await current("s.current.simulation.lwa_time_db"), live);
  assert.equal(await page.textContent("#h-lwa-time"), shown);
  assert.equal(await page.inputValue(slider), "583");
  assert.deepEqual(b.problems, [], "no console errors");
});
