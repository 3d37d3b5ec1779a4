// Unit tests of the page state (www/state.js: no DOM, no wasm): the job log, the transitions of a run
// (start, completion with parts reused from the run before, failure, import) and which job a long
// main-thread task is blamed on. Run: node --test tests/unit/

import { test, beforeEach } from "node:test";
import assert from "node:assert/strict";
import { state, page, jobLog, setJob, beginRun, completeRun, dropRun, adoptRun, jobOfTask } from "../../www/state.js";

const reset = () => {
  Object.assign(state, { status: "ready", current: null, previous: null, pending: null, job: null, runs: 0, timings: {} });
  jobLog.length = 0;
};
beforeEach(reset);

const report = (name) => ({ name, timings_s: { [name]: 0.1 } });

test("the initial state and the page's objects", async () => {
  // A fresh copy of the module (the query makes it another module instance).
  const fresh = await import("../../www/state.js?fresh");
  assert.equal(fresh.state.status, "loading");
  assert.deepEqual([fresh.state.current, fresh.state.previous, fresh.state.pending, fresh.state.job], [null, null, null, null]);
  assert.equal(fresh.state.runs, 0);
  assert.equal(fresh.state.showReference, true);
  assert.deepEqual(Object.keys(fresh.page), ["module", "runner", "views", "scheduler", "sweep", "roughnessFile", "animation"]);
  assert.deepEqual(fresh.page.views, []);
  assert.notEqual(fresh.state, state);
  assert.ok(Array.isArray(page.views));
});

test("setJob logs when the Worker was busy, closing the open entry", () => {
  setJob("run");
  assert.equal(state.job, "run");
  assert.equal(jobLog.length, 1);
  assert.equal(jobLog[0].name, "run");
  assert.equal(jobLog[0].end, null, "open while busy");
  setJob(null);
  assert.equal(state.job, null);
  assert.equal(jobLog.length, 1, "no entry for idle");
  assert.ok(jobLog[0].end >= jobLog[0].start);
  const closed = jobLog[0].end;
  setJob(null);
  assert.equal(jobLog[0].end, closed, "a closed entry stays closed");
  setJob("fig7");
  setJob("run"); // straight from one job to the next
  assert.deepEqual(jobLog.map((j) => j.name), ["run", "fig7", "run"]);
  assert.notEqual(jobLog[1].end, null);
  assert.equal(jobLog[2].end, null);
});

test("a first run: every part computed, the timings kept", () => {
  const params = { speed_m_s: 30 };
  beginRun(params, ["track", "wheel", "simulation"]);
  assert.equal(state.job, "run");
  assert.deepEqual(state.pending, { params, parts: ["track", "wheel", "simulation"] });
  Object.assign(state.pending, { track: report("track"), wheel: report("wheel"), simulation: report("simulation") });
  const timings = { wasm_load_ms: 80, kernel_workers: 2, kernel_parts_ms: 300, track_ms: 500, wheel_ms: 5, simulation_ms: 700, compute_ms: 1205 };
  const parts = completeRun(params, timings, 1300);
  assert.deepEqual(parts, ["track", "wheel", "simulation"]);
  assert.equal(state.pending, null);
  assert.equal(state.job, null);
  assert.equal(state.runs, 1);
  assert.equal(state.previous, null);
  assert.deepEqual(state.current, {
    params,
    track: report("track"),
    wheel: report("wheel"),
    simulation: report("simulation"),
    listening: null,
    timings: { ...timings, run_ms: 1300, parts: ["track", "wheel", "simulation"] },
    presets: [],
    roughness_import: null,
  });
  assert.deepEqual(state.timings, {
    worker_wasm_load_ms: 80,
    kernel_workers: 2,
    kernel_parts_ms: 300,
    track_ms: 500,
    wheel_ms: 5,
    simulation_ms: 700,
    compute_ms: 1205,
    run_ms: 1300,
    simulation_stages_s: { simulation: 0.1 },
    track_stages_s: { track: 0.1 },
  });
});

