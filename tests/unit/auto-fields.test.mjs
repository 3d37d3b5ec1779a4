// Unit tests of the optional ("auto") numeric fields in www/params.js: a default of null means
// "chosen automatically from the physics"; in a link an override is key=value, and an automatic
// value is left out (or written "auto"). Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { FIELDS, fieldByKey, fromQuery, toQuery, merged, isAuto } from "../../www/params.js";

// A stand-in for wasm `defaults()` with the four grid fields automatic.
const DEFAULTS = {
  speed_m_s: 83.33333333333333,
  simulation: { duration_s: 1, steps_per_bay: null, irf_positions_per_bay: null, irf_length_s: null, irf_frequency_step_hz: null, run_in_bays: 35 },
};
// An older core: the same fields with numbers.
const OLD = { ...DEFAULTS, simulation: { ...DEFAULTS.simulation, steps_per_bay: 128, irf_length_s: 0.05 } };

test("the four grid fields are marked auto, and optional exactly when their default is null", () => {
  const auto = FIELDS.filter((f) => f.auto).map((f) => f.key);
  assert.deepEqual(auto, ["simulation.steps_per_bay", "simulation.irf_positions_per_bay", "simulation.irf_length_s", "simulation.irf_frequency_step_hz"]);
  assert.equal(isAuto(fieldByKey("simulation.steps_per_bay"), DEFAULTS), true);
  assert.equal(isAuto(fieldByKey("simulation.steps_per_bay"), OLD), false);
  assert.equal(isAuto(fieldByKey("simulation.duration_s"), DEFAULTS), false);
});

test("links: automatic values are left out, overrides are key=value", () => {
  assert.equal(toQuery(structuredClone(DEFAULTS), DEFAULTS), "");
  const p = structuredClone(DEFAULTS);
  p.simulation.steps_per_bay = 256;
  p.simulation.irf_length_s = 0.08;
  const q = toQuery(p, DEFAULTS);
  assert.equal(q, "simulation.steps_per_bay=256&simulation.irf_length_s=0.08");
  assert.deepEqual(fromQuery(`?${q}`, DEFAULTS).params, p, "round trip");
});

test("links: empty or auto is automatic; anything else must be a number", () => {
  for (const raw of ["", "auto", " auto "]) {
    const r = fromQuery(`?simulation.steps_per_bay=${encodeURIComponent(raw)}`, DEFAULTS);
    assert.equal(r.params.simulation.steps_per_bay, null, JSON.stringify(raw));
  }
  assert.equal(fromQuery("?simulation.irf_frequency_step_hz=2.5", DEFAULTS).params.simulation.irf_frequency_step_hz, 2.5);
  const bad = fromQuery("?simulation.steps_per_bay=lots", DEFAULTS);
  assert.match(bad.error, /simulation\.steps_per_bay = "lots" in the link: not a number/);
  // With an older core the numbers stay numbers; an automatic value is written "auto".
  assert.equal(fromQuery("?simulation.steps_per_bay=64", OLD).params.simulation.steps_per_bay, 64);
  const p = structuredClone(OLD);
  p.simulation.steps_per_bay = null;
  assert.equal(toQuery(p, OLD), "simulation.steps_per_bay=auto");
});

test("imports keep nulls and overrides", () => {
  const m = merged({ simulation: { steps_per_bay: null, irf_length_s: 0.1 } }, DEFAULTS);
  assert.equal(m.params.simulation.steps_per_bay, null);
  assert.equal(m.params.simulation.irf_length_s, 0.1);
  assert.equal(merged({ simulation: { steps_per_bay: 512 } }, DEFAULTS).params.simulation.steps_per_bay, 512);
});

test("display values convert to SI as a link writes them: 150 km/h is 150/3.6 m/s to the last bit", async () => {
  const { toSI } = await import("../../www/params.js");
  assert.equal(toSI(fieldByKey("speed_m_s"), 150), 150 / 3.6);
  assert.equal(toSI(fieldByKey("speed_m_s"), 300), 300 / 3.6);
  assert.equal(toSI(fieldByKey("support.pad_stiffness_n_m"), 300), 3e8);
  assert.equal(toSI(fieldByKey("simulation.irf_length_s"), 80), 0.08);
});
