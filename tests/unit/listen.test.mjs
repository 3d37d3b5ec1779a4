// Unit tests of www/listen.js's plain parts: the limiter's curve, the calibration and the sources a
// page state offers. The audio graph itself is tested in Chromium (tests/e2e/listen.test.mjs).
// Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { limiterCurve, gainOf, levelOfRms, sourcesOf, LIMIT_PEAK } from "../../www/listen.js";

test("the limiter is the identity up to its peak and saturates above it", () => {
  const n = 4097;
  const c = limiterCurve(n);
  const x = (i) => (2 * i) / (n - 1) - 1;
  assert.equal(c[(n - 1) / 2], 0, "0 is a point of the curve");
  for (let i = 0; i < n; i++) {
    if (Math.abs(x(i)) <= LIMIT_PEAK) assert.ok(Math.abs(c[i] - x(i)) < 1e-7, `linear at ${x(i)}: ${c[i]}`);
    else {
      assert.ok(Math.abs(c[i]) <= Math.abs(x(i)) + 1e-7, `not raised at ${x(i)}: ${c[i]}`);
      if (Math.abs(x(i)) > 0.6) assert.ok(Math.abs(c[i]) < Math.abs(x(i)) - 1e-4, `reduced at ${x(i)}: ${c[i]}`);
      assert.ok(Math.abs(c[i]) > LIMIT_PEAK && Math.sign(c[i]) === Math.sign(x(i)));
    }
    if (i) assert.ok(c[i] > c[i - 1], "monotonic");
  }
  assert.ok(Math.abs(c[n - 1] - (0.5 + 0.5 * Math.tanh(1))) < 1e-6, "0.88 at full scale");
  // Continuous slope at the knee: the tanh starts with slope 1.
  const h = 2 / (n - 1);
  const k = Math.round(((LIMIT_PEAK + 1) / 2) * (n - 1));
  assert.ok(Math.abs((c[k + 1] - c[k]) / h - 1) < 1e-3);
});

test("the calibration: 120 dB re 1 pW plays at an RMS of 0.05, and reads back", () => {
  const l = { calibration_level_db: 120, calibration_rms: 0.05 };
  assert.ok(Math.abs(gainOf(l) - 0.05) < 1e-15, "0.05 per √W: 1 W is 120 dB");
  assert.ok(Math.abs(levelOfRms(l, 0.05) - 120) < 1e-12);
  assert.ok(Math.abs(levelOfRms(l, 0.005) - 100) < 1e-12);
  // A signal of power 10^(L/10) pW at the gain plays at L.
  const power_w = 1e-12 * 10 ** (113.4 / 10);
  assert.ok(Math.abs(levelOfRms(l, gainOf(l) * Math.sqrt(power_w)) - 113.4) < 1e-9);
});

test("the sources: the current run's models and the compared run's time domain, when they have signals", () => {
  const sig = () => ({ samples: new Float32Array(4), lw_played_db: 100 });
  const listening = () => ({ signals: { time: sig(), freq: sig(), local: sig(), smooth: sig() } });
  const a = { listening: listening() };
  const b = { listening: listening() };
  assert.deepEqual(sourcesOf({ current: null }), []);
  assert.deepEqual(sourcesOf({ current: { listening: null } }), [], "a run from a file has none");
  assert.deepEqual(sourcesOf({ current: { listening: { error: "no bands" } } }), []);
  const one = sourcesOf({ current: b, previous: null, baseline: null });
  assert.deepEqual(one.map((s) => s.key), ["time", "freq", "local", "smooth"]);
  assert.ok(one.every((s) => s.listening === b.listening));
  const prev = sourcesOf({ current: b, previous: a, baseline: null });
  assert.deepEqual(prev.at(-1), { key: "compare", label: "time domain, previous run", listening: a.listening, signal: "time" });
  const pinned = sourcesOf({ current: b, previous: { listening: listening() }, baseline: a });
  assert.equal(pinned.at(-1).label, "time domain, baseline (pinned)");
  assert.equal(pinned.at(-1).listening, a.listening);
  assert.equal(sourcesOf({ current: b, previous: null, baseline: b }).length, 4, "the baseline is this run: nothing to compare");
  assert.equal(sourcesOf({ current: b, previous: { listening: null }, baseline: null }).length, 4, "a compared run from a file: none");
});
