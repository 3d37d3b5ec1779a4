// Unit tests of the page's pure chart and result helpers: the Fig. 7 chart of three runs
// (www/fig7.js), the JS chart's ranges and CSV (www/jschart.js), number formatting (www/charts.js
// fmt), the warnings of a run (www/results.js), which field a wasm message is about (www/form.js
// formError) and the message after a trapped Worker (www/runner.js). Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { FIG7_RUNS, fig7Chart } from "../../www/fig7.js";
import { ranges, toCsv, PALETTE } from "../../www/jschart.js";
import { fmt } from "../../www/charts.js";
import { warningProblem, warningsOf } from "../../www/results.js";
import { formError } from "../../www/form.js";
import { trapMessage } from "../../www/runner.js";

test("the Fig. 7 chart: time domain for each run, frequency domain for the rough ones", () => {
  assert.deepEqual(FIG7_RUNS.map((r) => r.label), ["smooth rail", "TSI − 10 dB", "TSI + 3 dB"]);
  const report = (lwa, shift) => ({
    third_octave_hz: [100, 125],
    force_level_third_octave_db: [60 + shift, null],
    force_level_third_octave_freq_db: [50 + shift, 51 + shift],
    sleeper_passing_hz: 46.296,
    lwa_time_db: lwa,
  });
  const params = { speed_m_s: 27.78 };
  const f = fig7Chart(params, [report(88.04, 0), report(95.25, 5), report(104, 10)]);
  assert.equal(f.params, params);
  assert.deepEqual(f.chart.series.map((s) => s.name), [
    "smooth rail, time domain (c)",
    "TSI − 10 dB, time domain (c)",
    "TSI − 10 dB, frequency domain (a)",
    "TSI + 3 dB, time domain (c)",
    "TSI + 3 dB, frequency domain (a)",
  ]);
  assert.deepEqual(f.chart.series[0].y, [60, NaN], "an empty band (null) is a gap");
  assert.deepEqual(f.chart.series[2], { name: "TSI − 10 dB, frequency domain (a)", x: [100, 125], y: [55, 56], colour: 0, dash: true });
  assert.deepEqual(f.chart.series.map((s) => s.colour), [3, 0, 0, 1, 1]);
  assert.deepEqual(f.chart.markers, [{ x: 46.296, label: "v/L 46 Hz" }]);
  assert.equal(f.chart.x_log, true);
  assert.match(f.caption, /L_WA \(time domain\): smooth rail 88\.0 dB\(A\), TSI − 10 dB 95\.3 dB\(A\), TSI \+ 3 dB 104\.0 dB\(A\)\.$/);
});

test("JS chart ranges: finite points only, y padded by 5 %, limited to y_span", () => {
  const chart = { x_log: true, series: [{ x: [0, 10, 100, 1000], y: [5, 0, 20, NaN] }, { x: [50], y: [Infinity] }] };
  assert.deepEqual(ranges(chart), { x: [10, 100], y: [-1, 21] }, "x ≤ 0 left out on a log axis, NaN and ∞ left out");
  assert.deepEqual(ranges({ ...chart, x_log: false }), { x: [0, 100], y: [-1, 21] });
  const span = ranges({ y_span: 10, series: [{ x: [1, 2, 3], y: [0, 50, 100] }] });
  assert.deepEqual(span, { x: [1, 3], y: [89.5, 100.5] });
  assert.deepEqual(ranges({ series: [{ x: [5], y: [7] }] }), { x: [4, 6], y: [6.5, 7.5] }, "a single point gets a range");
  assert.deepEqual(ranges({ x_log: true, series: [{ x: [12], y: [7] }] }), { x: [10, 14.399999999999999], y: [6.5, 7.5] });
  assert.equal(ranges({ series: [{ x: [1], y: [NaN] }] }), null, "nothing to draw");
  assert.equal(ranges({ series: [] }), null);
});

