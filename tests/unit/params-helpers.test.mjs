// Unit tests of the helpers of www/params.js that the form, the sweep and links share: dotted paths,
// rounding, display units to SI, input ids, leaves, the custom-spectrum text, presets, imports on
// top of the defaults, and how toQuery encodes values in a link. Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import {
  FIELDS, GROUPS, SWEEPABLE, PRESETS, fieldByKey, getPath, setPath, clean, toSI, inputId, leaves, sameParams,
  spectrumText, parseSpectrum, merged, toQuery, fromQuery,
} from "../../www/params.js";

// A stand-in for wasm `defaults()`: the keys that presets and links touch.
const DEFAULTS = {
  rail: { youngs_modulus_pa: 2.1e11, mass_per_length_kg_m: 60 },
  support: { spacing_m: 0.6, pad_stiffness_n_m: 1e9, sleeper_mass_kg: 140 },
  wheel: { mass_kg: 600, preload_n: 1e5, radius_m: 0.46, rigid: false },
  roughness: { spectrum: "iso3095", offset_db: 0, custom_wavelengths_mm: [100, 50], custom_levels_db: [-5, -8], seed: 1 },
  damping: { model: "hysteretic" },
  speed_m_s: 100 / 3.6,
};

test("getPath and setPath follow dotted keys", () => {
  const p = structuredClone(DEFAULTS);
  assert.equal(getPath(p, "support.pad_stiffness_n_m"), 1e9);
  assert.equal(getPath(p, "speed_m_s"), 100 / 3.6);
  assert.deepEqual(getPath(p, "wheel"), DEFAULTS.wheel);
  assert.equal(getPath(p, "rail.colour"), undefined);
  assert.equal(getPath(p, "nothing.at.all"), undefined, "a missing group is undefined, not a TypeError");
  setPath(p, "support.pad_stiffness_n_m", 3e8);
  setPath(p, "speed_m_s", 50);
  assert.equal(p.support.pad_stiffness_n_m, 3e8);
  assert.equal(p.speed_m_s, 50);
  assert.equal(DEFAULTS.support.pad_stiffness_n_m, 1e9, "the copy, not the original");
  assert.throws(() => setPath(p, "nothing.x", 1), TypeError, "setPath does not create groups");
});

test("clean rounds to 12 (or the given) significant digits", () => {
  assert.equal(0.1 + 0.2, 0.30000000000000004);
  assert.equal(clean(0.1 + 0.2), 0.3);
  assert.equal(clean(1e9 / 1e6), 1000);
  assert.equal(clean(1.23456789012345), 1.23456789012, "12 digits by default");
  assert.equal(clean(123.456789, 4), 123.5);
  assert.equal(clean("2.5"), 2.5, "text is read as a number");
  assert.ok(Number.isNaN(clean("x")));
});

test("display values convert to SI by the field's scale, exactly where a link writes them", () => {
  assert.equal(toSI(fieldByKey("rail.youngs_modulus_pa"), 210), 2.1e11);
  assert.equal(toSI(fieldByKey("rail.moment_of_inertia_m4"), 30.55), 3.055e-5);
  assert.equal(toSI(fieldByKey("rail.foot_width_m"), 150), 0.15);
  assert.equal(toSI(fieldByKey("wheel.preload_n"), 65), 65000);
  assert.equal(toSI(fieldByKey("wheel.mass_kg"), 600), 600);
  // 0.07 × 1e-3 is 7.000000000000001e-5 in floating point; the form rounds it to what was typed.
  assert.equal(0.07 * 1e-3, 7.000000000000001e-5);
  assert.equal(toSI(fieldByKey("simulation.irf_length_s"), 0.07), 7e-5);
});

test("fields: one per key, in their groups; inputId maps a key to a DOM id", () => {
  const keys = FIELDS.map((f) => f.key);
  assert.equal(new Set(keys).size, keys.length, "no key twice");
  assert.equal(FIELDS.length, GROUPS.reduce((n, g) => n + g.fields.length, 0));
  assert.equal(fieldByKey("speed_m_s").group, "speed");
  assert.equal(fieldByKey("support.pad_stiffness_n_m").unit, "MN/m");
  assert.equal(fieldByKey("no.such"), undefined);
  assert.ok(SWEEPABLE.every((f) => f.kind === "number"));
  assert.ok(SWEEPABLE.some((f) => f.key === "support.pad_stiffness_n_m"));
  assert.ok(!SWEEPABLE.some((f) => f.key === "roughness.seed" || f.key === "damping.model"));
  assert.equal(inputId("support.pad_stiffness_n_m"), "f-support-pad_stiffness_n_m");
  assert.equal(inputId("speed_m_s"), "f-speed_m_s");
});

