// The one message protocol between the page (www/main.js, www/runner.js) and a compute Worker
// (www/worker.js). Every message is a plain object with a `type`.
//
// main → worker
//   {type: "init", module}
//       module: the WebAssembly.Module that the page compiled once (www/pkg/rollnoise_bg.wasm).
//               Sent first, so that a new Worker (after Cancel, or in a sweep) instantiates it without
//               fetching or compiling the wasm again. Without it the worker fetches the file itself.
//   {type: "run", id, params, parts, grid, listening, progress_ms}
//       id:     a number chosen by the page, increasing; every reply carries it back.
//       params: a complete parameter object in SI units, keys as in src/params.rs
//               (e.g. params.support.pad_stiffness_n_m in N/m). The worker validates it again.
//       parts:  which reports to compute, in this order, a subset of PARTS:
//               "track"      → wasm trackReport(params, grid.fmin_hz, grid.fmax_hz, grid.points)
//               "wheel"      → wasm wheelReport(params)
//               "simulation" → wasm simulate(params, progress, false), its signals after "done"
//               The wasm instance caches the track tables and ESD1, so a run that changes only
//               roughness or wheel parameters is cheap even when "simulation" is asked for again.
//       grid:   {fmin_hz, fmax_hz, points} of the track report (TRACK_GRID).
//       listening: false to skip the simulation's signals to play (a sweep's runs); else true: they
//               follow "done" in a "listening" message.
//       progress_ms: null, or the least time between two "progress" messages of the run, for runs
//               whose progress the page shows only in sum (a sweep's): each message is a task on
//               the page's main thread, which shares the cores with the Workers. With null a new
//               stage is posted at once and progress within a stage at most every
//               PROGRESS_POST_MS (progressDue).
//
// worker → main, for one run, in this order (except that "track" comes from the helper Worker, at
// any time before "done", when a helper computed it):
//   {type: "progress", id, part, stage, fraction}   zero or more times
//       part: the part being computed; stage: the wasm's stage text ("moving impulse response", …);
//       fraction: 0 … 1 of the whole run (the parts weighted by PART_WEIGHTS).
//   {type: "part", id, part, report, ms, done}      once per part, as soon as it is computed
//       report: the wasm report object (TrackReport, WheelReport or SimulationReport; SI units);
//       ms: its compute time in the worker (wall clock);
//       done: null, or, on the compute Worker's last part, the run's `timings` as "done" below:
//             the run ends with this message and no "done" follows, unless they say
//             track_on_helper (below). (One message, not two: the page's main thread serves its
//             rendering before its next message, so a separate "done" after a part that is drawn
//             came a frame or more later.)
//   then, unless the last part carried `done` without track_on_helper, exactly one of
//   {type: "done", id, timings}
//       timings: {wasm_load_ms, track_ms, wheel_ms, simulation_ms, compute_ms}
//                (wasm_load_ms is 0 once the worker's wasm is loaded; *_ms of skipped parts absent).
//   after the run's end ("done", or the part that carried it), for a run with "simulation" and
//   listening true:
//   {type: "listening", id, listening}
//       listening: the run's sound as signals to play (wasm Workspace.listening, docs/theory.md
//               §7.7: {sample_rate_hz, duration_s, band_lo_hz, band_hi_hz, played_nominal_hz,
//               calibration_level_db, calibration_rms, signals: {time, freq, local, smooth:
//               {samples: Float32Array (transferred), mean_square_w, lw_played_db,
//               lw_report_db}}} or {error}). Computed after the report is sent, so that the page
//               shows the run first; kept beside the report, never in it, so exports do not carry
//               the samples.
//   {type: "error", id, part, message, fatal, detail}
//       part: the part that failed (or null before any part, e.g. invalid parameters);
//       fatal: true if the wasm instance trapped (a Rust panic or out of memory: a
//              WebAssembly.RuntimeError such as "unreachable"), or refused the run as "busy: …"
//              (runs are sequential, so only a cache that a trap left borrowed does that); the page
//              then replaces the Worker at once, whose wasm state is lost;
//       message: the text of the wasm Error. For invalid parameters it names the dotted key, its
//                unit and the allowed range ("support.pad_stiffness_n_m = -1 N/m is out of range:
//                allowed 1e7 … 1e10 N/m"); for a failed simulation it says what failed
//                (non-convergence, loss of contact for the whole run, bad roughness).
//       detail:  for invalid parameters, the structured description of src/schema.rs ErrorDetail
//                {field, label, unit, allowed, message, si_message} (message and allowed in the
//                form's units: "Pad stiffness K_p = -1 MN/m is out of range: allowed 10 … 10000
//                MN/m"); null otherwise.
//
// Kernel helpers (runner.js connects each compute Worker to the page's helper Workers):
//   main → compute worker   {type: "helper", port}   a MessagePort to one helper Worker
//   main → helper worker    {type: "serve", port}    the other end: serve kernel parts on it
//   compute → helper (port) {type: "kernel-part", rid, key, start, end}
//       key: the `key` of wasm Workspace.kernelRequest(params); start, end: the units of work
//            start … end − 1 of the moving kernel to build (frequency blocks, then blocks of its
//            lag-0 tail: wasm movingKernelPart).
//   helper → compute (port) {type: "kernel-part-done", rid, part, message}
//       part: the Float64Array for wasm Workspace.offerMovingKernel (transferred), or null with
//             message saying why (the compute Worker then builds that part itself).
//   compute → helper (port) {type: "stationary-part", rid, key, start, end}
//       key: the `key` of wasm Workspace.stationaryRequest(params) (asked once the moving kernel is
//            offered); start, end: the frequencies start … end − 1 of its grid to build (wasm
//            stationaryKernelPart). The reply is a "kernel-part-done" as above, its part for wasm
//            Workspace.offerStationaryKernel.
//   compute → helper (port) {type: "esd1-part", rid, key, first, stride}
//       key: the `key` of wasm Workspace.esd1Request(params) (asked with the stationary part);
//            first, stride: the frequencies first, first + stride, … of its grid to build (wasm
//            esd1Part). The reply is a "kernel-part-done" as above, its part for wasm
//            Workspace.offerEsd1.
//   compute → helper (port) {type: "track-report", rid, id, key, parts, stationary, params, grid}
//       After a kernel built in parts, for a run that asks for both "track" and "simulation": the
//       run's id, the kernel (its parts, transferred), its stationary kernel ({key, parts} or null)
//       and the track part's arguments. The helper puts the kernels together on its own instance
//       (bit-identical) and computes the track report while the compute Worker computes "wheel"
//       and "simulation", and posts it to the page itself, as the run's "part" message above (the
//       page takes it as it takes the compute Worker's: runner.js), so that the track's charts are
//       drawn while the simulation is still computing.
//   helper → compute (port) {type: "track-report-done", rid, ok, ms, message}
//       ok: the helper posted the track part to the page; else message says why (the compute
//           Worker then computes it itself, as it does if the helper has not answered in time).
//       The compute Worker's last part then carries `done` timings that say track_on_helper: true
//       (the page ends the run when the helper's part is here too), and a "done" follows once the
//       helper has answered: with its track_ms, or, if the compute Worker computed the track part
//       itself after all, after that part and without track_on_helper.
//   A compute Worker with helpers builds a new moving kernel in parts before the run's first
//   track or simulation part, then its stationary kernel and the track's ESD1 table; its `done`
//   timings then carry kernel_workers (Workers that built it) and kernel_parts_ms (all three). The
//   result is bit-identical to one Worker's.
//
// A worker handles runs one after another. To stop a run at once the page terminates the Worker
// (wasm cannot be interrupted) and starts a fresh one; the fresh one's cache is empty.
// The page also listens to the Worker's `error` (crash, out of memory, script failed to load) and
// `messageerror` events: both end the run with a message and the Worker is replaced.

