// End-to-end test of the page in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core; no browser is downloaded). Needs www/pkg from scripts/build-wasm.sh.
//
//   node --test tests/e2e/        (part of `npm test`)
//
// This file: the full default run (every chart drawn, the headline numbers, no long main-thread
// task while it runs, timings, screenshots), the hover read-out, CSV/PNG downloads, a what-if edit
// that reuses the track and the compare ΔL_WA, the Fig. 7 comparison, and export/import.
// whatif.test.mjs: presets, shared URLs, invalid values, Cancel, failures, the sweep, offline.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { open, settled, runs, ink, showTab, chartsOf, TARGET } from "./helpers.mjs";

let b; // {server, context, page, problems, foreign, close}
let page;
const TABS = ["track", "moving", "wheel", "force", "vibration", "sound"];

before(async () => {
  b = await open();
  page = b.page;
});
after(async () => b?.close());

test("the default run: every chart drawn, headline numbers shown, page responsive", async (t) => {
  const t0 = Date.now();
  await page.goto(b.server.url, { waitUntil: "load" });
  const s = await settled(page); // the page runs the Table-1 defaults once on load
  const loadToResult = Date.now() - t0;
  assert.equal(s.status, "done", `${s.stage} ${s.error}`);

  // Headline strip
  const h = await page.evaluate(() => Object.fromEntries(["fpp", "vl", "lwa-time", "lwa-freq", "lwa-diff", "delta", "runtime"].map((k) => [k, document.getElementById(`h-${k}`).textContent])));
  assert.match(h.fpp, /^1\d{3} Hz$/, `f_pp ${h.fpp}`);
  assert.equal(h.vl, "138.9 Hz", "v/L = 83.3 m/s / 0.6 m");
  assert.match(h["lwa-time"], /^\d{2,3}\.\d dB\(A\)$/);
  assert.match(h["lwa-freq"], /^\d{2,3}\.\d dB\(A\)$/);
  assert.match(h["lwa-diff"], /^[+−]\d+\.\d dB$/);
  assert.equal(h.delta, "–", "no previous run yet");
  assert.match(h.runtime, /^(\d+ ms|\d+\.\d s)$/);

  // Every chart of every tab: drawn, sized by devicePixelRatio, with a caption.
  const drawn = [];
  for (const tab of TABS) {
    await showTab(page, tab);
    for (const id of await chartsOf(page, tab)) {
      if (id === "fig7") continue; // drawn by its own button (below)
      const c = await ink(page, `chart-${id}`);
      assert.ok(c.visible, `${id} is shown`);
      assert.ok(c.count > 3000, `${id}: only ${c.count} non-white pixels`);
      assert.equal(c.width, c.cssWidth, `${id}: canvas bitmap = CSS width × devicePixelRatio (1 here)`);
      const caption = await page.textContent(`#chart-${id}-caption`);
      assert.ok(caption.length > 20, `${id} has a caption`);
      drawn.push(id);
    }
    if (tab === "track") await page.screenshot({ path: join(TARGET, "screenshot.png") });
    if (tab === "force") await page.screenshot({ path: join(TARGET, "screenshot-force.png") });
    if (tab === "sound") await page.screenshot({ path: join(TARGET, "screenshot-sound.png") });
  }
  assert.equal(drawn.length, 13, `13 wasm charts: ${drawn}`);
  const tables = await page.locator("#sound-tables table").count();
  assert.equal(tables, 5, "L_WA, differences, force bands, power bands and pass-by tables");
  const bands = await page.locator("#sound-tables table:nth-of-type(3) tbody tr").allTextContents();
  assert.deepEqual(bands.map((r) => r.split(" Hz")[0]), ["800", "1000", "1250", "1600"], "bands 800–1800 Hz");

  // Main-thread tasks during the run are reported (the figure is load-sensitive, so it is a
  // benchmark's, scripts/bench-page.mjs, not a pass/fail check).
  const st = await page.evaluate(() => {
    const s = window.rollnoise.state;
    return { timings: s.timings, longTasks: s.longTasks, drawLog: s.drawLog, parts: s.current.timings.parts };
  });
  const during = st.longTasks.filter((x) => x.during);
  assert.deepEqual(st.parts, ["track", "wheel", "simulation"]);

  const draws = st.drawLog.filter((d) => d.ms > 0);
  const drawMs = draws.reduce((a, d) => a + d.ms, 0);
  const maxDraw = draws.reduce((a, d) => (d.ms > a.ms ? d : a), { ms: 0 });
  const tm = st.timings;
  // The moving kernel was built in parts by the compute Worker and its helpers (one per further
  // core, at most 3: www/runner.js KERNEL_HELPERS); that the result is the same as one Worker's is
  // tests/wasm.rs's check.
  const cores = await page.evaluate(() => navigator.hardwareConcurrency || 1);
  assert.equal(tm.kernel_workers, cores >= 2 ? Math.min(4, cores) : 0, `kernel Workers on ${cores} cores`);
  const fmt = (v) => `${Number(v ?? NaN).toFixed(0)} ms`;
  const report = [
    `page load to result ${loadToResult} ms`,
    `main wasm load ${fmt(tm.main_wasm_load_ms)}`,
    `worker wasm load ${fmt(tm.worker_wasm_load_ms)}`,
    `moving kernel in parts on ${tm.kernel_workers} Workers ${fmt(tm.kernel_parts_ms)}`,
    `track report ${fmt(tm.track_ms)} (moving IRF ${(tm.track_stages_s.moving_irf * 1e3).toFixed(0)} ms, ESD1 ${(tm.track_stages_s.esd1 * 1e3).toFixed(0)} ms)`,
    `simulation ${fmt(tm.simulation_ms)} (time stepping ${(tm.simulation_stages_s.time_stepping * 1e3).toFixed(0)} ms)`,
    `run ${fmt(tm.run_ms)}`,
    `drawing ${draws.length} charts ${drawMs.toFixed(0)} ms (slowest ${maxDraw.chart} ${maxDraw.ms.toFixed(0)} ms)`,
    `longest main-thread task during the run ${during.length ? Math.max(...during.map((x) => x.duration)).toFixed(0) : "< 50"} ms`,
  ].join(", ");
  t.diagnostic(`timings: ${report}`);
  console.log(`e2e timings: ${report}`);
  writeFileSync(join(TARGET, "e2e-timings.json"), JSON.stringify({ load_to_result_ms: loadToResult, ...tm, draws: st.drawLog }, null, 2) + "\n");

  const a11y = await page.evaluate(() => ({
    unlabelled: [...document.querySelectorAll("input, select, textarea")].filter((i) => i.type !== "file" && i.labels.length === 0).map((i) => i.id),
    noUnit: [...document.querySelectorAll("#fields input[type=number]")].filter((i) => !/\(.+\)/.test(i.labels[0].textContent)).map((i) => i.id),
    csp: document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.content ?? "",
  }));
  assert.deepEqual(a11y.unlabelled, [], "every input has a label");
  assert.deepEqual(a11y.noUnit, [], "every number's label names its unit");
  assert.match(a11y.csp, /default-src 'self'/);
  assert.match(a11y.csp, /'wasm-unsafe-eval'/);
  assert.deepEqual(b.foreign, [], "no request leaves the page's origin");
  assert.deepEqual(b.problems, [], "no console errors");
});

