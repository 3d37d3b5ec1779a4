// Unit tests of how the page's side of a compute Worker (www/runner.js ComputeWorker) ends a run
// from the Worker's messages (www/protocol.js): the last part that carries the run's timings ends
// it; with the track part on a helper Worker it ends when that part is here too, whichever comes
// first, with the track part's own time. A stand-in Worker records what the page posts and plays
// the Worker's replies. Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import * as msg from "../../www/protocol.js";

const started = [];
class FakeWorker {
  constructor() {
    this.posted = [];
    this.onmessage = null;
    this.terminated = false;
    started.push(this);
  }
  postMessage(m) {
    this.posted.push(m);
  }
  addEventListener() {}
  terminate() {
    this.terminated = true;
  }
  /** A message from the Worker to the page. */
  reply(m) {
    this.onmessage({ data: m });
  }
}
globalThis.Worker = FakeWorker;
const { ComputeWorker, Pool, RunError, POOL_PROGRESS_MS } = await import("../../www/runner.js");

/** A run of `parts` started on a fresh ComputeWorker: {w (its FakeWorker), id, result, parts}. */
function start(parts) {
  const cw = new ComputeWorker(null);
  const got = [];
  const result = cw.run({}, parts, { onPart: (part, report) => got.push([part, report]) });
  const id = cw.worker.posted.at(-1).id;
  let settled = null;
  result.then((r) => (settled = { r }), (e) => (settled = { e }));
  const flush = () => new Promise((resolve) => setTimeout(resolve, 0));
  return { cw, w: cw.worker, id, got, flush, get settled() { return settled; } };
}

test("the last part carrying the timings ends the run: no done follows", async () => {
  const run = start(["simulation"]);
  run.w.reply(msg.progress(run.id, "simulation", "rolling", 0.5));
  const timings = { simulation_ms: 20, compute_ms: 21 };
  run.w.reply(msg.part(run.id, "simulation", { lwa_time_db: 101 }, 20, timings));
  await run.flush();
  assert.deepEqual(run.got, [["simulation", { lwa_time_db: 101 }]]);
  assert.deepEqual(run.settled.r, { timings, id: run.id });
  assert.equal(run.cw.busy, false, "the Worker takes the next run");
});

test("a part without timings does not end the run; a done after it does", async () => {
  const run = start(["wheel", "simulation"]);
  run.w.reply(msg.part(run.id, "wheel", { modes: [] }, 1));
  await run.flush();
  assert.equal(run.settled, null);
  run.w.reply(msg.done(run.id, { compute_ms: 5 }));
  await run.flush();
  assert.deepEqual(run.settled.r.timings, { compute_ms: 5 });
});

test("track part on a helper: the run ends when both are here, in either order, with the helper's time", async () => {
  for (const helperFirst of [true, false]) {
    const run = start(["track", "simulation"]);
    const timings = { simulation_ms: 90, compute_ms: 350, track_on_helper: true };
    const helperPart = msg.part(run.id, "track", { fpp: 1 }, 87);
    if (helperFirst) run.cw.deliver(helperPart);
    run.w.reply(msg.part(run.id, "simulation", { lwa_time_db: 100 }, 90, timings));
    await run.flush();
    assert.equal(run.settled === null, !helperFirst, "without the track part the run goes on");
    if (!helperFirst) run.cw.deliver(helperPart);
    await run.flush();
    assert.deepEqual(run.settled.r.timings, { ...timings, track_ms: 87, track_on_helper: true });
    // The compute Worker's confirming done, after the run ended here: nothing more happens.
    run.w.reply(msg.done(run.id, { ...timings, track_ms: 87 }));
    assert.equal(run.cw.busy, false);
    assert.equal(run.got.length, 2);
  }
});

test("track part on a helper that failed: the compute Worker's own track part ends the run", async () => {
  const run = start(["track", "simulation"]);
  run.w.reply(msg.part(run.id, "simulation", { lwa_time_db: 100 }, 90, { simulation_ms: 90, track_on_helper: true }));
  run.w.reply(msg.part(run.id, "track", { fpp: 1 }, 120));
  await run.flush();
  assert.deepEqual(run.settled.r.timings, { simulation_ms: 90, track_ms: 120, track_on_helper: false });
});

test("an error ends the run as failed; a part of another run is ignored", async () => {
  const run = start(["simulation"]);
  run.w.reply(msg.part(run.id + 1, "simulation", {}, 1, { compute_ms: 1 }));
  await run.flush();
  assert.equal(run.settled, null);
  run.w.reply(msg.error(run.id, "simulation", "loss of contact for the whole run"));
  await run.flush();
  assert.ok(run.settled.e instanceof RunError);
  assert.equal(run.settled.e.kind, "failed");
  assert.equal(run.settled.e.part, "simulation");
});

test("a pool keeps its Workers between runs, gives each the next job, and a cancel stops them all", async () => {
  started.length = 0;
  const pool = new Pool(null, 2);
  pool.warm();
  assert.equal(started.length, 2, "warm starts the Workers ahead");
  pool.warm();
  assert.equal(started.length, 2, "and only those not running");
  const results = [];
  const reply = () => {
    // Each Worker answers the run it was given last, with the job's value as its report.
    for (const w of started) {
      const m = w.posted.at(-1);
      if (m?.type === "run" && !m.answered) {
        m.answered = true;
        w.reply(msg.part(m.id, "simulation", { value: m.params.value }, 1, { compute_ms: 1 }));
      }
    }
  };
  const jobs = [1, 2, 3, 4, 5].map((value) => ({ value }));
  const run = pool.run(jobs, { onResult: (i, report) => results.push([i, report.value]) });
  for (let k = 0; k < 5; k++) {
    reply();
    await new Promise((resolve) => setTimeout(resolve, 0));
  }
  await run.promise;
  assert.deepEqual(results.sort((a, b) => a[0] - b[0]), [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5]]);
  assert.equal(started.length, 2, "the same two Workers ran all five jobs");
  assert.ok(started.every((w) => w.posted.filter((m) => m.type === "run").every((m) => m.listening === false)), "no signals to play");
  assert.ok(
    started.every((w) => w.posted.filter((m) => m.type === "run").every((m) => m.progress_ms === POOL_PROGRESS_MS && POOL_PROGRESS_MS >= 100)),
    "progress a few times a second, not at every stage",
  );
  const second = pool.run(jobs, {});
  second.cancel();
  await second.promise;
  assert.ok(started.every((w) => w.terminated), "a cancel terminates every Worker");
  pool.warm();
  assert.equal(started.length, 4, "the next warm starts fresh ones");
});