/** The parts a run can compute, in the order they are computed. */
export const PARTS = Object.freeze(["track", "wheel", "simulation"]);

/** Share of the progress bar per part (rough relative cost of a cold default run). */
export const PART_WEIGHTS = Object.freeze({ track: 0.5, wheel: 0.02, simulation: 0.48 });

/** The frequency grid of the track report (Hz, log-spaced). */
export const TRACK_GRID = Object.freeze({ fmin_hz: 20, fmax_hz: 5000, points: 400 });

export const init = (module) => ({ type: "init", module });
/** How often a run's progress is posted at most (ms), within a stage: the page shows it ten times a second. */
export const PROGRESS_POST_MS = 40;

/**
 * Whether a Worker posts a progress message for `stage` at time `now` (ms), the last one posted
 * being `last` = {stage, at}: with `everyMs` (a run's `progress_ms`) if that long has passed since
 * the last one, whatever the stage; else if the stage is new or PROGRESS_POST_MS have passed.
 */
export const progressDue = (last, stage, now, everyMs = null) =>
  everyMs !== null ? now - last.at >= everyMs : stage !== last.stage || now - last.at >= PROGRESS_POST_MS;

export const run = (id, params, parts, grid = TRACK_GRID, listening = true, progressMs = null) => ({ type: "run", id, params, parts, grid, listening, progress_ms: progressMs });
export const progress = (id, part, stage, fraction) => ({ type: "progress", id, part, stage, fraction });
export const part = (id, name, report, ms, done = null) => ({ type: "part", id, part: name, report, ms, done });
export const listening = (id, signals) => ({ type: "listening", id, listening: signals });
/** The transferable buffers of a simulation's `listening` signals (www/listen.js), for postMessage. */
export const listeningBuffers = (listening) =>
  Object.values(listening?.signals ?? {}).map((s) => s?.samples?.buffer).filter((b) => b instanceof ArrayBuffer);
