// The main thread's wasm instance (validation, drawing, CSV, the cost estimate), behind one module so
// that it can be replaced: a WebAssembly trap (a Rust panic, or out of memory: "RuntimeError:
// unreachable") leaves an instance unusable (its state is whatever the trap left), so on a trap this
// module throws a WasmTrap with a message a person understands, instantiates the compiled module
// afresh (a new copy of the generated bindings, so nothing of the old instance is shared), and tells
// its listeners, which redraw. Until then calls throw WasmTrap("… is restarting").
//
//   await load(module);              // once, with the page's compiled WebAssembly.Module
//   drawChart(…), validate(…), …     // as the generated bindings (www/pkg/rollnoise.js)
//   chartReport(kind, report)        // the instance's reading of a report object, kept for reuse
//   onRestart((info) => …);          // after a replacement instance is ready
//
// The Workers have their own instances (www/worker.js); runner.js replaces a Worker that trapped.

const PKG = new URL("./pkg/rollnoise.js", import.meta.url);

/** The functions of the current instance (a plain object, so that tests can stand in for one). */
export const current = { api: null, generation: 0, restarting: null, traps: 0 };
const listeners = [];
let compiled = null;

/** Whether `e` is a WebAssembly trap (or the refusal of an instance a trap left busy). */
export function isTrap(e) {
  if (e instanceof WebAssembly.RuntimeError) return true;
  const text = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
  return /RuntimeError|unreachable|memory access out of bounds/.test(text);
}

/** A trap of the page's instance, with the message to show. */
export class WasmTrap extends Error {
  constructor(message, cause) {
    super(message);
    this.name = "WasmTrap";
    this.cause = cause;
  }
}

async function instantiate() {
  const generation = current.generation + 1;
  // A new URL is a new module record: fresh bindings around a fresh instance.
  const ns = await import(generation === 1 ? PKG.href : `${PKG.href}?instance=${generation}`);
  await ns.default({ module_or_path: compiled });
  current.api = { ...ns };
  current.generation = generation;
}

/** Instantiate the page's wasm from the compiled `module` (once, at start). */
export async function load(module) {
  compiled = module;
  await instantiate();
}

/** Call `fn(info)` whenever a replacement instance is ready ({generation, traps}). */
export function onRestart(fn) {
  listeners.push(fn);
}

function restart() {
  if (current.restarting) return current.restarting;
  current.api = null;
  current.restarting = instantiate()
    .then(() => {
      current.restarting = null;
      for (const fn of listeners) fn({ generation: current.generation, traps: current.traps });
    })
    .catch((e) => {
      current.restarting = null;
      throw e;
    });
  current.restarting.catch(() => {}); // reported by the next call
  return current.restarting;
}

function call(name, args) {
  const api = current.api;
  if (!api) {
    const e = new WasmTrap("the page's WebAssembly module is restarting after an internal error; try again in a moment");
    e.restarting = true;
    throw e;
  }
  if (typeof api[name] !== "function") throw new Error(`the wasm module has no function ${name} (rebuild www/pkg)`);
  try {
    return api[name](...args);
  } catch (e) {
    if (!isTrap(e)) throw e;
    current.traps++;
    restart();
    const detail = e instanceof Error ? e.message : String(e);
    throw new WasmTrap(
      `the page's WebAssembly module stopped (it ran out of memory or hit an internal error: ${detail}); ` +
        "it has been restarted and the charts are drawn again",
      e,
    );
  }
}

/** Whether the current instance offers `name` (e.g. costEstimate, which older builds lack). */
export const has = (name) => typeof current.api?.[name] === "function";

export const defaults = (...a) => call("defaults", a);
export const validate = (...a) => call("validate", a);
export const chartNames = (...a) => call("chartNames", a);
export const drawChart = (...a) => call("drawChart", a);
export const chartCsv = (...a) => call("chartCsv", a);
export const chartSeries = (...a) => call("chartSeries", a);
export const drawReportChart = (...a) => call("drawReportChart", a);
export const drawReportChartWithReference = (...a) => call("drawReportChartWithReference", a);
export const reportChartCsv = (...a) => call("reportChartCsv", a);
export const reportChartSeries = (...a) => call("reportChartSeries", a);
export const drawLineChart = (...a) => call("drawLineChart", a);
export const lineChartCsv = (...a) => call("lineChartCsv", a);
export const checkReport = (...a) => call("checkReport", a);
export const wheelReport = (...a) => call("wheelReport", a);
export const deflectionTable = (...a) => call("deflectionTable", a);
export const sweepRange = (...a) => call("sweepRange", a);
export const costEstimate = (...a) => call("costEstimate", a);
export const partsToRecompute = (...a) => call("partsToRecompute", a);
export const importRoughness = (...a) => call("importRoughness", a);

// ---- Reports read once ----------------------------------------------------------------------------
// A simulation report holds about 10⁵ numbers, and reading them from a JS object into the wasm took
// most of a chart's drawing time: each chart of a tab, and each reference curve, read the whole
// report again. The page treats a report object as a value (it never changes one: a new run is a
// new object, and the charts already compare reports by identity), so the wasm's reading of it
// (a ChartReport) is kept, per object and instance, for the most recent READ_REPORTS reports; an
// older one is freed.
const READ_REPORTS = 16;
const readReports = new Map(); // report object → {kind, generation, handle}, least recently used first

/** The current instance's ChartReport of `report` (a report object of `kind`), read once. */
export function chartReport(kind, report) {
  const got = readReports.get(report);
  if (got) {
    readReports.delete(report);
    if (got.kind === kind && got.generation === current.generation) {
      readReports.set(report, got);
      return got.handle;
    }
    if (got.generation === current.generation) got.handle.free();
  }
  const handle = call("chartReport", [kind, report]);
  readReports.set(report, { kind, generation: current.generation, handle });
  while (readReports.size > READ_REPORTS) {
    const [oldest, entry] = readReports.entries().next().value;
    readReports.delete(oldest);
    if (entry.generation === current.generation) entry.handle.free();
  }
  return handle;
}
