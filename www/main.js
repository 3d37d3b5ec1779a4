// The page's entry point: loads the wasm, builds the form and the tabs, and wires the controls to
// the modules that do the work. The page's jobs are in
//   state.js   the page state, its transitions, the job log and long tasks;
//   status.js  the status line, progress bar and error message;
//   budget.js  the browser's budget (runs above the core's cost model are not started);
//   run.js     runs in the compute Worker, the Fig. 7 comparison, showing results;
//   tabs.js    the result tabs and the chart views placed in them;
//   url.js     the parameters (and tab) in the URL;
//   io.js      export/import of runs;
// and form.js, results.js, charts.js, sweep.js, … as before. window.rollnoise exposes the state to
// tests and the curious.

import * as W from "./wasm.js";
import * as F from "./form.js";
import { $, el } from "./dom.js";
import { Scheduler } from "./charts.js";
import { Runner } from "./runner.js";
import { renderTables } from "./results.js";
import { messageOf } from "./protocol.js";
import { state, page, jobLog, watchLongTasks, pinBaseline } from "./state.js";
import { setStatus, setError } from "./status.js";
import { overBudget, clearBudget } from "./budget.js";
import { readForm, checkForm, markChanged, updateStale, run, runLive, cancel, showResults, onListening } from "./run.js";
import { buildTabs, selectTab } from "./tabs.js";
import { writeUrl, readUrl } from "./url.js";
import { exportRun, importRun } from "./io.js";
import { buildComponentMenus, chosen, withPreset, showProvenance } from "./components.js";
import { buildRoughnessFile, showSummary } from "./roughfile.js";
import * as listen from "./listen.js";

window.rollnoise = { state, wasm: W.current, listen, showResults, get views() { return page.views; }, get scheduler() { return page.scheduler; }, get runner() { return page.runner; }, jobLog, get animation() { return page.animation; } };

// ---- Edits, presets, reset ----------------------------------------------------------------------
/** After any edit: validate in place, mark changed fields and stale results, update the URL. */
let editTimer = 0;
function onEdit() {
  F.syncSpectrumVisibility();
  clearTimeout(editTimer);
  editTimer = setTimeout(() => {
    const checked = checkForm();
    const { params } = readForm();
    markChanged(params);
    showProvenance(params);
    showSummary(params);
    updateStale(checked.params ?? null);
    if (checked.params) writeUrl(checked.params);
    // A run held for the budget: the message goes once the parameters fit.
    if ($("budget").childElementCount && checked.params && !overBudget(checked.params)) clearBudget();
  }, 120);
}

function applyParams(params, runNow) {
  F.fillForm(params);
  F.markFields([]);
  markChanged(params);
  updateStale(params);
  writeUrl(params);
  if (runNow) run();
}

/** A track-component preset chosen in its menu (null: "as typed"): its values into the form, not run. */
function applyComponent(category, preset) {
  const read = readForm();
  const base = read.errors.length ? structuredClone(state.defaults) : read.params;
  chosen[category] = preset?.name ?? null;
  if (!preset) return showProvenance(base);
  applyParams(withPreset(base, preset), false);
  setStatus("ready", `${preset.title}: its values are in the form (marked with its name). Press Run.`, 0);
}

/** A measured roughness file was imported (roughfile.js): its spectrum into the form, not run. */
function applyImport(params, message) {
  applyParams(params, false);
  showSummary(params);
  if (message) setStatus("ready", message, 0);
}

function applyPreset(preset) {
  const read = readForm();
  const base = read.errors.length ? structuredClone(state.defaults) : read.params;
  preset.apply(base, state.defaults);
  applyParams(base, true);
}

// ---- Projector mode ------------------------------------------------------------------------------
/** Larger text everywhere, charts included (they follow the page's font size), kept for next time. */
function setProjector(on) {
  document.documentElement.classList.toggle("projector", on);
  $("projector").setAttribute("aria-pressed", String(on));
  try {
    localStorage.setItem("rollnoise.projector", on ? "1" : "0");
  } catch {
    // storage refused (a private window): the mode lasts as long as the page
  }
  page.scheduler?.schedule();
  page.animation?.redraw();
}

function storedProjector() {
  try {
    return localStorage.getItem("rollnoise.projector") === "1";
  } catch {
    return false;
  }
}

// ---- Start --------------------------------------------------------------------------------------
/** Compile the wasm once (the Workers get the compiled module); any static server will do. */
async function compileWasm(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  try {
    return await WebAssembly.compileStreaming(response.clone());
  } catch (e) {
    if (!(e instanceof TypeError)) throw e; // served without the application/wasm MIME type
    return WebAssembly.compile(await response.arrayBuffer());
  }
}