export const done = (id, timings) => ({ type: "done", id, timings });
export const kernelPart = (rid, key, start, end) => ({ type: "kernel-part", rid, key, start, end });
export const kernelPartDone = (rid, part, message = null) => ({ type: "kernel-part-done", rid, part, message });
export const trackReport = (rid, id, key, parts, stationary, params, grid) => ({ type: "track-report", rid, id, key, parts, stationary, params, grid });
export const stationaryPart = (rid, key, start, end) => ({ type: "stationary-part", rid, key, start, end });
export const esd1Part = (rid, key, first, stride) => ({ type: "esd1-part", rid, key, first, stride });
/**
 * Units `0 … n − 1` handed out to `k` Workers as they ask (www/worker.js shareUnits): Worker i starts
 * on the i-th of the even shares and gets its units in order; when its share is used up it gets the
 * last unit not yet handed out of the share with the most left. `take(i)` gives the unit, or null
 * when every unit is out. `workers` is the number of shares (at most n).
 */
export function unitQueue(n, k) {
  const runs = evenShares(n, k).map(([next, end]) => ({ next, end }));
  const left = (r) => r.end - r.next;
  return {
    workers: runs.length,
    take(i) {
      if (left(runs[i]) > 0) return runs[i].next++;
      const most = runs.reduce((a, r) => (left(r) > left(a) ? r : a), runs[i]);
      return left(most) > 0 ? --most.end : null;
    },
  };
}

/** `0 … n − 1` cut into `k` contiguous [start, end) shares of nearly equal length, none empty. */
export function evenShares(n, k) {
  const m = Math.max(1, Math.min(k, n));
  return Array.from({ length: m }, (_, i) => [Math.floor((i * n) / m), Math.floor(((i + 1) * n) / m)]);
}
export const trackReportDone = (rid, ok, ms, message = null) => ({ type: "track-report-done", rid, ok, ms, message });
export const error = (id, part, message, fatal = false, detail = null) => ({ type: "error", id, part, message: String(message), fatal, detail });

/** The message of a thrown value (wasm throws JS Errors; be lenient about anything else). */
export const messageOf = (e) => (e instanceof Error ? e.message : String(e));
