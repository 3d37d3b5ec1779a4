// The numbers of a run: the headline strip and the sound-power tables (models (a)–(d) and their
// differences; the contact force band by band, time − frequency domain, 800–1800 Hz).

import { $, el, setText } from "./dom.js";
import { fmt } from "./charts.js";
import { durationText } from "./status.js";
import { differences, describeDifferences } from "./compare.js";

const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : NaN);
const db = (v, digits = 1) => (Number.isFinite(num(v)) ? num(v).toFixed(digits) : "–");
const signed = (v, digits = 1) => (Number.isFinite(v) ? `${v >= 0 ? "+" : "−"}${Math.abs(v).toFixed(digits)}` : "–");

/** The headline strip from the current run and the one it is compared with (`previous`: the pinned
 * baseline or the previous run, called `name`). */
export function renderHeadline(current, previous, runMs, name = "previous run") {
  const t = current?.track;
  const s = current?.simulation;
  $("h-fpp").textContent = t ? `${num(t.pinned_pinned_hz).toFixed(0)} Hz` : "–";
  const vl = s?.sleeper_passing_hz ?? t?.sleeper_passing_hz;
  $("h-vl").textContent = vl ? `${num(vl).toFixed(1)} Hz` : "–";
  $("h-lwa-time").textContent = s ? `${db(s.lwa_time_db)} dB(A)` : "–";
  $("h-lwa-freq").textContent = s ? `${db(s.lwa_freq_db)} dB(A)` : "–";
  $("h-lwa-diff").textContent = s ? `${signed(num(s.lwa_time_db) - num(s.lwa_freq_db))} dB` : "–";
  const p = previous?.simulation;
  $("h-delta-label").replaceChildren("Δ", el("var", {}, "L"), el("sub", {}, "WA"), ` vs ${name} (time / freq.)`);
  $("h-delta").textContent =
    s && p
      ? `${signed(num(s.lwa_time_db) - num(p.lwa_time_db))} / ${signed(num(s.lwa_freq_db) - num(p.lwa_freq_db))} dB`
      : "–";
  $("h-runtime").textContent = Number.isFinite(runMs) ? durationText(runMs) : "–";
  renderPassBy(s, current?.params);
}

/**
 * The comparison line and the baseline buttons: which run the results are compared with (`cmp`:
 * compare.js comparisonOf) and which parameters differ from it.
 */
export function renderComparison(current, cmp, pinnedAt = null) {
  const pinned = cmp?.label === "baseline";
  $("pin-baseline").disabled = !current;
  $("pin-baseline").textContent = pinned ? "Pin this run as the new baseline" : "Pin this run as baseline";
  $("clear-baseline").hidden = !pinned;
  const line = $("what-changed");
  line.dataset.compared = cmp?.run ? cmp.label : "";
  if (!current || !cmp?.run) {
    line.textContent = pinned ? "The baseline is pinned." : "";
    return;
  }
  const when = pinned && pinnedAt ? ` (pinned at ${pinnedAt.toLocaleTimeString()})` : "";
  const what = cmp.run === current ? "this run itself" : describeDifferences(differences(current.params, cmp.run.params));
  line.textContent = `Compared with the ${cmp.name}${when}: ${what}.`;
}

const CATEGORY = {
  "electric-locomotive": "electric locomotive",
  "diesel-locomotive": "diesel locomotive",
  emu: "EMU",
  dmu: "DMU",
  coach: "coach",
  wagon: "wagon",
};

/** The pass-by level on the headline, with the TSI limits of the category beside it (a reference:
 * they cover every source, the model's level only the track's part of rolling noise). */
function renderPassBy(s, params) {
  const level = num(s?.pass_by_laeq_db);
  $("h-passby").textContent = Number.isFinite(level) ? `${level.toFixed(1)} dB(A)` : "–";
  const ref = $("h-passby-tsi");
  const l80 = num(s?.tsi_limit_80_kmh_db);
  if (!Number.isFinite(level) || !Number.isFinite(l80)) {
    ref.textContent = s ? "not in this run" : "";
    return;
  }
  const l250 = num(s.tsi_limit_250_kmh_db);
  const who = CATEGORY[params?.pass_by?.vehicle_category] ?? "vehicle";
  const limits = Number.isFinite(l250) ? `${l80.toFixed(0)} dB at 80 km/h, ${l250.toFixed(0)} dB at 250 km/h` : `${l80.toFixed(0)} dB at 80 km/h`;
  ref.textContent = `TSI ${who} limit: ${limits}. Rail + sleepers only: no wheel radiation.`;
}