test("leaves lists every value by its dotted key, arrays as leaves; sameParams compares values", () => {
  const l = leaves({ a: 1, b: { c: [1, 2], d: { e: null } }, f: "x" });
  assert.deepEqual(l, [["a", 1], ["b.c", [1, 2]], ["b.d.e", null], ["f", "x"]]);
  assert.equal(sameParams(DEFAULTS, structuredClone(DEFAULTS)), true);
  const p = structuredClone(DEFAULTS);
  p.roughness.custom_levels_db[1] = -8.5;
  assert.equal(sameParams(DEFAULTS, p), false);
});

test("the custom spectrum as text reads back to the same arrays", () => {
  assert.equal(spectrumText(DEFAULTS), "100 -5\n50 -8");
  const back = parseSpectrum(spectrumText(DEFAULTS));
  assert.deepEqual(back, { wavelengths: [100, 50], levels: [-5, -8] });
  assert.deepEqual(parseSpectrum(""), { wavelengths: [], levels: [] });
  assert.equal(parseSpectrum("100 -5\n50 x").error, 'line 2 "50 x": expected a wavelength in mm and a level in dB');
});

test("presets: Table 1 takes rail, supports, wheel mass and load and speed from the defaults, keeps the rest", () => {
  const byId = Object.fromEntries(PRESETS.map((p) => [p.id, p]));
  assert.deepEqual(Object.keys(byId), ["table1", "soft", "smooth", "tsi-10"]);
  const p = structuredClone(DEFAULTS);
  p.rail.mass_per_length_kg_m = 54;
  p.support.pad_stiffness_n_m = 2e8;
  p.wheel.mass_kg = 500;
  p.wheel.radius_m = 0.5;
  p.speed_m_s = 10;
  p.roughness.offset_db = 5;
  byId.table1.apply(p, DEFAULTS);
  assert.equal(p.rail.mass_per_length_kg_m, 60);
  assert.equal(p.support.pad_stiffness_n_m, 1e9);
  assert.equal(p.wheel.mass_kg, 600);
  assert.equal(p.speed_m_s, 100 / 3.6);
  assert.equal(p.wheel.radius_m, 0.5, "not a Table 1 key: kept");
  assert.equal(p.roughness.offset_db, 5, "roughness kept");

  const soft = structuredClone(DEFAULTS);
  byId.soft.apply(soft, DEFAULTS);
  assert.equal(soft.support.pad_stiffness_n_m, 1e8);
  const smooth = structuredClone(DEFAULTS);
  byId.smooth.apply(smooth, DEFAULTS);
  assert.equal(smooth.roughness.spectrum, "smooth");
  const tsi = structuredClone(smooth);
  byId["tsi-10"].apply(tsi, DEFAULTS);
  assert.deepEqual([tsi.roughness.spectrum, tsi.roughness.offset_db], ["iso3095", -10]);
});

test("merged: a partial parameter object on top of copies of the defaults; unknown keys refused", () => {
  const m = merged({ support: { pad_stiffness_n_m: 2e8 }, roughness: { custom_levels_db: [1, 2] } }, DEFAULTS);
  assert.equal(m.params.support.pad_stiffness_n_m, 2e8);
  assert.equal(m.params.support.spacing_m, 0.6);
  assert.deepEqual(m.params.roughness.custom_levels_db, [1, 2]);
  assert.equal(DEFAULTS.support.pad_stiffness_n_m, 1e9, "the defaults are not changed");
  assert.deepEqual(merged({}, DEFAULTS).params, DEFAULTS);
  assert.deepEqual(merged({ rail: { colour: "red" } }, DEFAULTS), { error: "rail.colour: no such parameter" });
});

test("toQuery writes only what differs from the defaults, percent-encoded, commas kept", () => {
  assert.equal(toQuery(DEFAULTS, DEFAULTS), "");
  const p = structuredClone(DEFAULTS);
  p.support.pad_stiffness_n_m = 1e8;
  p.roughness.spectrum = "smooth";
  p.roughness.custom_levels_db = [-5, -8.5];
  p.wheel.rigid = true;
  assert.equal(toQuery(p, DEFAULTS), "support.pad_stiffness_n_m=100000000&wheel.rigid=true&roughness.spectrum=smooth&roughness.custom_levels_db=-5,-8.5");
  // Text with characters that mean something in a query is encoded, and reads back.
  const q = structuredClone(DEFAULTS);
  q.damping.model = "a&b=c d+e#f";
  const text = toQuery(q, DEFAULTS);
  assert.equal(text, "damping.model=a%26b%3Dc%20d%2Be%23f");
  assert.equal(fromQuery(`?${text}`, DEFAULTS).params.damping.model, "a&b=c d+e#f");
  const empty = structuredClone(DEFAULTS);
  empty.roughness.custom_wavelengths_mm = [];
  assert.equal(toQuery(empty, DEFAULTS), "roughness.custom_wavelengths_mm=");
  assert.deepEqual(fromQuery(`?${toQuery(empty, DEFAULTS)}`, DEFAULTS).params, empty);
});
