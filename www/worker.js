// A compute Worker: its own instance of the wasm module, driven by the messages of protocol.js.
// Started by runner.js as `new Worker(new URL("./worker.js", import.meta.url), {type: "module"})`.
// It computes only; drawing needs `window` (plotters-canvas) and happens on the main thread.

import init, { Workspace, esd1Part, movingKernelPart, stationaryKernelPart, validate, wheelReport } from "./pkg/rollnoise.js";
import * as msg from "./protocol.js";

let ready = null; // Promise of the loaded wasm
let loadMs = 0; // time the load took, reported with the first run
let workspace = null; // this Worker's cache of rail kernels and ESD1 (a wasm Workspace)
const helpers = []; // {port, pending: Map(rid → {resolve})}: Workers that build kernel parts for this one
let nextRid = 1;

const WASM_URL = new URL("./pkg/rollnoise_bg.wasm", import.meta.url);

function load(moduleOrPath) {
  const t = performance.now();
  ready = init({ module_or_path: moduleOrPath }).then(() => {
    loadMs = performance.now() - t;
    workspace = new Workspace();
  });
  ready.catch(() => {
    ready = null; // retry on the next run
  });
  return ready;
}

/**
 * Whether `e` left this Worker's wasm instance unusable: a trap (a Rust panic or out of memory, a
 * WebAssembly.RuntimeError such as "unreachable"), or "busy" (runs here are sequential, so only a
 * cache that a trap left borrowed refuses a run). The page then replaces the Worker.
 */
const fatal = (e) =>
  e instanceof WebAssembly.RuntimeError || /RuntimeError|unreachable|memory access out of bounds|^busy:/.test(msg.messageOf(e));

/**
 * The computation of each part: (params, grid, progress) → report. The simulation's signals to
 * listen to come after the run's `done` (handleRun), so that the page shows the report first.
 */
const COMPUTE = {
  track: (params, grid, progress) => workspace.trackReport(params, grid.fmin_hz, grid.fmax_hz, grid.points, progress),
  wheel: (params) => wheelReport(params),
  simulation: (params, _grid, progress) => workspace.simulate(params, progress, false),
};

/** Send `message(rid)` to a helper; resolves with its reply (protocol.js), or null if it had none. */
function askHelper(helper, message, transfer = []) {
  const rid = nextRid++;
  return new Promise((resolve) => {
    helper.pending.set(rid, resolve);
    helper.port.postMessage(message(rid), transfer);
  });
}

/** Wait for `reply` at most `ms`; resolves with the reply or "late". */
async function within(reply, ms) {
  let timer;
  const timeout = new Promise((resolve) => (timer = setTimeout(() => resolve("late"), ms)));
  try {
    return await Promise.race([reply, timeout]);
  } finally {
    clearTimeout(timer);
  }
}

/** Stop asking `helper` (it did not answer in time: it stopped, or is stuck). */
function dropHelper(helper) {
  if (helpers.includes(helper)) helpers.splice(helpers.indexOf(helper), 1);
}

/**
 * If this Worker has helpers and the run needs a new moving kernel, build it in parts: its units of
 * work (frequency blocks, then blocks of its lag-0 tail) shared out over the helpers and this
 * Worker as they go (shareUnits; src/track/moving.rs KernelUnits, build_part, from_parts: the table
 * put together is bit-identical to one built here whole). Then its stationary kernel where it is
 * oversampled (on the kernel's own grid the wasm takes it from the kernel's point receptances), in
 * parts over its frequencies split evenly, and the track's ESD1 table, its frequencies interleaved.
 * A helper that has not answered when this Worker's work and a grace period are over is not waited
 * for (its part is computed here) and not asked again. Returns null if the kernel was not built in
 * parts, else {workers (that built it), key, parts, helper (one that answered), stationary ({key,
 * parts} or null)}.
 */