const MODELS = [
  ["lwa_freq_db", "(a) frequency domain, bay-mean receptance"],
  ["lwa_local_db", "(b) frequency domain, local receptance"],
  ["lwa_time_db", "(c) time domain"],
  ["lwa_smooth_db", "(d) smooth rail, time domain (parametric only)"],
  ["lwa_freq_per_metre_db", "(a) per metre of track, pass-by average (eq. 9)"],
  ["lwa_time_per_metre_db", "(c) per metre of track, pass-by average (eq. 9)"],
  ["lwa_sleeper_freq_db", "(a) sleepers"],
  ["lwa_sleeper_time_db", "(c) sleepers"],
  ["lwa_total_freq_db", "(a) rail + sleepers"],
  ["lwa_total_time_db", "(c) rail + sleepers"],
  ["lwa_train_time_per_metre_db", "(c) rail + sleepers, whole train per metre of track"],
];

const PASS_BY = [
  ["pass_by_laeq_db", "(c) L_pAeq,Tp at the microphone"],
  ["tel_db", "(c) TEL, transit exposure level"],
  ["pass_by_laeq_freq_db", "(a) L_pAeq,Tp at the microphone"],
  ["tel_freq_db", "(a) TEL, transit exposure level"],
];

const DIFFERENCES = [
  ["lwa_time_db", "lwa_freq_db", "(c) − (a): the time-domain excess"],
  ["lwa_local_db", "lwa_freq_db", "(b) − (a): receptance varying along the bay"],
  ["lwa_time_db", "lwa_local_db", "(c) − (b): speed, wheel feedback, non-linearity"],
  ["lwa_time_db", "lwa_smooth_db", "(c) − (d): roughness over parametric excitation"],
];

/** A table to show: its caption, column heads and rows of texts (the first cell of a row heads it). */
const table = (caption, head, rows) => ({ caption, head, rows });

/** What a table's cells are laid out as: the tables already shown are refilled if theirs is the same. */
const shapeOf = ({ head, rows }) => `${head.length}:${rows.map((r) => r.length).join(",")}`;

function tableNode(t) {
  const node = el("table", {},
    el("caption", {}, t.caption),
    el("thead", {}, el("tr", {}, ...t.head.map((h, i) => el("th", { scope: "col", className: i ? "n" : "" }, h)))),
    el("tbody", {}, ...t.rows.map((r) => el("tr", {}, el("th", { scope: "row" }, r[0]), ...r.slice(1).map((c) => el("td", { className: "n" }, c))))));
  node.dataset.shape = shapeOf(t);
  return node;
}

/**
 * Show `tables` in `box`. Tables of the same shapes as those shown (a rerun's, as a slider moves)
 * are refilled cell by cell, writing only the texts that changed; else they are built anew.
 */
function showTables(box, tables) {
  const shown = [...box.children];
  const same = shown.length === tables.length && shown.every((n, i) => n.tagName === "TABLE" && n.dataset.shape === shapeOf(tables[i]));
  if (!same) return box.replaceChildren(...tables.map(tableNode));
  tables.forEach((t, i) => {
    const node = shown[i];
    setText(node.caption, t.caption);
    [...node.tHead.rows[0].cells].forEach((c, j) => setText(c, t.head[j]));
    [...node.tBodies[0].rows].forEach((row, k) => [...row.cells].forEach((c, j) => setText(c, t.rows[k][j])));
  });
}

/** The L_WA tables and the band tables into `box`: this run beside `previous` (the pinned baseline
 * or the previous run, called `name`) and the difference. */
