// Unit tests of the page's parameter module (www/params.js: plain ES module, no DOM, no wasm):
// numbers in links and in the custom-spectrum box are read as the command line reads them
// (JSON's number syntax), and a link's errors name the key. Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { parseNumber, fromQuery, toQuery, parseSpectrum, leaves } from "../../www/params.js";

// A small stand-in for wasm `defaults()`: one leaf of each kind that fromQuery distinguishes.
const DEFAULTS = {
  speed_m_s: 83.33333333333333,
  support: { pad_stiffness_n_m: 1e9 },
  wheel: { rigid: false },
  damping: { model: "hysteretic" },
  roughness: { custom_wavelengths_mm: [], custom_levels_db: [] },
  simulation: { steps_per_bay: 128 },
};

test("parseNumber takes JSON-syntax numbers only", () => {
  for (const [text, x] of [["0", 0], ["-1", -1], ["20", 20], ["0.5", 0.5], ["2.1e11", 2.1e11], ["1E-3", 1e-3], ["1e+21", 1e21], [" 7 ", 7], ["-0", -0]]) {
    assert.equal(parseNumber(text), x, text);
  }
  for (const text of ["", " ", "0x10", "0b11", "0o7", "Infinity", "-Infinity", "inf", "NaN", "+1", ".5", "5.", "1e", "12abc", "1,5", "01", "--1", "1_000", "1e400", "١٢"]) {
    assert.ok(Number.isNaN(parseNumber(text)), `${JSON.stringify(text)} → ${parseNumber(text)}`);
  }
});

test("a link's numbers are read as the command line reads them", () => {
  assert.equal(fromQuery("?speed_m_s=50", DEFAULTS).params.speed_m_s, 50);
  assert.equal(fromQuery("?speed_m_s=-5", DEFAULTS).params.speed_m_s, -5, "range checks are wasm's");
  // ("+" in a query is a space; %2B is a plus sign.)
  for (const raw of ["0x10", "Infinity", "", "%20", "16abc", "1e400", "%2B16", "0x10%20"]) {
    const r = fromQuery(`?speed_m_s=${raw}`, DEFAULTS);
    assert.ok(r.error, `speed_m_s=${raw} accepted as ${r.params?.speed_m_s}`);
    assert.match(r.error, /^speed_m_s = ".*" in the link: not a number/, r.error);
  }
  const arr = fromQuery("?roughness.custom_levels_db=1,-2.5,3e1", DEFAULTS);
  assert.deepEqual(arr.params.roughness.custom_levels_db, [1, -2.5, 30]);
  assert.deepEqual(fromQuery("?roughness.custom_levels_db=", DEFAULTS).params.roughness.custom_levels_db, []);
  for (const raw of ["1,,2", "1,0x2", "1,Infinity", "1,"]) {
    assert.match(fromQuery(`?roughness.custom_levels_db=${raw}`, DEFAULTS).error, /not a list of numbers/, raw);
  }
});

test("a link's other errors name the key", () => {
  assert.equal(fromQuery("?wheel.rigid=true", DEFAULTS).params.wheel.rigid, true);
  assert.match(fromQuery("?wheel.rigid=1", DEFAULTS).error, /wheel\.rigid = "1" in the link: not a true\/false/);
  assert.equal(fromQuery("?damping.model=viscous", DEFAULTS).params.damping.model, "viscous");
  assert.equal(fromQuery("?rail.colour=3", DEFAULTS).error, "rail.colour: no such parameter");
  assert.match(fromQuery("?speed_m_s=10&speed_m_s=20", DEFAULTS).error, /speed_m_s is given twice/);
  const long = fromQuery(`?speed_m_s=${"9".repeat(1000)}x`, DEFAULTS).error;
  assert.ok(long.length < 200 && long.includes("…"), long);
});

test("a link written by toQuery reads back", () => {
  const p = structuredClone(DEFAULTS);
  p.speed_m_s = 1 / 3;
  p.support.pad_stiffness_n_m = 1e21;
  p.roughness.custom_levels_db = [1e-7, -3];
  p.wheel.rigid = true;
  const back = fromQuery(`?${toQuery(p, DEFAULTS)}`, DEFAULTS);
  assert.deepEqual(back.params, p);
  assert.deepEqual(leaves(back.params).length, leaves(DEFAULTS).length);
});

test("the custom spectrum box takes the same numbers", () => {
  assert.deepEqual(parseSpectrum("# λ mm, dB\n100 -5\n50,-8\n\n25; -1.2e1"), { wavelengths: [100, 50, 25], levels: [-5, -8, -12] });
  for (const text of ["0x64 -5", "100 Infinity", "100", "100 -5 3", "100 -5x"]) {
    assert.match(parseSpectrum(text).error ?? "", /^line 1 ".*": expected a wavelength in mm and a level in dB$/, text);
  }
});