async function buildKernelInParts(params, report) {
  if (!helpers.length) return null;
  const request = workspace.kernelRequest(params);
  if (!request) return null;
  const working = helpers.slice(0, Math.max(0, request.units - 1));
  const stage = "moving impulse response (in parts)";
  report(stage, 0);
  const moving = await shareUnits(request.key, request.units, working, (f) => report(stage, 0.8 * f));
  report(stage, 0.8);
  const grace = moving.grace;
  workspace.offerMovingKernel(request.key, moving.parts);
  const kernel = { workers: moving.workers, key: request.key, parts: moving.parts, helper: moving.answered, stationary: null };
  // Then its stationary kernel if it is oversampled (stationaryRequest is null on the kernel's own
  // grid), split over its frequencies among the helpers still here (src/track/moving.rs
  // build_stationary_part; bit-identical to one built whole), and the
  // track's ESD1 table, its frequencies interleaved (src/track/energy.rs Esd1Table::build_part;
  // each frequency's numbers are computed alone, so the table is the one built whole). A helper
  // is asked for both at once, so that it goes on from one to the other.
  const srequest = workspace.stationaryRequest(params);
  const erequest = workspace.esd1Request(params);
  const sworking = working.filter((h) => helpers.includes(h));
  if ((srequest || erequest) && sworking.length) {
    const k = sworking.length + 1;
    const sranges = srequest ? msg.evenShares(srequest.frequencies, k) : [];
    const sasked = sranges.slice(1).map(([a, b], i) => askHelper(sworking[i], (rid) => msg.stationaryPart(rid, srequest.key, a, b)));
    const easked = erequest ? sworking.map((h, i) => askHelper(h, (rid) => msg.esd1Part(rid, erequest.key, i + 1, k))) : [];
    if (srequest) {
      report("causal stationary receptance (in parts)", 0.9);
      const sparts = await allShares(sasked, sworking, grace, (i) => stationaryKernelPart(srequest.key, sranges[i][0], sranges[i][1]));
      workspace.offerStationaryKernel(srequest.key, sparts);
      kernel.stationary = { key: srequest.key, parts: sparts };
    }
    if (erequest) {
      report("ESD1 (in parts)", 0.95);
      workspace.offerEsd1(erequest.key, await allShares(easked, sworking, grace, (i) => esd1Part(erequest.key, i, k)));
    }
  }
  // The helper for the track report: one that answered and is still asked.
  if (!helpers.includes(kernel.helper)) kernel.helper = null;
  return kernel;
}

/** A promise that settles in a task of its own, after the messages already here (the helpers' replies). */
const nextTask = () =>
  new Promise((resolve) => {
    const channel = new MessageChannel();
    channel.port1.onmessage = () => {
      channel.port1.close();
      resolve();
    };
    channel.port2.postMessage(null);
  });

/**
 * The moving kernel's units of work 0 … n − 1 built one unit a call by this Worker and the helpers
 * `working`. Each starts on an even, contiguous share of its own and builds it in order (the wasm
 * carries the phase recurrences on from one unit to the next, so a share costs what one part of it
 * would). One that runs out takes the last unit not yet begun of the share with the most left: the
 * two cores are shared with the page and the browser, and in five pad changes on two Workers the
 * even shares took 385/475, 361/389, 276/467, 365/337 and 301/249 ms. A helper has two units asked
 * of it at a time, so that it never waits for this Worker, which reads replies only between its own
 * units. A unit a helper fails is built here and the helper is not asked again. At the end, a
 * helper that has not answered within the grace period (three times this Worker's own building, at
 * least 2 s) is dropped and its units are built here. `onProgress(fraction)` as units come in.
 * Returns {parts (in any order), answered (the first helper that gave a part), workers, grace}.
 */
async function shareUnits(key, n, working, onProgress) {
  const queue = msg.unitQueue(n, working.length + 1); // Worker 0 is this one, i ≥ 1 working[i − 1]
  const parts = [];
  const here = []; // units a helper failed or did not answer: built here
  const pending = []; // {helper, unit, reply}
  const stopped = new Set();
  let answered = null;
  const got = () => onProgress(parts.length / n);
  const feed = (i) => {
    const helper = working[i - 1];
    while (!stopped.has(helper) && pending.filter((p) => p.helper === helper).length < 2) {
      const unit = queue.take(i);
      if (unit === null) return;
      const entry = { helper, unit };
      entry.reply = askHelper(helper, (rid) => msg.kernelPart(rid, key, unit, unit + 1)).then((reply) => {
        if (!pending.includes(entry)) return; // given up on (late): built here already
        pending.splice(pending.indexOf(entry), 1);
        if (reply?.part instanceof Float64Array) {
          parts.push(reply.part);
          answered ??= helper;
          got();
          feed(i);
        } else {
          stopped.add(helper);
          here.push(unit);
        }
      });
      pending.push(entry);
    }
  };
  for (let i = 1; i < queue.workers; i++) feed(i);
  const t = performance.now();
  for (let unit = here.pop() ?? queue.take(0); unit !== null; unit = here.pop() ?? queue.take(0)) {
    parts.push(movingKernelPart(key, unit, unit + 1, null));
    got();
    await nextTask();
  }
  const grace = Math.max(2000, 3 * (performance.now() - t));
  while (pending.length) {
    const first = pending[0];
    if ((await within(first.reply, grace)) !== "late") continue;
    dropHelper(first.helper);
    stopped.add(first.helper);
    for (const p of pending.filter((x) => x.helper === first.helper)) {
      pending.splice(pending.indexOf(p), 1);
      here.push(p.unit);
    }
  }
  for (const unit of here.splice(0)) {
    parts.push(movingKernelPart(key, unit, unit + 1, null));
    got();
  }
  return { parts, answered, workers: queue.workers, grace };
}