export function renderTables(box, current, previous, name = "previous run") {
  const s = current?.simulation;
  if (!s) {
    box.replaceChildren(el("p", { className: "muted" }, "No simulation yet."));
    return;
  }
  const p = previous?.simulation;
  const row = ([k, label]) => [label, db(s[k]), p ? db(p[k]) : "–", p ? signed(num(s[k]) - num(p[k])) : "–"];
  const lw = MODELS.map(row);
  const passBy = PASS_BY.map(row);
  // The comparison run's value in the same band (by nominal frequency: its band list may differ).
  const bandOf = (f, k) => {
    const j = p?.third_octave_nominal_hz?.indexOf(f) ?? -1;
    return j < 0 ? NaN : num(p[k]?.[j]);
  };
  const power = [];
  s.third_octave_nominal_hz.forEach((f, i) => {
    const at = (k) => num(s[k]?.[i]);
    const total = at("lw_third_octave_total_time_db");
    const before = bandOf(f, "lw_third_octave_total_time_db");
    power.push([`${fmt(f)} Hz`, ...["lw_third_octave_time_db", "lw_third_octave_sleeper_time_db", "lw_third_octave_total_time_db",
      "lw_third_octave_freq_db", "lw_third_octave_sleeper_freq_db", "lw_third_octave_total_freq_db"].map((k) => db(at(k))),
    db(before), signed(total - before)]);
  });
  const diff = DIFFERENCES.map(([a, b, label]) => {
    const now = num(s[a]) - num(s[b]);
    const before = p ? num(p[a]) - num(p[b]) : NaN;
    return [label, signed(now), p ? signed(before) : "–", p ? signed(now - before) : "–"];
  });
  const bands = [];
  s.third_octave_nominal_hz.forEach((f, i) => {
    if (f < 800 || f > 1800) return;
    const c = num(s.force_level_third_octave_db[i]);
    const a = num(s.force_level_third_octave_freq_db[i]);
    const b = num(s.force_level_third_octave_local_db[i]);
    const before = bandOf(f, "force_level_third_octave_db");
    bands.push([`${fmt(f)} Hz`, db(c), db(a), db(b), signed(c - a), signed(c - b), db(before), signed(c - before)]);
  });
  showTables(box, [
    table("A-weighted sound power per wheel, 50 Hz – 5 kHz (dB(A) re 1 pW; per metre: dB(A) re 1 pW/m)", ["model", "this run", name, "Δ"], lw),
    table("Differences between the models (dB)", ["difference", "this run", name, "Δ"], diff),
    table("Contact force band by band, 800–1800 Hz (1/3 octave, dB re 1 N)",
      ["band", "(c) time", "(a) freq.", "(b) local", "(c) − (a)", "(c) − (b)", `(c) ${name}`, `Δ (c) vs ${name}`], bands),
    table("Sound power per wheel band by band, rail and sleepers (1/3 octave, dB re 1 pW)",
      ["band", "(c) rail", "(c) sleepers", "(c) total", "(a) rail", "(a) sleepers", "(a) total", `(c) total, ${name}`, `Δ (c) total vs ${name}`], power),
    table("Pass-by of the train, rail + sleepers (dB(A) re 20 µPa; no wheel radiation)", ["level", "this run", name, "Δ"], passBy),
  ]);
}

// ---- Warnings: caveats that travel with a result (`warnings: [{code, message}]` in the simulation
// and track reports; older exports have none) --------------------------------------------------------

/** What is wrong with a report's `warnings` field, or null (absent is fine). */
export function warningProblem(report) {
  const w = report?.warnings;
  if (w === undefined || w === null) return null;
  if (!Array.isArray(w)) return "warnings must be a list of {code, message}";
  const i = w.findIndex((x) => !x || typeof x !== "object" || typeof x.code !== "string" || typeof x.message !== "string");
  return i < 0 ? null : `warnings[${i}] must be {code: text, message: text}`;
}

/** The warnings of a run, track first, without repeats: [{part, code, message}]. */
export function warningsOf(current) {
  const out = [];
  const seen = new Set();
  for (const part of ["track", "simulation"]) {
    const list = current?.[part]?.warnings;
    if (!Array.isArray(list)) continue;
    for (const w of list) {
      if (!w || typeof w.message !== "string") continue;
      const code = typeof w.code === "string" ? w.code : "";
      const key = `${code}\n${w.message}`;
      if (seen.has(key)) continue;
      seen.add(key);
      out.push({ part, code, message: w.message });
    }
  }
  return out;
}

/** The warnings of `current` into #warnings (a polite live region: a heading and a list, or nothing). */
export function renderWarnings(current) {
  const list = warningsOf(current);
  const box = $("warnings");
  box.dataset.count = String(list.length);
  if (!list.length) {
    box.replaceChildren();
    return;
  }
  const title = list.length === 1 ? "1 warning about these results" : `${list.length} warnings about these results`;
  box.replaceChildren(
    el("h2", { id: "warnings-title", className: "warnings-title" }, title),
    el("ul", { id: "warnings-list" }, ...list.map((w) => {
      const li = el("li", {}, w.message);
      li.dataset.code = w.code;
      li.dataset.part = w.part;
      return li;
    })),
  );
}
