// Runs: the form's parameters in the page's compute Worker (only the parts whose inputs changed),
// its end (done, failed or cancelled) and showing a completed run; the Fig. 7 comparison (three
// runs); and the form read against the page state (changed fields, stale results).

import * as P from "./params.js";
import * as W from "./wasm.js";
import * as F from "./form.js";
import { FIG7_RUNS, fig7Chart } from "./fig7.js";
import { $ } from "./dom.js";
import { RunError } from "./runner.js";
import { renderHeadline, renderTables, renderWarnings, renderComparison } from "./results.js";
import { comparisonOf } from "./compare.js";
import { state, page, setJob, beginRun, completeRun, dropRun } from "./state.js";
import { setStatus, setError, startElapsed, stopElapsed, progressText, durationText, PART_LABELS } from "./status.js";
import { overBudget, clearBudget, holdForBudget } from "./budget.js";
import { writeUrl, flushUrl } from "./url.js";
import { appliedPresets } from "./components.js";
import { imported, importOf, refill } from "./roughfile.js";
import { renderListen } from "./listen.js";

/**
 * The reports a run of `params` computes after the completed run `cur`: those whose inputs changed.
 * The wasm module answers from its own cache keys (partsToRecompute), so the page never re-implements
 * them; if it cannot (old parameters that no longer validate), everything is recomputed.
 */
function partsFor(cur, params) {
  let stale = { track: true, wheel: true };
  if (cur) {
    try {
      stale = W.partsToRecompute(cur.params, params);
    } catch {
      // recompute everything
    }
  }
  const parts = [];
  if (!cur?.track || stale.track) parts.push("track");
  if (!cur?.wheel || stale.wheel) parts.push("wheel");
  parts.push("simulation");
  return parts;
}

// ---- The form against the page state ------------------------------------------------------------
export const readForm = () => F.readForm(state.defaults);
export const checkForm = (opts) => F.checkForm(state.defaults, opts);
export const markChanged = (params) => F.markChanged(params, state.current?.params);

/** Mark the results stale unless `params` (null: the form is invalid) are those of the current run. */
export function updateStale(params) {
  const stale = !!state.current && !(params && P.sameParams(params, state.current.params));
  document.body.dataset.stale = String(stale);
  $("stale-note").hidden = !stale;
}

// ---- Running ------------------------------------------------------------------------------------
/** Run the form's parameters (not if they are above the browser's budget); `live`: a slider's rerun. */
export async function run({ live = false } = {}) {
  if (state.job || state.status === "loading") return;
  refillImport();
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
  const parts = partsFor(cur, params);
  const t0 = performance.now();
  beginRun(params, parts);
  // The Worker gets the run first; the page's own updates are made while it computes.
  const progress = showProgress();
  const running = page.runner.run(params, parts, {
    onProgress: progress.show,
    onPart: (part, report) => {
      state.pending[part] = report;
      // The track part may come after the simulation (when a helper Worker computed it).
      if (part === "track") renderHeadline({ ...state.current, track: report, simulation: state.pending.simulation ?? state.current?.simulation }, null, NaN);
      page.scheduler.now();
    },
  });
  setError("");
  writeUrl(params, { throttle: live });
  setStatus("running", parts.includes("track") ? "starting …" : "track unchanged: reusing it; starting …", 0);
  startElapsed(t0);
  try {
    const { timings, id } = await running;
    state.listeningPending = true; // its signals follow (the player keeps the old ones till then)
    finishRun(params, timings, performance.now() - t0);
    expectListening(id);
  } catch (e) {
    state.listeningPending = false;
    failRun(e);
  } finally {
    progress.stop();
    stopElapsed();
    flushUrl(); // the URL is the run's (a live run's write may have waited)
    afterRun();
  }
}

/** How often a run's progress is shown at most (ms): ten times a second. */
const PROGRESS_MS = 100;

/**
 * A run's progress messages ({part, stage, fraction}) shown at most every PROGRESS_MS, the latest of
 * them, the first at once; `view(m)` gives the stage text and the bar's fraction. A run sends one
 * every few milliseconds, and each shown is a repaint of the page (its status line is in the
 * document's one layer), which takes the cores the Workers compute on (shown at every animation
 * frame, a pad change painted about 60 times, 3 ms each, and the raster and compositing after).
 * `stop()` at the run's end drops one not yet shown.
 */
function showProgress(view = (m) => [progressText(m), m.fraction]) {
  let latest = null;
  let timer = 0;
  let shownAt = -Infinity;
  const shown = () => {
    timer = 0;
    shownAt = performance.now();
    setStatus("running", ...view(latest));
  };
  return {
    show(m) {
      latest = m;
      timer ||= setTimeout(shown, Math.max(0, shownAt + PROGRESS_MS - performance.now()));
    },
    stop() {
      clearTimeout(timer);
      timer = 0;
    },
  };
}

// ---- The run's signals to listen to, which the Worker sends after the run -----------------------
const LISTENING_WAIT_MS = 60_000;
let listeningFor = null; // the id of the completed run whose signals are awaited
let arrived = null; // signals that came before their run completed (it waited for the helper's track)

/** The Worker's `listening` message ({id, listening}, protocol.js): the signals of run `id`. */
export function onListening(m) {
  if (m.id === listeningFor) attachListening(m.listening);
  else arrived = m;
}