/**
 * All shares of a table split over this Worker and the helpers `working`: share 0 built here
 * (`build(0)`) first, then share i + 1 from the helper `working[i]` that was asked for it
 * (`asked[i]`, one reply each), waiting at most `grace` ms for each: a helper that failed builds
 * nothing, one that is late is not asked again; either way `build(i + 1)` builds its share here.
 * Returns the parts in share order.
 */
async function allShares(asked, working, grace, build) {
  const parts = [build(0)];
  for (const [i, reply] of asked.entries()) {
    const got = await within(reply, grace);
    if (got === "late") dropHelper(working[i]);
    const part = got?.part;
    parts.push(part instanceof Float64Array ? part : build(i + 1));
  }
  return parts;
}

/**
 * Ask `kernel.helper` for the track report of run `id`'s `params` on the kernel just built in parts
 * (sent to it, transferred: this Worker holds its own copy), so that it is computed while this
 * Worker computes the wheel and the simulation; the helper posts it to the page itself. Resolves
 * with the helper's reply (protocol.js `track-report-done`), or null.
 */
function trackOnHelper(kernel, id, params, grid) {
  const transfer = [...kernel.parts, ...(kernel.stationary?.parts ?? [])].map((p) => p.buffer);
  const ask = (rid) => msg.trackReport(rid, id, kernel.key, kernel.parts, kernel.stationary, params, grid);
  return askHelper(kernel.helper, ask, transfer);
}

/**
 * A run's progress poster: `(part, stage, fraction)` posts a progress message when protocol.js
 * `progressDue` says so (the wasm reports every few milliseconds, and each message is a task on the
 * page's main thread).
 */
function progressPoster(id, everyMs = null) {
  let last = { stage: null, at: -Infinity };
  return (part, stage, fraction) => {
    const now = performance.now();
    if (!msg.progressDue(last, stage, now, everyMs)) return;
    last = { stage, at: now };
    postMessage(msg.progress(id, part, stage, fraction));
  };
}

async function handleRun({ id, params, parts, grid, listening: withListening, progress_ms: progressMs = null }) {
  const progress = progressPoster(id, typeof progressMs === "number" && progressMs > 0 ? progressMs : null);
  progress(null, "loading wasm", 0);
  await (ready ?? load(WASM_URL));
  const timings = { wasm_load_ms: loadMs };
  loadMs = 0;
  validate(params); // throws with the field name, unit and range
  let todo = msg.PARTS.filter((p) => parts.includes(p));
  const total = todo.reduce((s, p) => s + msg.PART_WEIGHTS[p], 0) || 1;
  let done = 0;
  const t0 = performance.now();
  const kernelPart = todo.find((p) => p === "track" || p === "simulation");
  let kernel = null;
  if (kernelPart) {
    const weight = msg.PART_WEIGHTS[kernelPart];
    const t = performance.now();
    try {
      kernel = await buildKernelInParts(params, (stage, fraction) =>
        progress(kernelPart, stage, (weight * Math.min(1, Math.max(0, fraction))) / total),
      );
    } catch (e) {
      // A trap leaves this instance unusable; anything else only means the kernel is not built in
      // parts: the run builds it whole (and reports whatever is wrong with the run itself).
      if (fatal(e)) throw Object.assign(new Error(msg.messageOf(e)), { part: kernelPart, fatal: true, detail: null });
    }
    timings.kernel_workers = kernel?.workers ?? 0;
    if (kernel) timings.kernel_parts_ms = performance.now() - t;
  }
  // A new track with a simulation to run as well: a helper that built a part of the kernel
  // computes the track report from it meanwhile (the same bits as here: the same table, the same
  // code) and posts it to the page. If it fails, or has not answered in time, the report is
  // computed here.
  let trackAsked = null;
  if (kernel?.helper && todo.includes("track") && todo.includes("simulation")) {
    trackAsked = { reply: trackOnHelper(kernel, id, params, grid), helper: kernel.helper, t: performance.now() };
    todo = todo.filter((p) => p !== "track");
  }
  // `last`: the compute Worker's last part, whose message carries the run's timings (protocol.js);
  // with the track part on a helper, they say so (track_on_helper), and the run ends on the page
  // when that part is there too.
  const compute = (part, last) => {
    const weight = msg.PART_WEIGHTS[part];
    const report = (stage, fraction) =>
      progress(part, stage, (done + weight * Math.min(1, Math.max(0, fraction))) / total);
    const t = performance.now();
    report(part === "wheel" ? "wheel" : "starting", 0);
    let result;
    try {
      result = COMPUTE[part](params, grid, report);
    } catch (e) {
      throw Object.assign(new Error(msg.messageOf(e)), { part, fatal: fatal(e), detail: e?.detail ?? null });
    }
    timings[`${part}_ms`] = performance.now() - t;
    if (last) {
      timings.compute_ms = performance.now() - t0;
      if (trackAsked) timings.track_on_helper = true;
    }
    postMessage(msg.part(id, part, result, timings[`${part}_ms`], last ? { ...timings } : null));
    done += weight;
  };
  todo.forEach((part, i) => compute(part, i === todo.length - 1));
  if (trackAsked) {
    progress("track", "track report (on a helper Worker)", done / total);
    const got = await within(trackAsked.reply, Math.max(2000, 3 * (performance.now() - trackAsked.t)));
    if (got === "late") dropHelper(trackAsked.helper);
    if (got?.ok) {
      // The helper posted the track part to the page (the page waits for it before the run ends).
      timings.track_ms = got.ms;
    } else {
      delete timings.track_on_helper;
      compute("track", false);
    }
    // The run's end confirmed: from here the page waits for the helper's part only a little.
    timings.compute_ms = performance.now() - t0;
    postMessage(msg.done(id, timings));
  } else if (!todo.length) {
    timings.compute_ms = performance.now() - t0;
    postMessage(msg.done(id, timings));
  }
  // Then the simulation's signals to listen to, beside the report (transferred), never in it.
  if (withListening !== false && todo.includes("simulation")) {
    let listening;
    try {
      listening = workspace.listening(params);
    } catch (e) {
      listening = { error: msg.messageOf(e) };
    }
    postMessage(msg.listening(id, listening), msg.listeningBuffers(listening));
  }
}

