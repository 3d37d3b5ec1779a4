// A compute Worker: its own instance of the wasm module, driven by the messages of protocol.js.
// Started by runner.js as `new Worker(new URL("./worker.js", import.meta.url), {type: "module"})`.
// It computes only; drawing needs `window` (plotters-canvas) and happens on the main thread.

import init, { Workspace, movingKernelPart, movingKernelTail, validate, wheelReport } from "./pkg/rollnoise.js";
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

/** The computation of each part: (params, grid, progress) → report. */
const COMPUTE = {
  track: (params, grid, progress) => workspace.trackReport(params, grid.fmin_hz, grid.fmax_hz, grid.points, progress),
  wheel: (params) => wheelReport(params),
  simulation: (params, _grid, progress) => workspace.simulate(params, progress),
};

/** Ask a helper for the kernel part `start … end − 1` of `key`; resolves with a Float64Array or null. */
function askHelper(helper, key, start, end) {
  const rid = nextRid++;
  return new Promise((resolve) => {
    helper.pending.set(rid, resolve);
    helper.port.postMessage(msg.kernelPart(rid, key, start, end));
  });
}

/**
 * If this Worker has helpers and the run needs a new moving kernel, build it in parts: the load
 * positions split over the helpers and this Worker, which also computes the lag-0 tail
 * (src/track/moving.rs build_part, from_parts; the table put together is bit-identical to one built
 * here whole). A helper that has not answered when this Worker's share and a grace period are over
 * is not waited for (its part is computed here) and not asked again. Returns the number of Workers
 * that built the kernel (0: not built in parts).
 */
async function buildKernelInParts(params, report) {
  if (!helpers.length) return 0;
  const request = workspace.kernelRequest(params);
  if (!request) return 0;
  const ranges = msg.kernelShares(request.positions, helpers.length);
  const working = helpers.slice(0, ranges.length - 1);
  const asked = ranges.slice(1).map(([a, b], i) => askHelper(working[i], request.key, a, b));
  const t = performance.now();
  const stage = "moving impulse response (in parts)";
  report(stage, 0);
  const tail = movingKernelTail(request.key);
  const parts = [];
  if (ranges[0][1] > ranges[0][0]) parts.push(movingKernelPart(request.key, ranges[0][0], ranges[0][1], (_s, f) => report(stage, 0.6 * f)));
  report(stage, 0.6);
  const grace = Math.max(2000, 3 * (performance.now() - t));
  for (const [i, reply] of asked.entries()) {
    let timer;
    const timeout = new Promise((resolve) => (timer = setTimeout(() => resolve("late"), grace)));
    const part = await Promise.race([reply, timeout]);
    clearTimeout(timer);
    // A helper that did not answer in time is not asked again (it stopped, or is stuck).
    if (part === "late" && helpers.includes(working[i])) helpers.splice(helpers.indexOf(working[i]), 1);
    parts.push(part instanceof Float64Array ? part : movingKernelPart(request.key, ranges[i + 1][0], ranges[i + 1][1], null));
  }
  workspace.offerMovingKernel(request.key, parts, tail);
  return ranges.length;
}

async function handleRun({ id, params, parts, grid }) {
  postMessage(msg.progress(id, null, "loading wasm", 0));
  await (ready ?? load(WASM_URL));
  const timings = { wasm_load_ms: loadMs };
  loadMs = 0;
  validate(params); // throws with the field name, unit and range
  const todo = msg.PARTS.filter((p) => parts.includes(p));
  const total = todo.reduce((s, p) => s + msg.PART_WEIGHTS[p], 0) || 1;
  let done = 0;
  const t0 = performance.now();
  const kernelPart = todo.find((p) => p === "track" || p === "simulation");
  if (kernelPart) {
    const weight = msg.PART_WEIGHTS[kernelPart];
    const t = performance.now();
    try {
      timings.kernel_workers = await buildKernelInParts(params, (stage, fraction) =>
        postMessage(msg.progress(id, kernelPart, stage, (weight * Math.min(1, Math.max(0, fraction))) / total)),
      );
    } catch (e) {
      // A trap leaves this instance unusable; anything else only means the kernel is not built in
      // parts: the run builds it whole (and reports whatever is wrong with the run itself).
      if (fatal(e)) throw Object.assign(new Error(msg.messageOf(e)), { part: kernelPart, fatal: true, detail: null });
      timings.kernel_workers = 0;
    }
    if (timings.kernel_workers) timings.kernel_parts_ms = performance.now() - t;
  }
  for (const part of todo) {
    const weight = msg.PART_WEIGHTS[part];
    const report = (stage, fraction) =>
      postMessage(msg.progress(id, part, stage, (done + weight * Math.min(1, Math.max(0, fraction))) / total));
    report(part === "wheel" ? "wheel" : "starting", 0);
    const t = performance.now();
    let result;
    try {
      result = COMPUTE[part](params, grid, report);
    } catch (e) {
      throw Object.assign(new Error(msg.messageOf(e)), { part, fatal: fatal(e), detail: e?.detail ?? null });
    }
    const ms = performance.now() - t;
    timings[`${part}_ms`] = ms;
    // The simulation's signals to listen to travel beside the report (transferred), not in it.
    const listening = result?.listening ?? null;
    if (listening) delete result.listening;
    postMessage(msg.part(id, part, result, ms, listening), msg.listeningBuffers(listening));
    done += weight;
  }
  timings.compute_ms = performance.now() - t0;
  postMessage(msg.done(id, timings));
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
      resolve?.(e.data?.part instanceof Float64Array ? e.data.part : null);
    };
    helpers.push(helper);
    return;
  }
  if (m?.type === "serve") {
    // This Worker is a helper: build the kernel parts asked on the port, one after another.
    let serving = Promise.resolve();
    m.port.onmessage = (e) => {
      const ask = e.data;
      serving = serving.then(async () => {
        try {
          await (ready ?? load(WASM_URL));
          const part = movingKernelPart(ask.key, ask.start, ask.end, null);
          m.port.postMessage(msg.kernelPartDone(ask.rid, part), [part.buffer]);
        } catch (err) {
          m.port.postMessage(msg.kernelPartDone(ask.rid, null, msg.messageOf(err)));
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