/** Redraw (not recompute) when the device pixel ratio changes (zoom, another screen). */
function watchPixelRatio() {
  const mq = matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`);
  mq.addEventListener("change", () => {
    page.scheduler.schedule();
    watchPixelRatio();
  }, { once: true });
}

/** Draw one small chart off screen, so that the first real drawing (during a run) is not slow. */
function warmUp() {
  const t = performance.now();
  const canvas = el("canvas", { width: 320, height: 200 });
  W.drawReportChart(canvas, "wheel_irf", W.chartReport("wheel", W.wheelReport(state.defaults)));
  state.timings.warm_up_ms = performance.now() - t;
}

async function main() {
  watchLongTasks();
  setProjector(storedProjector());
  $("projector").addEventListener("click", () => setProjector($("projector").getAttribute("aria-pressed") !== "true"));
  F.buildForm({ onPreset: applyPreset, onReset: () => applyParams(structuredClone(state.defaults), true) });
  buildComponentMenus(applyComponent);
  page.roughnessFile = buildRoughnessFile({ readParams: readForm, onImported: applyImport });
  setStatus("loading", "loading wasm …", null);
  const t = performance.now();
  const compiling = compileWasm(new URL("./pkg/rollnoise_bg.wasm", import.meta.url));
  // The Workers start now and load their scripts while the wasm compiles; they get the module
  // when it is ready (runner.js).
  page.runner = new Runner(compiling.catch(() => null));
  page.runner.onListening = onListening;
  try {
    page.module = await compiling;
    await W.load(page.module);
  } catch (e) {
    setError(`Could not load the wasm module (www/pkg, built by scripts/build-wasm.sh): ${messageOf(e)}`);
    setStatus("failed", "", 0);
    return;
  }
  state.timings.main_wasm_load_ms = performance.now() - t;
  state.defaults = W.defaults();
  warmUp();
  buildTabs();
  page.scheduler = new Scheduler(page.views, {
    onDrawn: (view, ms) => {
      state.drawLog.push({ chart: view.id, ms, at: performance.now() });
      state.timings.draw_ms = (state.timings.draw_ms ?? 0) + ms;
    },
    onError: (view, e) => {
      // While wasm.js replaces a trapped instance, drawings wait for it (onRestart draws them).
      if (!e?.restarting) setError(`Drawing ${view.title} failed: ${messageOf(e)}.`);
    },
  });
  // After a trap of the page's wasm instance (wasm.js replaced it): draw every chart again.
  W.onRestart(() => {
    for (const v of page.views) v.drawn = null;
    page.scheduler.schedule();
  });
  selectTab(location.hash.slice(1));
  watchPixelRatio();

  const fromUrl = readUrl();
  F.fillForm(fromUrl.params ?? state.defaults);
  page.sweep?.refresh();
  // Run (the form's default button, so Enter in a field clicks it too) runs at its click, and the
  // click's default, the form's submission, is not made: Chromium collects every field of a form
  // it submits (about 3 ms here) before the submit event. A submission by other means still runs.
  $("run").addEventListener("click", (event) => {
    event.preventDefault();
    run();
  });
  $("params").addEventListener("submit", (event) => {
    event.preventDefault();
    run();
  });
  $("params").addEventListener("input", onEdit);
  // A live slider (a field that keeps the track) reruns as it moves (run.js runLive).
  $("params").addEventListener("input", (e) => {
    if (e.target.dataset.live) runLive();
  });
  $("params").addEventListener("change", onEdit);
  $("cancel").addEventListener("click", cancel);
  $("show-reference").addEventListener("change", (e) => {
    state.showReference = e.target.checked;
    page.scheduler.schedule();
  });
  $("pin-baseline").addEventListener("click", () => {
    pinBaseline(state.current);
    showResults();
  });
  $("clear-baseline").addEventListener("click", () => {
    pinBaseline(null);
    showResults();
    $("pin-baseline").focus();
  });
  $("export").addEventListener("click", exportRun);
  $("import").addEventListener("click", () => $("import-file").click());
  $("import-file").addEventListener("change", (e) => {
    const file = e.target.files?.[0];
    if (file) importRun(file);
    e.target.value = "";
  });
  document.addEventListener("keydown", (e) => {
    if (e.key === "Escape" && state.job) cancel();
  });
  setStatus("ready", "", 0);
  renderTables($("sound-tables"), null, null);
  listen.renderListen();
  if (fromUrl.error) {
    $("notice").append(`The link's parameters were not used; the defaults are shown instead. ${fromUrl.error}`,
      el("button", { type: "button", className: "small", textContent: "Dismiss", onclick: () => $("notice").replaceChildren() }));
  }
  run(); // show the result straight away (unless it is above the browser's budget)
}

main();
