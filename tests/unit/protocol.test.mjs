// Unit tests of the message protocol between the page and a compute Worker (www/protocol.js): the
// message constructors build exactly the objects that the header comment documents, the constants
// cannot be changed, and messageOf reads any thrown value. Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import * as msg from "../../www/protocol.js";

test("the parts, their progress weights and the track grid", () => {
  assert.deepEqual(msg.PARTS, ["track", "wheel", "simulation"]);
  assert.deepEqual(Object.keys(msg.PART_WEIGHTS), msg.PARTS, "one weight per part, in the same order");
  assert.equal(Object.values(msg.PART_WEIGHTS).reduce((a, w) => a + w, 0), 1, "the weights add up to the whole bar");
  assert.deepEqual(msg.TRACK_GRID, { fmin_hz: 20, fmax_hz: 5000, points: 400 });
  for (const c of [msg.PARTS, msg.PART_WEIGHTS, msg.TRACK_GRID]) assert.ok(Object.isFrozen(c));
  assert.throws(() => msg.PARTS.push("sweep"), TypeError);
});

test("even shares cover 0 … n − 1 once, in order, none empty, lengths within one", () => {
  for (const [n, k] of [[1778, 2], [1778, 4], [5, 3], [2, 3], [1, 1], [7, 1]]) {
    const shares = msg.evenShares(n, k);
    assert.equal(shares.length, Math.min(k, n), `${n}/${k}: one share per Worker, at most n`);
    assert.equal(shares[0][0], 0);
    assert.equal(shares.at(-1)[1], n);
    for (let i = 1; i < shares.length; i++) assert.equal(shares[i][0], shares[i - 1][1], `${n}/${k}: contiguous`);
    const sizes = shares.map(([a, b]) => b - a);
    assert.ok(Math.min(...sizes) >= 1 && Math.max(...sizes) - Math.min(...sizes) <= 1, `${n}/${k}: ${JSON.stringify(shares)}`);
  }
  assert.deepEqual(msg.evenShares(1778, 2), [[0, 889], [889, 1778]], "Table 1's stationary kernel on two Workers");
  assert.deepEqual(msg.evenShares(16, 2), [[0, 8], [8, 16]], "Table 1's moving kernel (16 units) on two Workers");
});

test("stationary-part and track-report messages", () => {
  assert.deepEqual(msg.stationaryPart(5, { k: 0 }, 0, 889), { type: "stationary-part", rid: 5, key: { k: 0 }, start: 0, end: 889 });
  const parts = [new Float64Array(1)];
  const stationary = { key: { k: 0 }, parts };
  assert.deepEqual(msg.trackReport(6, 41, { k: 1 }, parts, stationary, { p: 1 }, msg.TRACK_GRID), {
    type: "track-report", rid: 6, id: 41, key: { k: 1 }, parts, stationary, params: { p: 1 }, grid: msg.TRACK_GRID,
  });
  assert.deepEqual(msg.trackReportDone(6, false, 0, "no"), { type: "track-report-done", rid: 6, ok: false, ms: 0, message: "no" });
});

test("kernel-part messages", () => {
  assert.deepEqual(msg.kernelPart(3, { k: 1 }, 0, 8), { type: "kernel-part", rid: 3, key: { k: 1 }, start: 0, end: 8 });
  const part = new Float64Array(2);
  assert.deepEqual(msg.kernelPartDone(3, part), { type: "kernel-part-done", rid: 3, part, message: null });
  assert.deepEqual(msg.kernelPartDone(4, null, "no"), { type: "kernel-part-done", rid: 4, part: null, message: "no" });
});

test("main → worker messages", () => {
  const module = { stand: "in" };
  assert.deepEqual(msg.init(module), { type: "init", module });
  assert.equal(msg.init(module).module, module, "the module itself, not a copy");
  const params = { speed_m_s: 30 };
  assert.deepEqual(msg.run(7, params, ["simulation"]), { type: "run", id: 7, params, parts: ["simulation"], grid: msg.TRACK_GRID, listening: true, progress_ms: null });
  assert.equal(msg.run(9, params, ["simulation"], msg.TRACK_GRID, false, 250).progress_ms, 250, "a sweep's run: progress four times a second");
  assert.equal(msg.run(9, params, ["simulation"], msg.TRACK_GRID, false).listening, false, "a sweep's run: no signals to play");
  const grid = { fmin_hz: 10, fmax_hz: 100, points: 3 };
  assert.equal(msg.run(8, params, ["track"], grid).grid, grid);
});