test("hover and keyboard read-out of a chart", async () => {
  await showTab(page, "track");
  const box = await page.locator("#chart-receptance").boundingBox();
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.5);
  const text = await page.textContent("#chart-receptance-readout");
  assert.match(text, /^Frequency [\d.]+ Hz/, text);
  assert.match(text, /mid-span: -\d+(\.\d+)? dB re 1 m\/N at/, text);
  assert.match(text, /cursor -?\d/, text);
  assert.equal(await page.isVisible("#figure-receptance .crosshair"), true);
  // Keyboard: focus the chart and step with the arrow keys.
  await page.focus("#chart-receptance");
  await page.keyboard.press("Home");
  const left = await page.textContent("#chart-receptance-readout");
  await page.keyboard.press("Shift+ArrowRight");
  const right = await page.textContent("#chart-receptance-readout");
  assert.match(left, /^Frequency 2\d(\.\d+)? Hz/, left);
  assert.notEqual(left, right);
});

test("wide screens and HiDPI: charts side by side, bitmaps at device resolution, redrawn on resize", async () => {
  await showTab(page, "force");
  await page.setViewportSize({ width: 1920, height: 1080 });
  await settled(page);
  const tops = await page.evaluate(() => ["force_spectrum", "force_models"].map((id) => document.getElementById(`figure-${id}`).getBoundingClientRect().top));
  assert.equal(tops[0], tops[1], "two charts in a row at 1920 px");
  const wide = await ink(page, "chart-force_spectrum");
  assert.equal(wide.width, wide.cssWidth, "redrawn at the new size");
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Emulation.setDeviceMetricsOverride", { width: 1280, height: 720, deviceScaleFactor: 2, mobile: false });
  await page.waitForFunction(() => window.devicePixelRatio === 2);
  await settled(page);
  const hi = await ink(page, "chart-force_spectrum");
  assert.equal(hi.width, 2 * hi.cssWidth, "bitmap = 2 × CSS width at devicePixelRatio 2");
  assert.ok(hi.count > 4 * 3000);
  await cdp.send("Emulation.clearDeviceMetricsOverride");
  await cdp.detach();
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.waitForFunction(() => window.devicePixelRatio === 1);
  await settled(page);
  const back = await ink(page, "chart-force_spectrum");
  assert.equal(back.width, back.cssWidth);
});