/** The run `id` just completed (state.current): its signals follow, or are here already. */
function expectListening(id) {
  if (arrived?.id === id) return attachListening(arrived.listening);
  listeningFor = id;
  setTimeout(() => {
    if (listeningFor === id) attachListening({ error: "its signals did not arrive from the compute worker" });
  }, LISTENING_WAIT_MS);
}

function attachListening(listening) {
  listeningFor = null;
  arrived = null;
  if (state.current) state.current.listening = listening;
  state.listeningPending = false;
  renderListen();
}

// ---- Live runs: a slider reruns as it moves ------------------------------------------------------
// Slider moves are coalesced to animation frames, and while a run is going only the wish to run
// again is kept: when it ends, one run of the form as it is then. So a drag never queues stale runs,
// and the last run is of the value where the slider stopped.
let liveWanted = false;
let liveFrame = 0;

/** Rerun for a moved slider (see above). */
export function runLive() {
  liveWanted = true;
  if (liveFrame || state.job) return;
  liveFrame = requestAnimationFrame(() => {
    liveFrame = 0;
    if (state.job) return; // the running job's end calls again
    liveWanted = false;
    run({ live: true });
  });
}

/** After any run: the live run the slider asked for meanwhile. */
function afterRun() {
  if (liveWanted) runLive();
}

/** A measured roughness file in use, filled for another speed: fill it again for the form's. */
function refillImport() {
  if (!imported.file) return; // no file read: nothing to fill (and no form to read for it)
  const read = readForm();
  if (!read.errors.length) refill(read.params, (p) => F.fillForm(p));
}

function finishRun(params, timings, runMs) {
  const parts = completeRun(params, timings, runMs, { presets: appliedPresets(params), roughness_import: importOf(params) });
  showResults();
  const reused = parts.includes("track") ? "" : " (track reused)";
  setStatus("done", `Done in ${durationText(runMs)}${reused}.`, 1);
  page.runner.warmSpare();
}

function failRun(e) {
  dropRun();
  page.scheduler.schedule(); // charts of parts that arrived go back to the last completed run
  if (e instanceof RunError && e.kind === "cancelled") {
    setStatus("cancelled", "Cancelled. The previous results are kept.", 0);
  } else {
    const crashed = e instanceof RunError && e.kind === "crashed";
    const what = crashed ? "The compute worker failed" : `The ${PART_LABELS[e.part] ?? "run"} failed`;
    const fresh = crashed ? " A fresh compute worker has taken its place (the cached track tables are gone)." : "";
    const advice = crashed ? "lower simulation.duration_s or the grid settings (or change the parameters) and run again" : "change the parameters and run again";
    setError(`${what}: ${e.message}.${fresh} The previous results are kept; ${advice}.`);
    setStatus("failed", "Failed (see the message above the charts).", 0);
    const f = F.formError(e);
    if (f.key) F.markFields([f]);
  }
  updateStale(readForm().errors.length ? null : readForm().params);
}

/** Stop the page's run at once (its Worker is replaced). */
export function cancel() {
  if (!state.job) return;
  page.runner.cancel(); // the pending promise rejects with kind "cancelled"
}

/** Show state.current (and its difference to state.previous): headline, warnings, tables, charts. */
export function showResults() {
  const cmp = comparisonOf(state);
  renderHeadline(state.current, cmp.run, state.current?.timings?.run_ms, cmp.name);
  renderComparison(state.current, cmp, state.baselinePinnedAt);
  renderWarnings(state.current);
  F.showAutoValues(state.current?.simulation?.grid);
  renderTables($("sound-tables"), state.current, cmp.run, cmp.name);
  renderListen();
  $("wheel-provenance").textContent = state.current?.wheel?.provenance ?? "";
  page.animation?.setRun(state.current);
  const read = readForm();
  markChanged(read.params);
  // A form that holds the shown run's parameters is valid (they ran): only another one is checked.
  const shown = state.current?.params;
  const same = !read.errors.length && shown && P.sameParams(read.params, shown);
  updateStale(same ? read.params : (checkForm().params ?? null));
  page.scheduler.now();
  setStatus(state.status, $("stage").textContent, $("progress").value);
}

// ---- Fig. 7: three roughness levels, the force third-octave levels overlaid ----------------------
/** Run the Fig. 7 comparison: the form's parameters with the three roughness levels of FIG7_RUNS. */
export async function runFig7() {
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
      // The comparison plots force levels: no signals to play.
      const progress = showProgress((m) => [progressText(m, prefix), (i + m.fraction) / 3]);
      const handlers = { onProgress: progress.show, onPart: (_p, report) => reports.push(report) };
      try {
        await page.runner.run(params, ["simulation"], handlers, { listening: false });
      } finally {
        progress.stop();
      }
    }
    state.fig7 = fig7Chart(base, reports);
    setJob(null);
    const ms = performance.now() - t0;
    state.timings.fig7_ms = ms;
    setStatus("done", `Fig. 7 comparison done in ${(ms / 1000).toFixed(1)} s.`, 1);
    $("fig7-status").textContent = `Computed for the parameters of the form at ${new Date().toLocaleTimeString()}.`;
    page.scheduler.schedule();
  } catch (e) {
    setJob(null);
    if (e instanceof RunError && e.kind === "cancelled") setStatus("cancelled", "Fig. 7 comparison cancelled.", 0);
    else {
      setError(`The Fig. 7 comparison failed: ${e.message}`);
      setStatus("failed", "Failed (see the message above the charts).", 0);
    }
  } finally {
    stopElapsed();
    afterRun();
  }
}
