// The page: the parameter form, runs in the compute Worker, the results (headline strip, charts in
// tabs following the paper's story, tables), compare with the previous run, presets, the state in
// the URL, export/import, the Fig. 7 comparison and the sweep.
//
// State: `current` is the last completed run {params, track, wheel, simulation, timings}, `previous`
// the one before (drawn faintly), `pending` the parts of a run in progress (drawn as they arrive).

import * as W from "./wasm.js";
import * as P from "./params.js";
import * as F from "./form.js";
import { TABS, UNPLACED_TAB } from "./story.js";
import { FIG7_RUNS, fig7Chart } from "./fig7.js";
import { $, el } from "./dom.js";
import { ChartView, Scheduler, download } from "./charts.js";
import { Runner, RunError } from "./runner.js";
import { renderHeadline, renderTables, renderWarnings, warningProblem } from "./results.js";
import { buildSweep } from "./sweep.js";
import { messageOf } from "./protocol.js";

const { defaults, validate, chartNames, drawChart, wheelReport, checkReport } = W;

// ---- State --------------------------------------------------------------------------------------
const state = {
  status: "loading", // loading | ready | running | done | invalid | failed | cancelled
  defaults: null,
  current: null,
  previous: null,
  pending: null,
  showReference: true,
  fig7: null, // {chart, caption, params}
  job: null, // "run" | "fig7" while the page's Worker is busy
  runs: 0, // completed runs
  timings: {}, // page-side: main_wasm_load_ms, worker_wasm_load_ms, track_ms, simulation_ms, draw_ms, run_ms, …
  drawLog: [], // {chart, ms} of every drawing
  longTasks: [], // main-thread tasks > 50 ms while a run goes on: {start, duration, during}
};
/** When the page's Worker was busy: [{name, start, end}] (performance.now(); end null while busy). */
const jobLog = [];
function setJob(name) {
  const now = performance.now();
  const last = jobLog.at(-1);
  if (last && last.end === null) last.end = now;
  state.job = name;
  if (name) jobLog.push({ name, start: now, end: null });
}

let runner = null;
let module = null;
let views = [];
let scheduler = null;
let sweep = null;
window.rollnoise = { state, wasm: W.current, get views() { return views; }, get scheduler() { return scheduler; }, get runner() { return runner; } };

// ---- The form ------------------------------------------------------------------------------------
const readForm = () => F.readForm(state.defaults);
const checkForm = (opts) => F.checkForm(state.defaults, opts);
const markChanged = (params) => F.markChanged(params, state.current?.params);
const { fillForm, markFields, fieldOfMessage, syncSpectrumVisibility } = F;

/** After any edit: validate in place, mark changed fields and stale results, update the URL. */
let editTimer = 0;
function onEdit() {
  syncSpectrumVisibility();
  clearTimeout(editTimer);
  editTimer = setTimeout(() => {
    const checked = checkForm();
    const { params } = readForm();
    markChanged(params);
    updateStale(checked.params ?? null);
    if (checked.params) writeUrl(checked.params);
    // A run held for the budget: the message goes once the parameters fit.
    if ($("budget").childElementCount && checked.params && !overBudget(checked.params)) clearBudget();
  }, 120);
}

function updateStale(params) {
  const stale = !!state.current && !(params && P.sameParams(params, state.current.params));
  document.body.dataset.stale = String(stale);
  $("stale-note").hidden = !stale;
}

function applyParams(params, runNow) {
  fillForm(params);
  markFields([]);
  markChanged(params);
  updateStale(params);
  writeUrl(params);
  if (runNow) run();
}

function applyPreset(preset) {
  const read = readForm();
  const base = read.errors.length ? structuredClone(state.defaults) : read.params;
  preset.apply(base, state.defaults);
  applyParams(base, true);
}

// ---- URL ----------------------------------------------------------------------------------------
function writeUrl(params) {
  const q = P.toQuery(params, state.defaults);
  const url = `${location.pathname}${q ? `?${q}` : ""}${location.hash}`;
  if (url !== `${location.pathname}${location.search}${location.hash}`) history.replaceState(null, "", url);
}

