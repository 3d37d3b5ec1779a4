// The sweep: one numeric parameter from lo to hi in n steps (linear or log), simulated in parallel
// in several Workers (runner.js Pool, started when the sweep's form is shown), and L_WA of each
// model plotted against the parameter (a chart in the shape of the wasm LineChart,
// src/charts/line.rs, drawn by wasm drawLineChart).

import { sweepRange, validate } from "./wasm.js";
import { el } from "./dom.js";
import { ChartView, fmt } from "./charts.js";
import { Pool } from "./runner.js";
import { SWEEPABLE, fieldByKey, getPath, setPath, clean, toDisplay } from "./params.js";
import { messageOf } from "./protocol.js";

const MODELS = [
  ["lwa_time_db", "(c) time domain", 0],
  ["lwa_freq_db", "(a) frequency domain", 1],
  ["lwa_local_db", "(b) local receptance", 2],
  ["lwa_smooth_db", "(d) smooth rail", 3],
];

/** How often a running sweep shows its progress and its new results (ms). */
const SWEEP_SHOW_MS = 250;

export const WORKERS = Math.max(1, Math.min(4, globalThis.navigator?.hardwareConcurrency || 2));

/**
 * The chart of a sweep of parameter `f` (a schema field: label, unit, scale, key) over the SI
 * `values`, with `results[i]` = {report} of a finished run, {error} of a failed one or null: L_WA of
 * each model against the value in display units, one dot per run, NaN (a gap) where there is no
 * number yet. Returns {chart, caption}.
 */
export function sweepChart(f, values, results, log) {
  const x = values.map((v) => toDisplay(f, v));
  const series = MODELS.map(([k, name, colour]) => ({
    name,
    colour,
    points: true,
    x,
    y: results.map((r) => (r?.report && typeof r.report[k] === "number" ? r.report[k] : NaN)),
  }));
  return {
    chart: {
      title: `L_WA per wheel against the parameter: ${f.label}`,
      x_label: `${f.label} (${f.unit})`,
      y_label: "L_WA (dB(A) re 1 pW)",
      x_log: log,
      series,
      legend: "auto",
    },
    caption: `Each point is one full simulation at that value of ${f.key}. ` +
      "Where (c) rises above (a) the time domain finds force that the frequency-domain model misses.",
  };
}

/**
 * Build the sweep form and chart into `box`. `readBase(mark)` returns {params} (the form's current,
 * valid parameters) or {error} (marking the invalid fields if `mark`). Returns {view, state,
 * refresh, warm} (refresh: fill from/to around the form's value; warm: start the sweep's Workers,
 * when the form is shown); `onChange()` after the chart changes.
 * `checkCost(params)` returns null for a run within the browser's budget, else {text} to show: a
 * sweep with such a value is not started.
 */
