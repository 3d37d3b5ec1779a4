// The page's state: one object that every part of the page reads (and tests read through
// window.rollnoise), its transitions when a run starts, completes, fails or is imported, the log of
// when the page's Worker was busy, the long main-thread tasks, and the page's long-lived objects.
// No DOM and no wasm here.
//
// `current` is the last completed run {params, track, wheel, simulation, listening, timings, presets,
// roughness_import} (the last two: what io.js exports beside the reports; `listening`, the run's
// signals to play, is never exported), `previous` the
// one before (drawn faintly), `pending` the parts of a run in progress (drawn as they arrive).

export const state = {
  status: "loading", // loading | ready | running | done | invalid | failed | cancelled | held
  defaults: null,
  current: null,
  previous: null,
  pending: null,
  showReference: true,
  baseline: null, // a completed run the user pinned to compare with (instead of the previous run)
  baselinePinnedAt: null, // when (a Date)
  fig7: null, // {chart, caption, params}
  job: null, // "run" | "fig7" while the page's Worker is busy
  runs: 0, // completed runs
  timings: {}, // page-side: main_wasm_load_ms, worker_wasm_load_ms, kernel_parts_ms, kernel_workers, track_ms, simulation_ms, draw_ms, run_ms, …
  listeningPending: false, // the current run's signals to listen to are on their way (run.js)
  drawLog: [], // {chart, ms, at (performance.now() when it was drawn)} of every drawing
  longTasks: [], // main-thread tasks > 50 ms while a run goes on: {start, duration, during}
};

/** The page's long-lived objects, set once at start (main.js): the compiled wasm, the Runner, … */
export const page = {
  module: null, // the WebAssembly.Module (the Workers get it)
  runner: null, // runner.js Runner: the page's compute Worker
  views: [], // charts.js ChartViews, in tab order
  scheduler: null, // charts.js Scheduler of `views`
  sweep: null, // sweep.js, if a tab has the sweep
  roughnessFile: null, // roughfile.js's {load(name, text, unit)} of the roughness file field
  animation: null, // animation.js's controller of the rolling animation
};

/** When the page's Worker was busy: [{name, start, end}] (performance.now(); end null while busy). */
export const jobLog = [];

/** The page's Worker is busy with `name` ("run", "fig7"), or no longer busy (null). */
export function setJob(name) {
  const now = performance.now();
  const last = jobLog.at(-1);
  if (last && last.end === null) last.end = now;
  state.job = name;
  if (name) jobLog.push({ name, start: now, end: null });
}

// ---- Transitions ---------------------------------------------------------------------------------
/** A run of `parts` (of PARTS) for `params` starts. */
export function beginRun(params, parts) {
  setJob("run");
  state.pending = { params, parts };
}

/**
 * The pending run completed: it becomes `current` (parts it did not compute are kept from the run
 * before), the run before becomes `previous`, and the page-side timings are updated. `timings` are
 * the Worker's; `runMs` the page's wall clock. Returns the parts that were computed.
 */
export function completeRun(params, timings, runMs, { presets = [], roughness_import = null } = {}) {
  const p = state.pending;
  const cur = state.current;
  state.previous = cur;
  state.current = {
    params,
    track: p.track ?? cur.track,
    wheel: p.wheel ?? cur.wheel,
    simulation: p.simulation,
    // The run's signals to listen to (listen.js; not exported): null if the Worker sent none.
    listening: p.listening ?? null,
    timings: { ...timings, run_ms: runMs, parts: p.parts },
    presets,
    roughness_import,
  };
  state.pending = null;
  setJob(null);
  state.runs++;
  Object.assign(state.timings, {
    worker_wasm_load_ms: timings.wasm_load_ms || state.timings.worker_wasm_load_ms,
    track_ms: timings.track_ms ?? 0,
    kernel_workers: timings.kernel_workers ?? 0,
    kernel_parts_ms: timings.kernel_parts_ms ?? 0,
    wheel_ms: timings.wheel_ms ?? 0,
    simulation_ms: timings.simulation_ms,
    compute_ms: timings.compute_ms,
    run_ms: runMs,
    simulation_stages_s: state.current.simulation.timings_s,
    track_stages_s: p.track?.timings_s ?? null,
  });
  return p.parts;
}

/** The pending run failed or was cancelled: its parts are dropped, `current` stays. */
export function dropRun() {
  state.pending = null;
  setJob(null);
}

/** An imported run (every part checked) becomes `current`; the one before becomes `previous`. */
export function adoptRun(params, { track, wheel, simulation, timings, presets, roughness_import }) {
  state.previous = state.current;
  state.current = {
    params, track, wheel, simulation,
    listening: null, // a file holds no signals: re-run to listen
    timings: timings && typeof timings === "object" ? timings : {},
    presets: Array.isArray(presets) ? presets : [],
    roughness_import: roughness_import && typeof roughness_import === "object" ? roughness_import : null,
  };
}

/** Pin the current run as the baseline that later runs are compared with (null: unpin). */
export function pinBaseline(run = state.current, at = new Date()) {
  state.baseline = run ?? null;
  state.baselinePinnedAt = run ? at : null;
}

// ---- Long tasks while a run goes on (for the test and the curious) ---------------------------------
/**
 * The job a long task belongs to: the first job of `log` it overlapped by 50 ms or more (the observer
 * reports a task later, so state.job alone would blame the start-up task on the first run), else
 * "sweep" if a sweep is `sweeping`, else null.
 */
export function jobOfTask({ startTime, duration }, log = jobLog, sweeping = false) {
  const end = startTime + duration;
  const job = log.find((j) => Math.min(end, j.end ?? Infinity) - Math.max(startTime, j.start) >= 50);
  return job?.name ?? (sweeping ? "sweep" : null);
}

/** Record main-thread tasks over 50 ms in state.longTasks, each with the job it blocked. */
export function watchLongTasks() {
  if (!("PerformanceObserver" in globalThis) || !PerformanceObserver.supportedEntryTypes?.includes("longtask")) return;
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) {
      state.longTasks.push({ start: e.startTime, duration: e.duration, during: jobOfTask(e, jobLog, !!page.sweep?.state.running) });
    }
  }).observe({ type: "longtask" });
}