/** The parameters of the page's URL: {params} (defaults if none) or {error} with defaults. */
function readUrl() {
  if (!location.search) return { params: structuredClone(state.defaults) };
  const r = P.fromQuery(location.search, state.defaults);
  if (r.error) return { error: r.error };
  try {
    validate(r.params);
  } catch (e) {
    return { error: messageOf(e) };
  }
  return r;
}

// ---- Status and messages ------------------------------------------------------------------------
function setStatus(status, stage = "", fraction = null) {
  state.status = status;
  document.body.dataset.status = status;
  const bar = $("progress");
  if (fraction === null) bar.removeAttribute("value");
  else bar.value = fraction;
  $("stage").textContent = stage;
  const busy = !!state.job;
  $("run").disabled = busy || status === "loading";
  $("run").setAttribute("aria-busy", String(busy));
  $("cancel").disabled = !busy;
  if ($("fig7-run")) $("fig7-run").disabled = busy || status === "loading";
  $("export").disabled = !state.current;
}

function setError(message) {
  $("error").textContent = message;
}

let elapsedTimer = 0;
function startElapsed(t0) {
  clearInterval(elapsedTimer);
  const tick = () => ($("elapsed").textContent = `${((performance.now() - t0) / 1000).toFixed(1)} s`);
  tick();
  elapsedTimer = setInterval(tick, 100);
}
const stopElapsed = () => clearInterval(elapsedTimer);

const PART_LABELS = { track: "track", wheel: "wheel", simulation: "rolling simulation" };
const progressText = (m, prefix = "") =>
  `${prefix}${m.part ? `${PART_LABELS[m.part]}: ` : ""}${m.stage} … ${Math.round(m.fraction * 100)} %`;

// ---- The browser's budget: the core's cost model (wasm costEstimate) ----------------------------
// A run above the budget is never started: not from a link, a preset, Run, Fig. 7 or a sweep (the
// core would refuse it with the same message). The message, which names the settings to lower,
// stands under Run until the parameters fit or it is dismissed.

/** null if `params` fit the browser's budget (or this build has no cost model), else {text, cost}. */
function overBudget(params) {
  if (!W.has("costEstimate")) return null;
  let c;
  try {
    c = W.costEstimate(params);
  } catch (e) {
    return { text: `its cost could not be estimated (${messageOf(e)})` };
  }
  if (c?.ok !== false) return null;
  // The core's message says what is over (time or memory, and the budget) and which settings to lower.
  return { text: typeof c.message === "string" && c.message ? c.message : "it is above what this browser tab may compute", cost: c };
}

const clearBudget = () => $("budget").replaceChildren();

/** Refuse a run above the budget: the message under Run, the status line says so. */
function holdForBudget(over, { what = "This run" } = {}) {
  const dismiss = el("button", { type: "button", id: "budget-dismiss", className: "small", textContent: "Dismiss" });
  dismiss.addEventListener("click", () => {
    clearBudget();
    $("run").focus();
  });
  $("budget").replaceChildren(el("p", {}, `${what} was not started: ${over.text}.`), dismiss);
  setStatus("held", "Not run: above this browser's budget; lower the settings named under Run.", 0);
}

// ---- Running ------------------------------------------------------------------------------------
/** Run the form's parameters (not if they are above the browser's budget). */
async function run() {
  if (state.job || state.status === "loading") return;
  const checked = checkForm();
  if (checked.errors) {
    setStatus("invalid", "Not run: fix the marked parameters.", 0);
    const bad = checked.errors.find((e) => e.key);
    if (bad) $(P.inputId(bad.key)).focus();
    return;
  }
  const params = checked.params;
  const cur = state.current;
  if (cur && P.sameParams(cur.params, params)) {
    setStatus("done", "Nothing changed since the last run: the results are up to date.", 1);
    return;
  }
  const over = overBudget(params);
  if (over) {
    writeUrl(params);
    return holdForBudget(over);
  }
  clearBudget();
  const parts = [];
  if (!cur?.track || P.trackKey(cur.params) !== P.trackKey(params)) parts.push("track");
  if (!cur?.wheel || P.wheelKey(cur.params) !== P.wheelKey(params)) parts.push("wheel");
  parts.push("simulation");
  setError("");
  writeUrl(params);
  const t0 = performance.now();
  setJob("run");
  state.pending = { params, parts };
  setStatus("running", parts.includes("track") ? "starting …" : "track unchanged: reusing it; starting …", 0);
  startElapsed(t0);
  try {
    const { timings } = await runner.run(params, parts, {
      onProgress: (m) => setStatus("running", progressText(m), m.fraction),
      onPart: (part, report) => {
        state.pending[part] = report;
        if (part === "track") renderHeadline({ ...state.current, track: report }, null, NaN);
        scheduler.schedule();
      },
    });
    finishRun(params, timings, performance.now() - t0);
  } catch (e) {
    failRun(e);
  } finally {
    stopElapsed();
  }
}

