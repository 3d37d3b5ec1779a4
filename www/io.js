// Export and import of runs: the current run as a JSON file ({format: "rollnoise-run", version 1,
// params, track, wheel, simulation, timings, presets, roughness_import}: the last two as the command
// line's simulate output has them: the track-component presets chosen, and the measured roughness
// file's report or null), and such a file read back: its parameters into the
// form, and its results shown if every part passes the wasm checks. exportDocument and readExport
// are the pure parts.

import * as W from "./wasm.js";
import * as P from "./params.js";
import { fillForm } from "./form.js";
import { download } from "./charts.js";
import { warningProblem } from "./results.js";
import { messageOf } from "./protocol.js";
import { state, adoptRun } from "./state.js";
import { setStatus, setError } from "./status.js";
import { writeUrl } from "./url.js";
import { markChanged, updateStale, showResults } from "./run.js";

export const FORMAT = "rollnoise-run";
export const MAX_IMPORT_BYTES = 100e6;

/** The export of completed run `c` ({params, track, wheel, simulation, timings, presets?,
 * roughness_import?}) at `date`. */
export const exportDocument = (c, date = new Date()) => ({
  format: FORMAT,
  version: 1,
  exported: date.toISOString(),
  params: c.params,
  track: c.track,
  wheel: c.wheel,
  simulation: c.simulation,
  timings: c.timings,
  presets: c.presets ?? [],
  roughness_import: c.roughness_import ?? null,
});

/**
 * The JSON text of export document `doc`. A simulation report from the Worker holds its spectra as
 * Float64Arrays (src/wasm.rs TypedArrays), which are written as the arrays of numbers that the
 * command line's JSON holds (JSON.stringify alone would write each as an object of indices).
 */
export const exportText = (doc) => JSON.stringify(doc, (_key, v) => (v instanceof Float64Array ? Array.from(v) : v));

/** Download the current run as rollnoise-run.json. */
export function exportRun() {
  const c = state.current;
  if (!c) return;
  download("rollnoise-run.json", new Blob([exportText(exportDocument(c))], { type: "application/json" }));
}

/** Why a file of `size` bytes named `name` is not read, or null. */
export const sizeProblem = ({ name, size }) =>
  // A run export is a few MB; a file far larger is not read (it would only hold the tab's memory).
  size > MAX_IMPORT_BYTES ? `Import: ${name} is ${(size / 1e6).toFixed(0)} MB; a run export is a few MB, at most ${MAX_IMPORT_BYTES / 1e6} MB are read.` : null;

const notJson = (name, e) => `Import: ${name} is not JSON (${messageOf(e)}).`;

/**
 * Read the text of exported file `name` on top of `defaults`. Returns {error} (the whole message), or
 * {params, doc, parts, problems}: the validated parameters, the document, the result parts present
 * in it and what is wrong with them (a part is kept only if none is). `check.validate` and
 * `check.checkReport` are wasm's (they throw).
 */
export function readExport(name, text, defaults, check = W) {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    return { error: notJson(name, e) };
  }
  if (doc?.format !== FORMAT || !doc.params) return { error: `Import: ${name} is not a rollnoise run export (no "format": "${FORMAT}").` };
  // A run of the command line driven by a measured profile (--roughness-drive profile): the page
  // runs roughness from spectra only, so it says so rather than run something else.
  if (doc.params.roughness?.profile !== undefined && doc.params.roughness?.profile !== null) {
    return { error: `Import: ${name} is driven by a measured roughness profile (roughness.profile, the command line's --roughness-drive profile); the page runs roughness from a spectrum only: run this file with the command line (rollnoise simulate --params), or import the profile file itself in "Measured roughness file" to use its spectrum.` };
  }
  const m = P.merged(doc.params, defaults);
  if (m.error) return { error: `Import: the parameters in ${name} are invalid: ${m.error}` };
  const params = m.params;
  try {
    check.validate(params);
  } catch (e) {
    return { error: `Import: the parameters in ${name} are invalid: ${messageOf(e)}` };
  }
  // The results, if any: every part checked (wasm checkReport: keys, lengths, finite axes; and the
  // warnings' form) before it is kept, so that a damaged file is refused here, not on every redraw.
  const parts = ["track", "wheel", "simulation"].filter((k) => doc[k] !== undefined && doc[k] !== null);
  const problems = [];
  for (const k of parts) {
    try {
      check.checkReport(k, doc[k]);
      const w = warningProblem(doc[k]);
      if (w) problems.push(`${k} report: ${w}`);
    } catch (e) {
      problems.push(messageOf(e));
    }
  }
  return { params, doc, parts, problems };
}

/** Import exported `file` (a File): its parameters into the form, its results if they pass. */
export async function importRun(file) {
  if (state.job) return setError("Import: a run is going on; wait for it or cancel it first.");
  const tooLarge = sizeProblem(file);
  if (tooLarge) return setError(tooLarge);
  let text;
  try {
    text = await file.text();
  } catch (e) {
    return setError(notJson(file.name, e));
  }
  const r = readExport(file.name, text, state.defaults);
  if (r.error) return setError(r.error);
  const { params, doc, parts, problems } = r;
  setError("");
  fillForm(params);
  if (parts.length === 3 && !problems.length) {
    adoptRun(params, doc);
    showResults();
    setStatus("done", `Imported ${file.name}: parameters and results restored.`, 1);
  } else {
    markChanged(params);
    updateStale(params);
    if (problems.length) {
      setError(`Import: the results in ${file.name} cannot be shown (the file is damaged, or from another version) and were not loaded: ${problems.join("; ")}. ` +
        "Its parameters are in the form: press Run to compute them again.");
      setStatus("ready", `Imported the parameters of ${file.name} (its results cannot be shown): press Run.`, 0);
    } else if (parts.length) {
      setStatus("ready", `Imported the parameters of ${file.name} (its results are incomplete: ${parts.join(", ")} only): press Run.`, 0);
    } else {
      setStatus("ready", `Imported the parameters of ${file.name} (no results in it): press Run.`, 0);
    }
  }
  writeUrl(params);
}
