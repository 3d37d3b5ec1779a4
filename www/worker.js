// A compute Worker: its own instance of the wasm module, driven by the messages of protocol.js.
// Started by runner.js as `new Worker(new URL("./worker.js", import.meta.url), {type: "module"})`.
// It computes only; drawing needs `window` (plotters-canvas) and happens on the main thread.

import init, { Workspace, validate, wheelReport } from "./pkg/rollnoise.js";
import * as msg from "./protocol.js";

let ready = null; // Promise of the loaded wasm
let loadMs = 0; // time the load took, reported with the first run
let workspace = null; // this Worker's cache of rail kernels and ESD1 (a wasm Workspace)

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

async function handleRun({ id, params, parts, grid }) {
  postMessage(msg.progress(id, null, "loading wasm", 0));
  await (ready ?? load(new URL("./pkg/rollnoise_bg.wasm", import.meta.url)));
  const timings = { wasm_load_ms: loadMs };
  loadMs = 0;
  validate(params); // throws with the field name, unit and range
  const todo = msg.PARTS.filter((p) => parts.includes(p));
  const total = todo.reduce((s, p) => s + msg.PART_WEIGHTS[p], 0) || 1;
  let done = 0;
  const t0 = performance.now();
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
    postMessage(msg.part(id, part, result, ms));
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