test("JS chart CSV: the long form of wasm chartCsv, quotes doubled, gaps empty", () => {
  const csv = toCsv({ x_label: "Frequency (Hz)", y_label: 'Level "L" (dB)', series: [{ name: "a, b", x: [1, 2], y: [3.5, NaN] }, { name: "c", x: [4], y: [-1] }] });
  assert.equal(csv, 'series,"Frequency (Hz)","Level ""L"" (dB)"\n"a, b",1,3.5\n"a, b",2,\n"c",4,-1\n');
  assert.equal(PALETTE.length, 8);
});

test("fmt: 4 significant digits, exponents for the very small and large", () => {
  assert.equal(fmt(3.14159), "3.142");
  assert.equal(fmt(0), "0");
  assert.equal(fmt(1e9), "1.000e+9");
  assert.equal(fmt(0.000123456), "1.235e-4");
  assert.equal(fmt(999999), "1000000");
  assert.equal(fmt(12.5, 2), "13");
  assert.equal(fmt(NaN), "–");
  assert.equal(fmt(-Infinity), "–");
});

test("warnings: the form a report's warnings must have; a run's warnings without repeats", () => {
  assert.equal(warningProblem({}), null);
  assert.equal(warningProblem({ warnings: null }), null);
  assert.equal(warningProblem({ warnings: [{ code: "a", message: "b" }] }), null);
  assert.equal(warningProblem({ warnings: {} }), "warnings must be a list of {code, message}");
  assert.equal(warningProblem({ warnings: [{ code: "a", message: "b" }, { code: "a" }] }), "warnings[1] must be {code: text, message: text}");
  assert.equal(warningProblem({ warnings: [null] }), "warnings[0] must be {code: text, message: text}");
  const w = { code: "irf_not_decayed", message: "The IRF has not decayed" };
  const current = {
    track: { warnings: [w] },
    wheel: { warnings: [{ code: "x", message: "wheel warnings are not shown" }] },
    simulation: { warnings: [w, { code: "contact_loss", message: "Contact is lost 12 % of the time" }, { message: "no code" }, { code: "bad" }] },
  };
  assert.deepEqual(warningsOf(current), [
    { part: "track", ...w },
    { part: "simulation", code: "contact_loss", message: "Contact is lost 12 % of the time" },
    { part: "simulation", code: "", message: "no code" },
  ]);
  assert.deepEqual(warningsOf(null), []);
  assert.deepEqual(warningsOf({ simulation: { warnings: "none" } }), []);
});

test("a wasm error's field comes from its structured detail, not from its text", () => {
  const detail = { field: "support.pad_stiffness_n_m", label: "Pad stiffness K_p", unit: "MN/m", allowed: "10 … 10000", message: "Pad stiffness K_p = -1 MN/m is out of range: allowed 10 … 10000 MN/m", si_message: "x" };
  const thrown = Object.assign(new Error("support.pad_stiffness_n_m = -1000000 N/m is out of range"), { detail });
  assert.deepEqual(formError(thrown), { key: "support.pad_stiffness_n_m", message: detail.message });
  // A list of the custom spectrum marks the table that stands for it.
  const spectrum = Object.assign(new Error("m"), { detail: { ...detail, field: "roughness.custom_levels_db", message: "levels" } });
  assert.deepEqual(formError(spectrum), { key: "roughness.custom", message: "levels" });
  // A key in the text alone marks nothing: only the structure counts.
  assert.deepEqual(formError(new Error("wheel.mass_kg is too small")), { key: null, message: "wheel.mass_kg is too small" });
  assert.deepEqual(formError({ detail: { field: "", message: "the parameters must be a JSON object" } }), { key: null, message: "the parameters must be a JSON object" });
  assert.deepEqual(formError("plain"), { key: null, message: "plain" });
});

test("what a person is told after a Worker's wasm trapped", () => {
  assert.equal(trapMessage("unreachable"), "the computation stopped its WebAssembly instance: it ran out of memory or hit an internal error (unreachable)");
  assert.equal(trapMessage("busy: track cache"), "its WebAssembly instance was left unusable by an earlier failure (busy: track cache)");
});
