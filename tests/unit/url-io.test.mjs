// Unit tests of the pure parts of the page's links and run files: www/url.js (the URL of a set of
// parameters and a link's parameters, checked) and www/io.js (the export document and reading one
// back: every refusal's message, and which results are kept). wasm's validate and checkReport are
// stand-ins here. Run: node --test tests/unit/

import { test } from "node:test";
import assert from "node:assert/strict";
import { urlFor, paramsOfLink, writeUrl, flushUrl } from "../../www/url.js";
import { state } from "../../www/state.js";
import { FORMAT, MAX_IMPORT_BYTES, exportDocument, readExport, sizeProblem } from "../../www/io.js";

// A stand-in for wasm `defaults()`.
const DEFAULTS = {
  support: { pad_stiffness_n_m: 1e9, spacing_m: 0.6 },
  wheel: { rigid: false },
  roughness: { spectrum: "iso3095", custom_levels_db: [] },
  simulation: { steps_per_bay: null },
  speed_m_s: 100 / 3.6,
};
// Stand-ins for wasm validate and checkReport: they throw as wasm does.
const validate = (p) => {
  if (p.speed_m_s <= 0) throw new Error(`speed_m_s = ${p.speed_m_s} m/s is out of range: allowed 1 … 150 m/s`);
};
const checkReport = (kind, r) => {
  if (!Array.isArray(r?.frequency_hz)) throw new Error(`${kind} report: frequency_hz is missing`);
};
const check = { validate, checkReport };

const at = (pathname, search = "", hash = "") => ({ pathname, search, hash });

test("urlFor: the path, the query of the changed parameters, the hash kept; null if unchanged", () => {
  const p = structuredClone(DEFAULTS);
  p.support.pad_stiffness_n_m = 1e8;
  assert.equal(urlFor(at("/rollnoise/", "", "#force"), p, DEFAULTS), "/rollnoise/?support.pad_stiffness_n_m=100000000#force");
  assert.equal(urlFor(at("/", "?support.pad_stiffness_n_m=100000000"), p, DEFAULTS), null, "already that URL");
  assert.equal(urlFor(at("/", "?speed_m_s=10", "#track"), DEFAULTS, DEFAULTS), "/#track", "the defaults: no '?' at all");
  assert.equal(urlFor(at("/", "", "#track"), DEFAULTS, DEFAULTS), null);
});

test("a link written by urlFor reads back to the same parameters", () => {
  const p = structuredClone(DEFAULTS);
  p.speed_m_s = 150 / 3.6;
  p.wheel.rigid = true;
  p.roughness.spectrum = "custom";
  p.roughness.custom_levels_db = [-5, 0.25, 1e-7];
  p.simulation.steps_per_bay = 256;
  const url = new URL(urlFor(at("/", "", "#sound"), p, DEFAULTS), "http://localhost:8080");
  assert.equal(url.hash, "#sound");
  const back = paramsOfLink(url.search, DEFAULTS, validate);
  assert.deepEqual(back, { params: p });
  // and back to the same URL
  assert.equal(urlFor(at(url.pathname, url.search, url.hash), back.params, DEFAULTS), null);
});

test("paramsOfLink: no query is a copy of the defaults; errors are the link's or validate's", () => {
  const none = paramsOfLink("", DEFAULTS, validate);
  assert.deepEqual(none, { params: DEFAULTS });
  assert.notEqual(none.params, DEFAULTS, "a copy: editing it leaves the defaults alone");
  assert.deepEqual(paramsOfLink("?rail.colour=red", DEFAULTS, validate), { error: "rail.colour: no such parameter" });
  assert.match(paramsOfLink("?speed_m_s=fast", DEFAULTS, validate).error, /^speed_m_s = "fast" in the link: not a number/);
  assert.deepEqual(paramsOfLink("?speed_m_s=-1", DEFAULTS, validate), { error: "speed_m_s = -1 m/s is out of range: allowed 1 … 150 m/s" });
  assert.deepEqual(paramsOfLink("?speed_m_s=-1", DEFAULTS, () => { throw "not an Error"; }), { error: "not an Error" });
  assert.equal(paramsOfLink("?speed_m_s=20", DEFAULTS, validate).params.speed_m_s, 20);
});

const RUN = {
  params: (() => {
    const p = structuredClone(DEFAULTS);
    p.support.pad_stiffness_n_m = 3e8;
    return p;
  })(),
  track: { frequency_hz: [20, 40], warnings: [] },
  wheel: { frequency_hz: [20, 40] },
  simulation: { frequency_hz: [20, 40], lwa_time_db: 101.2, warnings: [{ code: "short_record", message: "short" }] },
  timings: { run_ms: 1234 },
};

test("the export document of a run", () => {
  const doc = exportDocument(RUN, new Date(Date.UTC(2024, 0, 2, 3, 4, 5)));
  assert.deepEqual(Object.keys(doc), ["format", "version", "exported", "params", "track", "wheel", "simulation", "timings", "presets", "roughness_import"]);
  assert.deepEqual(doc.presets, [], "no component presets in RUN");
  assert.equal(doc.roughness_import, null, "no roughness file in RUN");
  assert.equal(doc.format, "rollnoise-run");
  assert.equal(doc.format, FORMAT);
  assert.equal(doc.version, 1);
  assert.equal(doc.exported, "2024-01-02T03:04:05.000Z");
  assert.equal(doc.simulation, RUN.simulation);
  assert.match(exportDocument(RUN).exported, /^\d{4}-\d\d-\d\dT/, "now by default");  const withSignals = exportDocument({ ...RUN, listening: { sample_rate_hz: 17800, signals: { time: { samples: new Float32Array(4) } } } });
  assert.equal("listening" in withSignals, false, "the signals to listen to are never exported");
  assert.equal(JSON.stringify(withSignals).includes("samples"), false);
});

