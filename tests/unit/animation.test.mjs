// Unit tests of the rolling animation's data (www/animation.js animationData): the loop covers whole
// bays when the excerpt has them, the smooth rail only when the run recorded it, and a run without a
// time history says so.

import { test } from "node:test";
import assert from "node:assert/strict";
import { animationData } from "../../www/animation.js";

const params = { speed_m_s: 50, support: { spacing_m: 0.6, pad_stiffness_n_m: 1e9, ballast_stiffness_n_m: 1e8 }, wheel: { radius_m: 0.46, preload_n: 65e3 }, radiation: { sleeper_width_m: 0.25 } };
const excerpt = (n, dt, smooth = true) => {
  const time_s = Array.from({ length: n }, (_, k) => k * dt);
  const zeros = time_s.map(() => 0);
  return { time_s, force_n: zeros, rail_displacement_m: zeros, wheel_displacement_m: zeros, ...(smooth ? { smooth_force_n: zeros, smooth_rail_displacement_m: zeros } : {}) };
};

test("the loop covers the whole bays of the excerpt", () => {
  // 50 m/s, 0.6 m bays: 12 ms a bay; 1000 samples of 50 µs = 49.95 ms → 4 whole bays (48 ms).
  const d = animationData({ params, simulation: { excerpt: excerpt(1000, 50e-6) } }, {});
  assert.equal(d.wholeBays, true);
  assert.ok(Math.abs(d.loop_s - 0.048) < 1e-12, `${d.loop_s}`);
  assert.ok(Math.abs(d.sleeperTransfer - 1e9 / 1.1e9) < 1e-15, "K_p/(K_p + K_b)");
  assert.ok(d.smooth);
});

test("an excerpt shorter than a bay loops as it is, and says so", () => {
  const d = animationData({ params, simulation: { excerpt: excerpt(100, 50e-6) } }, {});
  assert.equal(d.wholeBays, false);
  assert.ok(Math.abs(d.loop_s - 99 * 50e-6) < 1e-15);
});

test("a run saved before the smooth-rail excerpt has the rough rail only", () => {
  const d = animationData({ params, simulation: { excerpt: excerpt(1000, 50e-6, false) } }, {});
  assert.equal(d.smooth, null);
});

test("no time-domain run: a reason, not data", () => {
  assert.match(animationData(null, {}).why, /No time-domain run/);
  assert.match(animationData({ params, simulation: { excerpt: excerpt(1, 50e-6) } }, {}).why, /No time-domain run/);
});