function finishRun(params, timings, runMs) {
  const p = state.pending;
  const cur = state.current;
  state.previous = cur;
  state.current = {
    params,
    track: p.track ?? cur.track,
    wheel: p.wheel ?? cur.wheel,
    simulation: p.simulation,
    timings: { ...timings, run_ms: runMs, parts: p.parts },
  };
  state.pending = null;
  setJob(null);
  state.runs++;
  Object.assign(state.timings, {
    worker_wasm_load_ms: timings.wasm_load_ms || state.timings.worker_wasm_load_ms,
    track_ms: timings.track_ms ?? 0,
    wheel_ms: timings.wheel_ms ?? 0,
    simulation_ms: timings.simulation_ms,
    compute_ms: timings.compute_ms,
    run_ms: runMs,
    simulation_stages_s: state.current.simulation.timings_s,
    track_stages_s: p.track?.timings_s ?? null,
  });
  showResults();
  const reused = p.parts.includes("track") ? "" : " (track reused)";
  setStatus("done", `Done in ${(runMs / 1000).toFixed(1)} s${reused}.`, 1);
  runner.warmSpare();
}

function failRun(e) {
  state.pending = null;
  setJob(null);
  scheduler.schedule(); // charts of parts that arrived go back to the last completed run
  if (e instanceof RunError && e.kind === "cancelled") {
    setStatus("cancelled", "Cancelled. The previous results are kept.", 0);
  } else {
    const crashed = e instanceof RunError && e.kind === "crashed";
    const what = crashed ? "The compute worker failed" : `The ${PART_LABELS[e.part] ?? "run"} failed`;
    const fresh = crashed ? " A fresh compute worker has taken its place (the cached track tables are gone)." : "";
    const advice = crashed ? "lower simulation.duration_s or the grid settings (or change the parameters) and run again" : "change the parameters and run again";
    setError(`${what}: ${e.message}.${fresh} The previous results are kept; ${advice}.`);
    setStatus("failed", "Failed (see the message above the charts).", 0);
    const f = fieldOfMessage(e.message, readForm().params);
    if (f) markFields([{ key: f.key, message: e.message }]);
  }
  updateStale(readForm().errors.length ? null : readForm().params);
}

function cancel() {
  if (!state.job) return;
  runner.cancel(); // the pending promise rejects with kind "cancelled"
}

function showResults() {
  renderHeadline(state.current, state.previous, state.current?.timings?.run_ms);
  renderWarnings(state.current);
  F.showAutoValues(state.current?.simulation?.grid);
  renderTables($("sound-tables"), state.current, state.previous);
  $("wheel-provenance").textContent = state.current?.wheel?.provenance ?? "";
  const { params } = readForm();
  markChanged(params);
  updateStale(checkForm().params ?? null);
  scheduler.schedule();
  setStatus(state.status, $("stage").textContent, $("progress").value);
}

// ---- Charts -------------------------------------------------------------------------------------
function wasmSource(kind) {
  return () => {
    const pending = state.pending?.[kind];
    const report = pending ?? state.current?.[kind];
    if (!report) return null;
    const ref = pending ? state.current?.[kind] : state.previous?.[kind];
    return { report, reference: state.showReference && ref && ref !== report ? ref : null };
  };
}