test("progress is posted at a new stage or every PROGRESS_POST_MS; with progress_ms only that often", () => {
  const last = { stage: "ESD1", at: 1000 };
  assert.equal(msg.progressDue(last, "ESD1", 1000 + msg.PROGRESS_POST_MS - 1), false);
  assert.equal(msg.progressDue(last, "ESD1", 1000 + msg.PROGRESS_POST_MS), true);
  assert.equal(msg.progressDue(last, "spectra", 1001), true, "a new stage at once");
  assert.equal(msg.progressDue(last, "spectra", 1001, 250), false, "with progress_ms not even a new stage");
  assert.equal(msg.progressDue(last, "ESD1", 1249, 250), false);
  assert.equal(msg.progressDue(last, "spectra", 1250, 250), true);
  assert.equal(msg.progressDue({ stage: null, at: -Infinity }, "loading wasm", 0, 250), true, "the first at once");
});

test("worker → main messages", () => {
  assert.deepEqual(msg.progress(3, "track", "ESD1", 0.25), { type: "progress", id: 3, part: "track", stage: "ESD1", fraction: 0.25 });
  const report = { lwa_time_db: 101.5 };
  assert.deepEqual(msg.part(3, "simulation", report, 12.5), { type: "part", id: 3, part: "simulation", report, ms: 12.5, done: null });
  const timings = { simulation_ms: 12.5, compute_ms: 13 };
  assert.equal(msg.part(3, "simulation", report, 12.5, timings).done, timings, "the run's last part carries its end");
  const samples = new Float32Array(8);
  const listening = { sample_rate_hz: 17800, signals: { time: { samples }, freq: { samples: new Float32Array(8) } } };
  assert.deepEqual(msg.listening(3, listening), { type: "listening", id: 3, listening });
  assert.deepEqual(msg.listeningBuffers(listening).length, 2);
  assert.equal(msg.listeningBuffers(listening)[0], samples.buffer);
  assert.deepEqual(msg.listeningBuffers({ error: "no bands" }), []);
  assert.deepEqual(msg.listeningBuffers(null), []);
  assert.deepEqual(msg.done(3, { compute_ms: 40 }), { type: "done", id: 3, timings: { compute_ms: 40 } });
  assert.deepEqual(msg.error(3, null, "bad"), { type: "error", id: 3, part: null, message: "bad", fatal: false, detail: null });
  assert.deepEqual(msg.error(4, "simulation", new Error("unreachable"), true), { type: "error", id: 4, part: "simulation", message: "Error: unreachable", fatal: true, detail: null });
  const detail = { field: "speed_m_s", label: "Train speed v", unit: "km/h", allowed: "10 … 400", message: "Train speed v = -4 km/h is out of range: allowed 10 … 400 km/h", si_message: "speed_m_s = …" };
  assert.deepEqual(msg.error(6, null, "speed_m_s = …", false, detail).detail, detail, "an invalid parameter's structure crosses as it is");
  assert.equal(typeof msg.error(5, null, 42).message, "string", "the message is always text (it crosses postMessage)");
});

test("messageOf: an Error's message, anything else as text", () => {
  assert.equal(msg.messageOf(new Error("support.pad_stiffness_n_m = -1 N/m is out of range")), "support.pad_stiffness_n_m = -1 N/m is out of range");
  assert.equal(msg.messageOf(new RangeError("too far")), "too far");
  assert.equal(msg.messageOf("busy: track cache"), "busy: track cache");
  assert.equal(msg.messageOf(42), "42");
  assert.equal(msg.messageOf(undefined), "undefined");
  assert.equal(msg.messageOf(null), "null");
});

test("the unit queue hands out every unit once: each Worker its share in order, then the others' last units", () => {
  for (const [n, k] of [[16, 2], [16, 3], [16, 4], [5, 8], [1, 2]]) {
    const q = msg.unitQueue(n, k);
    assert.equal(q.workers, Math.min(k, n));
    const given = [];
    // Worker 0 takes everything it can, the others one each in turn: all units once.
    for (let u; (u = q.take(0)) !== null; ) given.push(u);
    for (let i = 1; i < q.workers; i++) assert.equal(q.take(i), null, `${n}/${k}: nothing left for ${i}`);
    assert.deepEqual([...given].sort((a, b) => a - b), Array.from({ length: n }, (_, i) => i), `${n}/${k}`);
  }
  // Two Workers on 16 units: each its own share in order; the one that is done takes the other's last.
  const q = msg.unitQueue(16, 2);
  assert.deepEqual([q.take(1), q.take(1)], [8, 9]);
  const own = Array.from({ length: 8 }, () => q.take(0));
  assert.deepEqual(own, [0, 1, 2, 3, 4, 5, 6, 7]);
  assert.deepEqual([q.take(0), q.take(0), q.take(1), q.take(0)], [15, 14, 10, 13]);
  assert.deepEqual([q.take(1), q.take(1), q.take(0)], [11, 12, null]);
});