// Runs are handled one after another, in the order they arrive.
let queue = Promise.resolve();
self.onmessage = (event) => {
  const m = event.data;
  if (m?.type === "init") {
    load(m.module);
    return;
  }
  if (m?.type === "helper") {
    // A port to a helper Worker: its replies settle the asks of buildKernelInParts.
    const helper = { port: m.port, pending: new Map() };
    m.port.onmessage = (e) => {
      const resolve = helper.pending.get(e.data?.rid);
      helper.pending.delete(e.data?.rid);
      resolve?.(e.data ?? null);
    };
    helpers.push(helper);
    return;
  }
  if (m?.type === "serve") {
    // This Worker is a helper: build the kernel parts and the track reports asked on the port, one
    // after another.
    let serving = Promise.resolve();
    m.port.onmessage = (e) => {
      const ask = e.data;
      serving = serving.then(async () => {
        try {
          await (ready ?? load(WASM_URL));
          if (ask?.type === "track-report") {
            const t = performance.now();
            workspace.offerMovingKernel(ask.key, ask.parts);
            if (ask.stationary) workspace.offerStationaryKernel(ask.stationary.key, ask.stationary.parts);
            const report = COMPUTE.track(ask.params, ask.grid, () => true);
            const ms = performance.now() - t;
            // To the page first, as the run's part; then the compute Worker learns it went.
            postMessage(msg.part(ask.id, "track", report, ms));
            m.port.postMessage(msg.trackReportDone(ask.rid, true, ms));
          } else {
            const part =
              ask?.type === "stationary-part"
                ? stationaryKernelPart(ask.key, ask.start, ask.end)
                : ask?.type === "esd1-part"
                  ? esd1Part(ask.key, ask.first, ask.stride)
                  : movingKernelPart(ask.key, ask.start, ask.end, null);
            m.port.postMessage(msg.kernelPartDone(ask.rid, part), [part.buffer]);
          }
        } catch (err) {
          if (ask?.type === "track-report") m.port.postMessage(msg.trackReportDone(ask.rid, false, 0, msg.messageOf(err)));
          else m.port.postMessage(msg.kernelPartDone(ask.rid, null, msg.messageOf(err)));
        }
      });
    };
    return;
  }
  if (m?.type !== "run") {
    postMessage(msg.error(m?.id ?? null, null, `worker: unknown message type ${JSON.stringify(m?.type)}`));
    return;
  }
  queue = queue.then(async () => {
    try {
      await handleRun(m);
    } catch (e) {
      postMessage(msg.error(m.id, e?.part ?? null, msg.messageOf(e), e?.fatal ?? fatal(e), e?.detail ?? null));
    }
  });
};