function buildTabs() {
  const names = { track: chartNames("track"), wheel: chartNames("wheel"), simulation: chartNames("simulation"), js: ["fig7"] };
  const tablist = $("tabs");
  for (const tab of TABS) {
    const button = el("button", { type: "button", id: `tab-${tab.id}`, textContent: tab.title, tabIndex: -1 });
    button.setAttribute("role", "tab");
    button.setAttribute("aria-controls", `panel-${tab.id}`);
    button.addEventListener("click", () => selectTab(tab.id, true));
    tablist.append(button);
    const panel = el("div", { id: `panel-${tab.id}`, className: "panel", hidden: true });
    panel.setAttribute("role", "tabpanel");
    panel.setAttribute("aria-labelledby", button.id);
    if (tab.intro) panel.append(el("p", { className: "intro" }, tab.intro));
    const grid = el("div", { className: "chart-grid" });
    panel.append(grid);
    for (const [kind, name, title] of tab.charts) {
      if (!names[kind].includes(name)) continue; // the wasm module does not offer this chart
      const view = kind === "js" ? fig7View() : new ChartView({ id: name, kind, name, title, source: wasmSource(kind) });
      view.tab = tab.id;
      views.push(view);
      grid.append(view.figure);
    }
    // A chart that the wasm module offers but this list does not place goes into its kind's tab.
    for (const kind of Object.keys(UNPLACED_TAB).filter((k) => UNPLACED_TAB[k] === tab.id)) {
      for (const name of names[kind].filter((n) => !TABS.some((t) => t.charts.some(([k, c]) => k === kind && c === n)))) {
        const view = new ChartView({ id: name, kind, name, title: name.replaceAll("_", " "), source: wasmSource(kind) });
        view.tab = tab.id;
        views.push(view);
        grid.append(view.figure);
      }
    }
    if (tab.id === "force") grid.querySelector("#figure-fig7")?.append(fig7Controls());
    if (tab.tables) panel.append(el("div", { id: "sound-tables", className: "tables" }));
    if (tab.id === "wheel") panel.append(el("details", { className: "provenance" }, el("summary", {}, "Where the wheel modes come from"), el("p", { id: "wheel-provenance" })));
    if (tab.sweep) {
      sweep = buildSweep(grid, { module, readBase: (mark) => { const c = checkForm({ mark }); return c.params ? { params: c.params } : { error: c.errors.map((e) => e.message).join("; ") }; }, onChange: () => scheduler?.schedule(), checkCost: overBudget });
      sweep.view.tab = tab.id;
      views.push(sweep.view);
    }
    $("panels").append(panel);
  }
  tablist.addEventListener("keydown", (e) => {
    const i = TABS.findIndex((t) => `tab-${t.id}` === document.activeElement?.id);
    const step = { ArrowRight: 1, ArrowLeft: -1, Home: -i, End: TABS.length - 1 - i }[e.key];
    if (i < 0 || step === undefined) return;
    e.preventDefault();
    selectTab(TABS[(i + step + TABS.length) % TABS.length].id, true);
  });
}

function selectTab(id, focus = false) {
  if (!TABS.some((t) => t.id === id)) id = TABS[0].id;
  for (const t of TABS) {
    const on = t.id === id;
    const b = $(`tab-${t.id}`);
    b.setAttribute("aria-selected", String(on));
    b.tabIndex = on ? 0 : -1;
    $(`panel-${t.id}`).hidden = !on;
  }
  if (focus) $(`tab-${id}`).focus();
  if (location.hash !== `#${id}`) history.replaceState(null, "", `${location.pathname}${location.search}#${id}`);
  scheduler?.schedule();
}

// ---- Fig. 7: three roughness levels, the force third-octave levels overlaid ----------------------
function fig7View() {
  const view = new ChartView({
    id: "fig7",
    kind: "js",
    title: "Contact force for three roughness levels (cf. Fig. 7)",
    source: () => (state.fig7 ? { chart: state.fig7.chart, caption: state.fig7.caption } : null),
  });
  view.emptyText = "Press “Run the Fig. 7 comparison” to simulate smooth, TSI − 10 dB and TSI + 3 dB roughness.";
  return view;
}

function fig7Controls() {
  const b = el("button", { type: "button", id: "fig7-run", textContent: "Run the Fig. 7 comparison" });
  b.title = "Three simulations with the form's parameters and roughness smooth, TSI − 10 dB and TSI + 3 dB.";
  b.addEventListener("click", runFig7);
  return el("div", { className: "actions" }, b, el("span", { id: "fig7-status", className: "stage", role: "status" }));
}