test("an exported run reads back whole", () => {
  const text = JSON.stringify(exportDocument(RUN));
  const r = readExport("run.json", text, DEFAULTS, check);
  assert.equal(r.error, undefined);
  assert.deepEqual(r.params, RUN.params);
  assert.deepEqual(r.parts, ["track", "wheel", "simulation"]);
  assert.deepEqual(r.problems, []);
  assert.deepEqual(r.doc.simulation, RUN.simulation);
  assert.deepEqual(r.doc.timings, RUN.timings);
});

test("an export's parameters are merged on top of the defaults", () => {
  const r = readExport("old.json", JSON.stringify({ format: FORMAT, params: { speed_m_s: 20 } }), DEFAULTS, check);
  assert.deepEqual(r.params, { ...structuredClone(DEFAULTS), speed_m_s: 20 });
  assert.deepEqual(r.parts, [], "no results in it");
});

test("the refusals of readExport name the file and what is wrong", () => {
  const read = (text) => readExport("x.json", text, DEFAULTS, check).error;
  assert.match(read("{not json"), /^Import: x\.json is not JSON \(.+\)\.$/);
  assert.equal(read("[]"), 'Import: x.json is not a rollnoise run export (no "format": "rollnoise-run").');
  assert.equal(read("null"), 'Import: x.json is not a rollnoise run export (no "format": "rollnoise-run").');
  assert.equal(read(JSON.stringify({ format: "other", params: {} })), 'Import: x.json is not a rollnoise run export (no "format": "rollnoise-run").');
  assert.equal(read(JSON.stringify({ format: FORMAT })), 'Import: x.json is not a rollnoise run export (no "format": "rollnoise-run").');
  assert.equal(read(JSON.stringify({ format: FORMAT, params: { rail: { colour: 1 } } })), "Import: the parameters in x.json are invalid: rail.colour: no such parameter");
  assert.match(read(JSON.stringify({ format: FORMAT, params: { roughness: { profile: { spacing_m: 0.001, heights_m: [0, 1e-6] } } } })),
    /^Import: x\.json is driven by a measured roughness profile \(roughness\.profile, .+; the page runs roughness from a spectrum only/);
  assert.equal(read(JSON.stringify({ format: FORMAT, params: { speed_m_s: -3 } })), "Import: the parameters in x.json are invalid: speed_m_s = -3 m/s is out of range: allowed 1 … 150 m/s");
});

test("damaged or missing results are listed, part by part", () => {
  const doc = { ...exportDocument(RUN), wheel: { frequency_hz: "20,40" }, track: null };
  const r = readExport("d.json", JSON.stringify(doc), DEFAULTS, check);
  assert.deepEqual(r.parts, ["wheel", "simulation"], "null counts as absent");
  assert.deepEqual(r.problems, ["wheel report: frequency_hz is missing"]);
  const warn = { ...exportDocument(RUN), simulation: { frequency_hz: [1], warnings: "none" }, track: { frequency_hz: [1], warnings: [{ code: 3 }] } };
  assert.deepEqual(readExport("w.json", JSON.stringify(warn), DEFAULTS, check).problems, [
    "track report: warnings[0] must be {code: text, message: text}",
    "simulation report: warnings must be a list of {code, message}",
  ]);
});

test("a file far larger than a run export is not read", () => {
  assert.equal(MAX_IMPORT_BYTES, 100e6);
  assert.equal(sizeProblem({ name: "run.json", size: 3e6 }), null);
  assert.equal(sizeProblem({ name: "run.json", size: MAX_IMPORT_BYTES }), null, "the limit itself is read");
  assert.equal(sizeProblem({ name: "big.json", size: 250e6 }), "Import: big.json is 250 MB; a run export is a few MB, at most 100 MB are read.");
});

test("writeUrl: a live run's write soon after the last one waits, the last of them is written, and never an older one", async () => {
  const written = [];
  globalThis.location = { pathname: "/", search: "", hash: "#sound" };
  globalThis.history = {
    replaceState(_state, _title, url) {
      written.push(url);
      const [path, rest = ""] = url.split("#")[0].split("?");
      Object.assign(globalThis.location, { pathname: path, search: rest ? `?${rest}` : "" });
    },
  };
  state.defaults = DEFAULTS;
  const pad = (n) => {
    const p = structuredClone(DEFAULTS);
    p.support.pad_stiffness_n_m = n;
    return p;
  };
  const url = (n) => `/?support.pad_stiffness_n_m=${n}#sound`;
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  writeUrl(pad(1));
  assert.deepEqual(written, [url(1)], "a write not throttled is made at once");
  writeUrl(pad(2), { throttle: true });
  writeUrl(pad(3), { throttle: true });
  assert.deepEqual(written, [url(1)], "live writes right after one wait");
  flushUrl();
  assert.deepEqual(written, [url(1), url(3)], "flushUrl writes the last of them, not the one before");
  flushUrl();
  assert.equal(written.length, 2, "nothing is left to flush");
  writeUrl(pad(4), { throttle: true });
  await sleep(400);
  assert.deepEqual(written.at(-1), url(4), "a waiting write is made when the interval is over");
  writeUrl(pad(5), { throttle: true });
  writeUrl(pad(6));
  await sleep(400);
  assert.deepEqual(written.slice(-1), [url(6)], "a write at once replaces a waiting one, which is not made later");
  assert.equal(written.length, 4);
  delete globalThis.location;
  delete globalThis.history;
});