test("CSV and PNG downloads", async () => {
  await showTab(page, "track");
  const [csv] = await Promise.all([page.waitForEvent("download"), page.click("#chart-receptance-csv")]);
  assert.equal(csv.suggestedFilename(), "rollnoise-receptance.csv");
  const path = join(TARGET, "e2e-receptance.csv");
  await csv.saveAs(path);
  const lines = readFileSync(path, "utf8").trim().split("\n");
  assert.equal(lines[0], 'series,"Frequency (Hz)","Receptance (dB re 1 m/N)"');
  assert.ok(lines.length > 800, `${lines.length} rows: two series of 400 points`);
  assert.match(lines[1], /^"mid-span",20,-\d/);

  const [png] = await Promise.all([page.waitForEvent("download"), page.click("#chart-receptance-png")]);
  assert.equal(png.suggestedFilename(), "rollnoise-receptance.png");
  const pngPath = join(TARGET, "e2e-receptance.png");
  await png.saveAs(pngPath);
  assert.deepEqual([...readFileSync(pngPath).subarray(0, 4)], [0x89, 0x50, 0x4e, 0x47], "a PNG file");
});

test("a what-if edit marks results stale, reuses the track, and shows ΔL_WA against the previous run", async () => {
  const before = await page.evaluate(() => window.rollnoise.state.current.simulation.lwa_time_db);
  const tablesBefore = await page.evaluate(() => {
    window.shownTable = document.querySelector("#sound-tables table");
    return document.getElementById("sound-tables").innerHTML;
  });
  await page.fill("#f-roughness-offset_db", "-7");
  await page.waitForFunction(() => document.body.dataset.stale === "true");
  assert.equal(await page.getAttribute("#field-f-roughness-offset_db", "class"), "field number changed");
  assert.equal(await page.isVisible("#stale-note"), true);
  await runs(page, () => page.press("#f-roughness-offset_db", "Enter"));
  const r = await page.evaluate(() => {
    const s = window.rollnoise.state;
    const v = window.rollnoise.views.find((x) => x.id === "force_spectrum");
    return {
      parts: s.current.timings.parts,
      tables: s.current.simulation.timings_s.track_tables,
      now: [s.current.simulation.lwa_time_db, s.current.simulation.lwa_freq_db],
      prev: [s.previous.simulation.lwa_time_db, s.previous.simulation.lwa_freq_db],
      hasReference: !!v.source().reference,
      stale: document.body.dataset.stale,
      delta: document.getElementById("h-delta").textContent,
    };
  });
  assert.deepEqual(r.parts, ["simulation"], "only the simulation ran: the track and the wheel were reused");
  assert.ok(r.tables < 0.05, `the worker reused its track tables (${r.tables} s)`);
  assert.equal(r.prev[0], before);
  assert.ok(r.now[0] < r.prev[0] - 3, `10 dB less roughness, lower L_WA: ${r.now[0]} vs ${r.prev[0]}`);
  const sign = (v) => `${v >= 0 ? "+" : "−"}${Math.abs(v).toFixed(1)}`;
  assert.equal(r.delta, `${sign(r.now[0] - r.prev[0])} / ${sign(r.now[1] - r.prev[1])} dB`);
  assert.equal(r.stale, "false");
  assert.equal(r.hasReference, true, "the previous run is drawn faintly");
  // The rerun's tables were refilled in place (the same elements), changed texts only, and they
  // read exactly as tables built anew from the same runs.
  const tables = await page.evaluate(() => {
    const box = document.getElementById("sound-tables");
    const refilled = box.innerHTML;
    const kept = box.querySelector("table") === window.shownTable;
    box.replaceChildren();
    window.rollnoise.showResults();
    return { refilled, kept, fresh: box.innerHTML };
  });
  assert.equal(tables.kept, true, "the tables are the ones shown before the rerun");
  assert.notEqual(tables.refilled, tablesBefore, "the rerun changed the tables");
  assert.equal(tables.refilled, tables.fresh, "refilled tables = tables built anew");

  // Hide the reference: the charts are drawn again without it.
  await showTab(page, "force");
  const withRef = await ink(page, "chart-force_spectrum");
  await page.uncheck("#show-reference");
  await settled(page);
  const without = await ink(page, "chart-force_spectrum");
  assert.notEqual(without.hash, withRef.hash, "the chart changed");
  assert.ok(without.count < withRef.count, "fewer curves");
  await page.check("#show-reference");
  await settled(page);
  assert.deepEqual(b.problems, [], "no console errors");
});