async function runFig7() {
  if (state.job) return;
  const checked = checkForm();
  if (checked.errors) return setStatus("invalid", "Not run: fix the marked parameters.", 0);
  const base = checked.params;
  const over = overBudget(base);
  if (over) return holdForBudget(over, { what: "The Fig. 7 comparison (three runs like this one)" });
  clearBudget();
  setJob("fig7");
  setError("");
  const t0 = performance.now();
  startElapsed(t0);
  const reports = [];
  try {
    for (const [i, r] of FIG7_RUNS.entries()) {
      const params = structuredClone(base);
      Object.assign(params.roughness, r.roughness);
      const prefix = `Fig. 7, ${r.label} (${i + 1}/3): `;
      setStatus("running", `${prefix}starting …`, i / 3);
      await runner.run(params, ["simulation"], {
        onProgress: (m) => setStatus("running", progressText(m, prefix), (i + m.fraction) / 3),
        onPart: (_p, report) => reports.push(report),
      });
    }
    state.fig7 = fig7Chart(base, reports);
    setJob(null);
    const ms = performance.now() - t0;
    state.timings.fig7_ms = ms;
    setStatus("done", `Fig. 7 comparison done in ${(ms / 1000).toFixed(1)} s.`, 1);
    $("fig7-status").textContent = `Computed for the parameters of the form at ${new Date().toLocaleTimeString()}.`;
    scheduler.schedule();
  } catch (e) {
    setJob(null);
    if (e instanceof RunError && e.kind === "cancelled") setStatus("cancelled", "Fig. 7 comparison cancelled.", 0);
    else {
      setError(`The Fig. 7 comparison failed: ${e.message}`);
      setStatus("failed", "Failed (see the message above the charts).", 0);
    }
  } finally {
    stopElapsed();
  }
}

// ---- Export / import ----------------------------------------------------------------------------
const FORMAT = "rollnoise-run";
const MAX_IMPORT_BYTES = 100e6;

function exportRun() {
  const c = state.current;
  if (!c) return;
  const doc = { format: FORMAT, version: 1, exported: new Date().toISOString(), params: c.params, track: c.track, wheel: c.wheel, simulation: c.simulation, timings: c.timings };
  download("rollnoise-run.json", new Blob([JSON.stringify(doc)], { type: "application/json" }));
}

async function importRun(file) {
  if (state.job) return setError("Import: a run is going on; wait for it or cancel it first.");
  // A run export is a few MB; a file far larger is not read (it would only hold the tab's memory).
  if (file.size > MAX_IMPORT_BYTES) {
    return setError(`Import: ${file.name} is ${(file.size / 1e6).toFixed(0)} MB; a run export is a few MB, at most ${MAX_IMPORT_BYTES / 1e6} MB are read.`);
  }
  let doc;
  try {
    doc = JSON.parse(await file.text());
  } catch (e) {
    return setError(`Import: ${file.name} is not JSON (${messageOf(e)}).`);
  }
  if (doc?.format !== FORMAT || !doc.params) return setError(`Import: ${file.name} is not a rollnoise run export (no "format": "${FORMAT}").`);
  const m = P.merged(doc.params, state.defaults);
  if (m.error) return setError(`Import: the parameters in ${file.name} are invalid: ${m.error}`);
  const params = m.params;
  try {
    validate(params);
  } catch (e) {
    return setError(`Import: the parameters in ${file.name} are invalid: ${messageOf(e)}`);
  }
  // The results, if any: every part checked (wasm checkReport: keys, lengths, finite axes; and the
  // warnings' form) before it is kept, so that a damaged file is refused here, not on every redraw.
  const parts = ["track", "wheel", "simulation"].filter((k) => doc[k] !== undefined && doc[k] !== null);
  const problems = [];
  for (const k of parts) {
    try {
      checkReport(k, doc[k]);
      const w = warningProblem(doc[k]);
      if (w) problems.push(`${k} report: ${w}`);
    } catch (e) {
      problems.push(messageOf(e));
    }
  }
  setError("");
  fillForm(params);
  if (parts.length === 3 && !problems.length) {
    state.previous = state.current;
    const timings = doc.timings && typeof doc.timings === "object" ? doc.timings : {};
    state.current = { params, track: doc.track, wheel: doc.wheel, simulation: doc.simulation, timings };
    showResults();
    setStatus("done", `Imported ${file.name}: parameters and results restored.`, 1);
  } else {
    markChanged(params);
    updateStale(params);
    if (problems.length) {
      setError(`Import: the results in ${file.name} cannot be shown (the file is damaged, or from another version) and were not loaded: ${problems.join("; ")}. ` +
        "Its parameters are in the form: press Run to compute them again.");
      setStatus("ready", `Imported the parameters of ${file.name} (its results cannot be shown): press Run.`, 0);
    } else if (parts.length) {
      setStatus("ready", `Imported the parameters of ${file.name} (its results are incomplete: ${parts.join(", ")} only): press Run.`, 0);
    } else {
      setStatus("ready", `Imported the parameters of ${file.name} (no results in it): press Run.`, 0);
    }
  }
  writeUrl(params);
}

