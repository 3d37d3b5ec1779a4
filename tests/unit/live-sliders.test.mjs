// Unit tests of the live sliders' pure part (www/params.js): which fields get one (the schema's
// `invalidates`: only fields that keep the rail kernels and ESD1) and the slider ↔ value mapping.
// Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { FIELDS, LIVE, SLIDER_STEPS, fieldByKey, isLive, sliderPosition, sliderValue, toDisplay, toSI } from "../../www/params.js";

test("the live fields are the numeric fields that keep the track", () => {
  const keys = LIVE.map((f) => f.key);
  for (const k of ["roughness.offset_db", "wheel.mass_kg", "wheel.preload_n", "simulation.duration_s"]) assert.ok(keys.includes(k), k);
  // A change of these rebuilds the rail kernels: no live slider.
  for (const k of ["support.pad_stiffness_n_m", "support.spacing_m", "speed_m_s", "rail.loss_factor", "simulation.irf_length_s"]) assert.ok(!keys.includes(k), k);
  for (const f of FIELDS) {
    if (isLive(f)) assert.equal(f.invalidates.kernel_tables || f.invalidates.esd1, false, f.key);
    if (f.kind !== "number") assert.ok(!isLive(f), `${f.key}: only number fields slide`);
  }
});

test("every slider position gives a round value inside the range, and the ends are the bounds", () => {
  for (const f of LIVE) {
    const [lo, hi] = [toDisplay(f, f.min), toDisplay(f, f.max)];
    let last = -Infinity;
    for (let pos = 0; pos <= SLIDER_STEPS; pos++) {
      const v = sliderValue(f, pos);
      assert.ok(v >= lo - 1e-9 && v <= hi + 1e-9, `${f.key}@${pos}: ${v} outside ${lo} … ${hi}`);
      assert.ok(v >= last, `${f.key}@${pos}: not monotonic`);
      assert.ok(String(v).length <= 7, `${f.key}@${pos}: ${v} is not round`);
      last = v;
    }
    assert.ok(Math.abs(sliderValue(f, 0) - lo) < 1e-9 * Math.max(1, Math.abs(lo)), f.key);
    assert.ok(Math.abs(sliderValue(f, SLIDER_STEPS) - hi) < 1e-9 * Math.max(1, Math.abs(hi)), f.key);
    // Out-of-range positions are clamped.
    assert.equal(sliderValue(f, -5), sliderValue(f, 0));
    assert.equal(sliderValue(f, SLIDER_STEPS + 5), sliderValue(f, SLIDER_STEPS));
  }
});

test("a value's slider position gives back (nearly) the value", () => {
  const offset = fieldByKey("roughness.offset_db"); // linear, 1 dB steps
  assert.equal(sliderValue(offset, sliderPosition(offset, 3)), 3);
  assert.equal(sliderPosition(offset, 0), SLIDER_STEPS / 2);
  const mass = fieldByKey("wheel.mass_kg"); // 50 … 5000 kg: logarithmic
  assert.equal(sliderPosition(mass, 500), SLIDER_STEPS / 2);
  assert.ok(Math.abs(sliderValue(mass, sliderPosition(mass, 600)) / 600 - 1) < 0.006);
  const load = fieldByKey("wheel.preload_n"); // kN on the slider, N in the parameters
  const kn = sliderValue(load, sliderPosition(load, 85e3));
  assert.ok(Math.abs(toSI(load, kn) / 85e3 - 1) < 0.006, `${kn} kN`);
  // Beyond the range (an imported value): the end of the slider.
  assert.equal(sliderPosition(mass, 1e9), SLIDER_STEPS);
  assert.equal(sliderPosition(mass, Number.NaN), 0);
});