export function buildSweep(box, { module, readBase, onChange, checkCost = null }) {
  // stale: results arrived that the chart and the table do not show yet.
  const state = { running: null, key: null, values: [], results: [], error: null, chart: null, ms: 0, stale: false };
  const pool = new Pool(module, WORKERS);
  const loUnit = el("span", { className: "unit" });
  const hiUnit = el("span", { className: "unit" });
  const field = (labelText, input, unit = null) =>
    el("div", { className: "field" }, el("label", { htmlFor: input.id }, labelText, unit), input);
  const select = el("select", { id: "sweep-key" }, ...SWEEPABLE.map((f) => el("option", { value: f.key }, `${f.label} (${f.unit})`)));
  const lo = el("input", { id: "sweep-lo", type: "number", step: "any", required: true });
  const hi = el("input", { id: "sweep-hi", type: "number", step: "any", required: true });
  const n = el("input", { id: "sweep-n", type: "number", min: 2, max: 64, step: 1, value: 5, required: true });
  const log = el("input", { id: "sweep-log", type: "checkbox" });
  const run = el("button", { id: "sweep-run", type: "submit", textContent: "Run sweep" });
  const cancel = el("button", { id: "sweep-cancel", type: "button", textContent: "Cancel sweep", disabled: true });
  const progress = el("progress", { id: "sweep-progress", max: 1, value: 0 });
  progress.setAttribute("aria-label", "Sweep progress");
  const status = el("p", { id: "sweep-status", className: "stage", role: "status" });
  const error = el("div", { id: "sweep-error", className: "error", role: "alert" });
  const tableBox = el("div", { id: "sweep-table", className: "tables" });
  const form = el("form", { id: "sweep-form", className: "sweep-form", noValidate: true },
    el("p", { className: "intro" },
      `Vary one parameter of the form, all others as in the form now. Each value is a full simulation; they run in parallel in ${WORKERS} Worker${WORKERS > 1 ? "s" : ""}. Shorten the simulation duration for a quick look.`),
    el("div", { className: "sweep-fields" },
      field("Sweep parameter ", select),
      field("from ", lo, loUnit),
      field("to ", hi, hiUnit),
      field("values (2–64) ", n),
      el("div", { className: "field check" }, log, el("label", { htmlFor: "sweep-log" }, "log steps"))),
    el("div", { className: "actions" }, run, cancel, progress),
    status, error);
  const view = new ChartView({
    id: "sweep",
    kind: "js",
    title: "Sound power against the swept parameter",
    source: () => (state.chart ? { chart: state.chart, caption: state.caption } : null),
    alt: () => tableSummary(),
  });
  view.emptyText = "No sweep yet: choose a parameter and press Run sweep.";
  box.append(form, view.figure, tableBox);

  const current = () => fieldByKey(select.value);
  function setUnits() {
    const f = current();
    loUnit.textContent = ` (${f.unit})`;
    hiUnit.textContent = ` (${f.unit})`;
    const base = readBase(false).params;
    const si = base ? getPath(base, f.key) : null;
    if (typeof si === "number") {
      const v = toDisplay(f, si);
      lo.value = String(clean(v / 2, 6));
      hi.value = String(clean(v * 2, 6));
    } else if (base) {
      // An automatic value (null): no centre to sweep around.
      lo.value = "";
      hi.value = "";
    }
  }
  select.addEventListener("change", setUnits);

  function tableSummary() {
    const f = state.key && fieldByKey(state.key);
    if (!f) return "";
    return state.results
      .map((r, i) => (r?.report ? `${fmt(toDisplay(f, state.values[i]))} ${f.unit}: ${fmt(r.report.lwa_time_db)} dB(A)` : null))
      .filter(Boolean)
      .join("; ");
  }

  function rebuild() {
    state.stale = false;
    const f = fieldByKey(state.key);
    Object.assign(state, sweepChart(f, state.values, state.results, state.log));
    tableBox.replaceChildren(el("table", {},
      el("caption", {}, "Sweep results (dB(A) re 1 pW per wheel)"),
      el("thead", {}, el("tr", {}, el("th", { scope: "col" }, `${f.label} (${f.unit})`), ...MODELS.map(([, name]) => el("th", { scope: "col", className: "n" }, name)), el("th", { scope: "col", className: "n" }, "time (s)"))),
      el("tbody", {}, ...state.values.map((v, i) => {
        const r = state.results[i];
        const cells = r?.report ? MODELS.map(([k]) => fmt(r.report[k])) : MODELS.map(() => (r?.error ? "failed" : "…"));
        return el("tr", { title: r?.error ?? "" }, el("th", { scope: "row" }, fmt(toDisplay(f, v))), ...cells.map((c) => el("td", { className: "n" }, c)), el("td", { className: "n" }, r ? (r.ms / 1000).toFixed(1) : ""));
      }))));
    onChange?.();
  }

  function jobsFrom(base) {
    const f = current();
    const a = lo.valueAsNumber;
    const b = hi.valueAsNumber;
    const count = n.valueAsNumber;
    if (!Number.isFinite(a) || !Number.isFinite(b)) return { error: `enter numbers for from and to (in ${f.unit})` };
    if (!(Number.isInteger(count) && count >= 2 && count <= 64)) return { error: "values: a whole number from 2 to 64" };
    if (!(a < b)) return { error: "from must be less than to" };
    if (log.checked && a <= 0) return { error: "log steps need from > 0" };
    let range;
    try {
      range = sweepRange(`${f.key}=${a * f.scale}:${b * f.scale}:${count}`, log.checked);
    } catch (e) {
      return { error: messageOf(e) };
    }
    const values = range.values.map((v) => clean(v, 12));
    const jobs = [];
    for (const v of values) {
      const p = structuredClone(base);
      setPath(p, f.key, v);
      try {
        validate(p);
      } catch (e) {
        return { error: `${f.label} = ${fmt(toDisplay(f, v))} ${f.unit}: ${messageOf(e)}` };
      }
      jobs.push(p);
    }
    return { key: f.key, values, log: range.log, jobs };
  }

  function finish(text) {
    state.running = null;
    run.disabled = false;
    cancel.disabled = true;
    clearInterval(state.timer);
    if (state.stale) rebuild();
    status.textContent = text;
    box.dataset.sweep = "idle";
  }

  form.addEventListener("submit", (event) => {
    event.preventDefault();
    if (state.running) return;
    error.textContent = "";
    const base = readBase(true);
    if (base.error) {
      error.textContent = `Fix the parameter form first: ${base.error}`;
      return;
    }
    const plan = jobsFrom(base.params);
    if (plan.error) {
      error.textContent = plan.error;
      return;
    }
    if (checkCost) {
      const f = fieldByKey(plan.key);
      const i = plan.jobs.findIndex((p) => checkCost(p));
      if (i >= 0) {
        error.textContent = `Not started: at ${f.label} = ${fmt(toDisplay(f, plan.values[i]))} ${f.unit} ${checkCost(plan.jobs[i]).text}.`;
        return;
      }
    }
    Object.assign(state, { key: plan.key, values: plan.values, log: plan.log, results: plan.values.map(() => null), stale: false });
    const t0 = performance.now();
    run.disabled = true;
    cancel.disabled = false;
    box.dataset.sweep = "running";
    const text = (f) => `Sweeping ${plan.values.length} values of ${plan.key}: ${Math.round(f * 100)} %, ${((performance.now() - t0) / 1000).toFixed(1)} s`;
    status.textContent = text(0);
    progress.value = 0;
    let last = 0;
    // The bar, the text, the chart and the table follow the runs four times a second, not at
    // every progress message or result: each change is a repaint, and the page's rendering takes
    // the cores the sweep's Workers compute on (the Workers finish their values nearly together,
    // so results come in pairs). Traced, a sweep of 8 values on 2 Workers kept the main thread
    // busy about 270 ms of its 1.5 s and painted 30 times when each result was drawn at once;
    // 12–14 paints now.
    state.timer = setInterval(() => {
      status.textContent = text(last);
      progress.value = last;
      if (state.stale) rebuild();
    }, SWEEP_SHOW_MS);
    state.running = pool.run(plan.jobs, {
      onProgress: (f) => {
        last = f;
      },
      onResult: (i, report, ms) => {
        state.results[i] = { report, ms };
        state.stale = true;
      },
      onError: (i, e) => {
        state.results[i] = { error: e.message, ms: 0 };
        error.textContent = `${plan.key} = ${plan.values[i]}: ${e.message}`;
        state.stale = true;
      },
    });
    // The empty chart and table after the runs are given out: the Workers need not wait for them.
    rebuild();
    state.running.promise.then(() => {
      if (!state.running) return;
      state.ms = performance.now() - t0;
      const failed = state.results.filter((r) => r?.error).length;
      progress.value = 1;
      finish(`Sweep done: ${plan.values.length} values in ${(state.ms / 1000).toFixed(1)} s${failed ? `, ${failed} failed` : ""}.`);
    });
  });
  cancel.addEventListener("click", () => {
    if (!state.running) return;
    state.running.cancel();
    progress.value = 0;
    finish("Sweep cancelled; the values computed so far are shown.");
  });
  box.dataset.sweep = "idle";
  return { view, state, refresh: setUnits, warm: () => pool.warm() };
}