// ---- Long tasks while a run goes on (for the test and the curious) ---------------------------------
function watchLongTasks() {
  if (!("PerformanceObserver" in window) || !PerformanceObserver.supportedEntryTypes?.includes("longtask")) return;
  new PerformanceObserver((list) => {
    // A task is "during" a job if it blocked the main thread for 50 ms or more while the job went on
    // (the observer reports it later, so state.job alone would blame the start-up task on the first run).
    const during = (e) => {
      const end = e.startTime + e.duration;
      const job = jobLog.find((j) => Math.min(end, j.end ?? Infinity) - Math.max(e.startTime, j.start) >= 50);
      return job?.name ?? (sweep?.state.running ? "sweep" : null);
    };
    for (const e of list.getEntries()) state.longTasks.push({ start: e.startTime, duration: e.duration, during: during(e) });
  }).observe({ type: "longtask" });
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
    scheduler.schedule();
    watchPixelRatio();
  }, { once: true });
}

/** Draw one small chart off screen, so that the first real drawing (during a run) is not slow. */
function warmUp() {
  const t = performance.now();
  const canvas = el("canvas", { width: 320, height: 200 });
  drawChart(canvas, "wheel", "wheel_irf", wheelReport(state.defaults), null);
  state.timings.warm_up_ms = performance.now() - t;
}

async function main() {
  watchLongTasks();
  F.buildForm({ onPreset: applyPreset, onReset: () => applyParams(structuredClone(state.defaults), true) });
  setStatus("loading", "loading wasm …", null);
  const t = performance.now();
  try {
    module = await compileWasm(new URL("./pkg/rollnoise_bg.wasm", import.meta.url));
    await W.load(module);
  } catch (e) {
    setError(`Could not load the wasm module (www/pkg, built by scripts/build-wasm.sh): ${messageOf(e)}`);
    setStatus("failed", "", 0);
    return;
  }
  state.timings.main_wasm_load_ms = performance.now() - t;
  runner = new Runner(module);
  state.defaults = defaults();
  warmUp();
  buildTabs();
  scheduler = new Scheduler(views, {
    onDrawn: (view, ms) => {
      state.drawLog.push({ chart: view.id, ms });
      state.timings.draw_ms = (state.timings.draw_ms ?? 0) + ms;
    },
    onError: (view, e) => {
      // While wasm.js replaces a trapped instance, drawings wait for it (onRestart draws them).
      if (!e?.restarting) setError(`Drawing ${view.title} failed: ${messageOf(e)}.`);
    },
  });
  // After a trap of the page's wasm instance (wasm.js replaced it): draw every chart again.
  W.onRestart(() => {
    for (const v of views) v.drawn = null;
    scheduler.schedule();
  });
  selectTab(location.hash.slice(1));
  watchPixelRatio();

  const fromUrl = readUrl();
  fillForm(fromUrl.params ?? state.defaults);
  sweep?.refresh();
  $("params").addEventListener("submit", (event) => {
    event.preventDefault();
    run();
  });
  $("params").addEventListener("input", onEdit);
  $("params").addEventListener("change", onEdit);
  $("cancel").addEventListener("click", cancel);
  $("show-reference").addEventListener("change", (e) => {
    state.showReference = e.target.checked;
    scheduler.schedule();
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
  if (fromUrl.error) {
    $("notice").append(`The link's parameters were not used; the defaults are shown instead. ${fromUrl.error}`,
      el("button", { type: "button", className: "small", textContent: "Dismiss", onclick: () => $("notice").replaceChildren() }));
  }
  run(); // show the result straight away (unless it is above the browser's budget)
}

main();