test("the Fig. 7 comparison: smooth, TSI − 10 dB and TSI + 3 dB overlaid", async () => {
  await page.click("#group-simulation summary"); // the numerics are folded away at first
  await page.fill("#f-simulation-duration_s", "0.3"); // keep it quick; the track stays cached
  await showTab(page, "force");
  await page.click("#fig7-run");
  await page.waitForFunction(() => window.rollnoise.state.job === "fig7");
  const s = await settled(page);
  assert.equal(s.status, "done", s.error);
  const c = await ink(page, "chart-fig7");
  assert.ok(c.visible && c.count > 3000, `fig7: ${c.count} pixels`);
  const names = await page.evaluate(() => window.rollnoise.state.fig7.chart.series.map((x) => x.name));
  assert.deepEqual(names, [
    "smooth rail, time domain (c)",
    "TSI − 10 dB, time domain (c)",
    "TSI − 10 dB, frequency domain (a)",
    "TSI + 3 dB, time domain (c)",
    "TSI + 3 dB, frequency domain (a)",
  ]);
  assert.match(await page.textContent("#chart-fig7-caption"), /L_WA \(time domain\): smooth rail [\d.]+ dB\(A\)/);
  const [csv] = await Promise.all([page.waitForEvent("download"), page.click("#chart-fig7-csv")]);
  assert.equal(csv.suggestedFilename(), "rollnoise-fig7.csv");
  const path = join(TARGET, "e2e-fig7.csv");
  await csv.saveAs(path);
  const rows = readFileSync(path, "utf8").trim().split("\n");
  assert.equal(rows[0], 'series,"Frequency (Hz)","Force level, 1/3 octave (dB re 1 N)"');
  assert.match(rows[1], /^"smooth rail, time domain \(c\)",\d/);
  assert.ok(rows.some((r) => r.startsWith('"TSI + 3 dB, frequency domain (a)",')), "every series in the CSV");
  // The hover read-out of the chart drawn from data (wasm drawLineChart's geometry).
  await page.locator("#chart-fig7").scrollIntoViewIfNeeded();
  const box = await page.locator("#chart-fig7").boundingBox();
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.5);
  const readout = await page.textContent("#chart-fig7-readout");
  assert.match(readout, /^Frequency [\d.]+ Hz · cursor -?[\d.]+ dB re 1 N · /, readout);
  assert.match(readout, /TSI \+ 3 dB, frequency domain \(a\): [\d.]+ dB re 1 N at [\d.]+/, readout);
  await page.screenshot({ path: join(TARGET, "screenshot-fig7.png") });
});

test("export the run as JSON and import it back", async () => {
  await runs(page, () => page.click("#run")); // the shorter duration of the previous test
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#export")]);
  const path = join(TARGET, "e2e-run.json");
  await dl.saveAs(path);
  const doc = JSON.parse(readFileSync(path, "utf8"));
  assert.equal(doc.format, "rollnoise-run");
  assert.equal(doc.params.simulation.duration_s, 0.3);
  assert.ok(doc.track.frequency_hz.length === 400 && doc.simulation.force_psd_n2_per_hz.length > 100);
  const lwa = doc.simulation.lwa_time_db;

  // Change the form, then import: parameters and results come back.
  await page.fill("#f-support-pad_stiffness_n_m", "300");
  await page.setInputFiles("#import-file", path);
  await page.waitForFunction(() => /Imported/.test(document.getElementById("stage").textContent));
  assert.equal(await page.inputValue("#f-support-pad_stiffness_n_m"), "1000");
  assert.equal(await page.inputValue("#f-simulation-duration_s"), "0.3");
  const r = await page.evaluate(() => ({
    lwa: window.rollnoise.state.current.simulation.lwa_time_db,
    stale: document.body.dataset.stale,
    headline: document.getElementById("h-lwa-time").textContent,
  }));
  assert.equal(r.lwa, lwa);
  assert.equal(r.stale, "false");
  assert.equal(r.headline, `${lwa.toFixed(1)} dB(A)`);

  // Not a run file: a message, nothing changes.
  const bad = join(TARGET, "e2e-not-a-run.json");
  writeFileSync(bad, JSON.stringify({ hello: 1 }));
  await page.setInputFiles("#import-file", bad);
  await page.waitForFunction(() => /not a rollnoise run/.test(document.getElementById("error").textContent));
  assert.deepEqual(b.problems, [], "no console errors");
});