test("a run of the simulation only reuses the track and wheel of the run before", () => {
  const first = { params: { a: 1 }, track: report("track"), wheel: report("wheel"), simulation: report("simulation"), timings: {} };
  state.current = first;
  state.timings = { worker_wasm_load_ms: 80, draw_ms: 12 };
  const params = { a: 2 };
  beginRun(params, ["simulation"]);
  const sim = report("simulation2");
  state.pending.simulation = sim;
  const listening = { sample_rate_hz: 17800, signals: {} };
  state.pending.listening = listening;
  const parts = completeRun(params, { wasm_load_ms: 0, simulation_ms: 300, compute_ms: 300 }, 350);
  assert.equal(state.current.listening, listening, "the run's signals kept beside its reports");
  assert.deepEqual(parts, ["simulation"]);
  assert.equal(state.previous, first);
  assert.equal(state.current.track, first.track, "the same report object, not recomputed");
  assert.equal(state.current.wheel, first.wheel);
  assert.equal(state.current.simulation, sim);
  assert.deepEqual(state.current.timings.parts, ["simulation"]);
  assert.equal(state.timings.worker_wasm_load_ms, 80, "a warm Worker's 0 does not overwrite the load time");
  assert.equal(state.timings.track_ms, 0);
  assert.equal(state.timings.wheel_ms, 0);
  assert.equal(state.timings.track_stages_s, null);
  assert.equal(state.timings.draw_ms, 12, "other page timings are kept");
});

test("a failed or cancelled run leaves the current run", () => {
  const first = { params: { a: 1 }, track: report("track") };
  state.current = first;
  beginRun({ a: 2 }, ["track", "simulation"]);
  state.pending.track = report("other");
  dropRun();
  assert.equal(state.pending, null);
  assert.equal(state.job, null);
  assert.equal(state.current, first);
  assert.equal(state.runs, 0);
  assert.equal(jobLog.at(-1).name, "run");
  assert.notEqual(jobLog.at(-1).end, null);
});

test("an imported run becomes current; timings that are not an object become {}", () => {
  const first = { params: { a: 1 } };
  state.current = first;
  const doc = { track: report("t"), wheel: report("w"), simulation: report("s"), timings: { run_ms: 5 }, extra: "ignored" };
  adoptRun({ a: 3 }, doc);
  assert.equal(state.previous, first);
  assert.deepEqual(state.current, { params: { a: 3 }, track: doc.track, wheel: doc.wheel, simulation: doc.simulation, listening: null, timings: { run_ms: 5 }, presets: [], roughness_import: null });
  const presets = [{ name: "60E1", category: "rail", keys: ["rail.mass_per_length_kg_m"], overridden: [] }];
  const roughness_import = { file: "rail.csv", format: "spectrum" };
  adoptRun({ a: 5 }, { ...doc, presets, roughness_import });
  assert.deepEqual([state.current.presets, state.current.roughness_import], [presets, roughness_import], "an export's presets and roughness file kept");
  adoptRun({ a: 6 }, { ...doc, presets: "60E1", roughness_import: "rail.csv" });
  assert.deepEqual([state.current.presets, state.current.roughness_import], [[], null], "malformed ones dropped");
  for (const timings of [undefined, null, "fast", 3]) {
    adoptRun({ a: 4 }, { ...doc, timings });
    assert.deepEqual(state.current.timings, {}, String(timings));
  }
  assert.equal(state.runs, 0, "an import is not a run");
});

test("a long task is blamed on the job it overlapped by 50 ms or more", () => {
  const log = [
    { name: "run", start: 1000, end: 2000 },
    { name: "fig7", start: 3000, end: null }, // still busy
  ];
  assert.equal(jobOfTask({ startTime: 1200, duration: 80 }, log), "run");
  assert.equal(jobOfTask({ startTime: 1960, duration: 100 }, log), null, "only 40 ms inside the run");
  assert.equal(jobOfTask({ startTime: 1950, duration: 100 }, log), "run", "50 ms inside is enough");
  assert.equal(jobOfTask({ startTime: 900, duration: 120 }, log), null, "the start-up task reported later: 20 ms inside");
  assert.equal(jobOfTask({ startTime: 2500, duration: 400 }, log), null, "between jobs");
  assert.equal(jobOfTask({ startTime: 9000, duration: 60 }, log), "fig7", "an open job goes on");
  assert.equal(jobOfTask({ startTime: 2500, duration: 400 }, log, true), "sweep", "otherwise a sweep going on");
  assert.equal(jobOfTask({ startTime: 1200, duration: 80 }, log, true), "run", "a job first");
  assert.equal(jobOfTask({ startTime: 0, duration: 1e6 }, []), null);
});

test("jobOfTask reads the page's job log by default", () => {
  setJob("run");
  jobLog[0].start = 100;
  jobLog[0].end = 500;
  assert.equal(jobOfTask({ startTime: 200, duration: 60 }), "run");
  assert.equal(jobOfTask({ startTime: 600, duration: 60 }), null);
});
