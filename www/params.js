// The parameter form: groups of fields in display units (MN/m, km/h, …), conversion to and from the
// SI parameter object of src/params.rs, presets, and the parameter state in the page's URL.
//
// SI value = display value × scale. Every key of the parameter object has one field here, so the
// form holds the full state. No wasm here: `validate` is passed in where needed.

// The fields come from the core's parameter schema (src/schema.rs, generated into www/schema.js):
// key, label, symbol, display unit and scale, range, and what a change makes stale. Field kinds:
// number | integer | select | checkbox | spectrum (the custom roughness table, standing for the two
// lists of `leaves`). A field with `auto: true` is optional (its default is null: chosen from the
// physics by the core): an empty box is null in the parameter object, a number is an override.
import { SCHEMA } from "./schema.js";

/** The form's groups, each with its fields, in order. */
export const GROUPS = SCHEMA.groups.map((g) => ({ ...g, fields: SCHEMA.fields.filter((f) => f.group === g.id) }));

export const FIELDS = GROUPS.flatMap((g) => g.fields);
/** The field of dotted key `key`: its own key, or one of the lists the spectrum table stands for. */
export const fieldByKey = (key) => FIELDS.find((f) => f.key === key || f.leaves.includes(key));

/** Whether field `f` may be left empty (null: chosen automatically): its default is null. */
export const isAuto = (f, defaults) => (f.kind === "number" || f.kind === "integer") && getPath(defaults, f.key) === null;

/** Numeric fields that a sweep may vary (not integers, not choices). */
export const SWEEPABLE = FIELDS.filter((f) => f.kind === "number");

// ---- Paths and numbers --------------------------------------------------------------------------
export const getPath = (obj, key) => key.split(".").reduce((o, k) => o?.[k], obj);
export function setPath(obj, key, value) {
  const parts = key.split(".");
  const last = parts.pop();
  parts.reduce((o, k) => o[k], obj)[last] = value;
}
export const clean = (x, digits = 12) => Number(Number(x).toPrecision(digits));

/**
 * The SI value of display value `x` of field `f`: × scale, rounded to 15 digits so that 300 MN/m is
 * exactly 3e8 N/m; a unit given as a divisor (km/h: m/s × 3.6) divides instead, so that 150 km/h is
 * 150/3.6 m/s to the last bit, as in a link written `speed_m_s=${150 / 3.6}`.
 */
export const toSI = (f, x) => (f.divisor ? x / f.divisor : clean(x * f.scale, 15));

/** The display value of SI value `si` of field `f`, the inverse of `toSI` (km/h by its divisor). */
export const toDisplay = (f, si) => (f.divisor ? si * f.divisor : si / f.scale);

/** JSON's number syntax, as the command line reads `--set` values and numeric flags. */
const JSON_NUMBER = /^-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?$/;

/**
 * A number written as the command line takes it: 20, -1, 0.5, 2.1e11 (surrounding spaces allowed).
 * NaN for anything else: empty text, hex (0x10), Infinity, NaN, .5, 1,5, trailing junk, or a number
 * beyond ±1.8e308. (JavaScript's Number() would take "", "0x10", " 0b11 " and "Infinity".)
 */
export function parseNumber(text) {
  const t = String(text).trim();
  if (!JSON_NUMBER.test(t)) return NaN;
  const x = Number(t);
  return Number.isFinite(x) ? x : NaN;
}
export const inputId = (key) => `f-${key.replaceAll(".", "-")}`;

/** Every leaf of a parameter object as [dotted key, value] (arrays are leaves). */
export function leaves(obj, prefix = "") {
  return Object.entries(obj).flatMap(([k, v]) =>
    v && typeof v === "object" && !Array.isArray(v) ? leaves(v, `${prefix}${k}.`) : [[`${prefix}${k}`, v]],
  );
}

export const sameParams = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// ---- Custom spectrum text: one "wavelength_mm level_db" pair per line ----------------------------
export function spectrumText(p) {
  const w = p.roughness.custom_wavelengths_mm;
  return w.map((x, i) => `${x} ${p.roughness.custom_levels_db[i]}`).join("\n");
}

/** Parse the custom spectrum box; returns {wavelengths, levels} or {error}. */
export function parseSpectrum(text) {
  const wavelengths = [];
  const levels = [];
  const lines = text.split("\n").map((l) => l.trim()).filter((l) => l && !l.startsWith("#"));
  for (const [i, line] of lines.entries()) {
    const parts = line.split(/[\s,;]+/).map(parseNumber);
    if (parts.length !== 2 || !parts.every(Number.isFinite)) {
      return { error: `line ${i + 1} "${line}": expected a wavelength in mm and a level in dB` };
    }
    wavelengths.push(parts[0]);
    levels.push(parts[1]);
  }
  return { wavelengths, levels };
}

// ---- Presets: overrides of SI values, applied on top of the defaults or the current form ---------
const TABLE1_KEYS = ["rail.", "support.", "wheel.mass_kg", "wheel.preload_n", "speed_m_s"];

export const PRESETS = [
  {
    id: "table1",
    label: "Table 1 (stiff pads)",
    help: "Rail, supports, wheel and speed of Table 1 (K_p = 1000 MN/m); roughness and numerics kept.",
    apply: (p, d) => copyKeys(p, d, TABLE1_KEYS),
  },
  {
    id: "soft",
    label: "Soft pads",
    help: "Table 1 with soft rail pads, K_p = 100 MN/m.",
    apply: (p, d) => {
      copyKeys(p, d, TABLE1_KEYS);
      p.support.pad_stiffness_n_m = 100e6;
    },
  },
  {
    id: "smooth",
    label: "Smooth rail",
    help: "No roughness: only parametric excitation by the sleepers remains.",
    apply: (p) => {
      p.roughness.spectrum = "smooth";
    },
  },
  {
    id: "tsi-10",
    label: "TSI − 10 dB",
    help: "Roughness 10 dB below the TSI (ISO 3095) limit.",
    apply: (p) => {
      p.roughness.spectrum = "iso3095";
      p.roughness.offset_db = -10;
    },
  },
];

function copyKeys(target, source, prefixes) {
  for (const [key, value] of leaves(source)) {
    if (prefixes.some((pre) => key === pre || (pre.endsWith(".") && key.startsWith(pre)))) {
      setPath(target, key, structuredClone(value));
    }
  }
}

// ---- URL: the parameters that differ from the defaults as dotted key=SI value --------------------
// e.g. ?support.pad_stiffness_n_m=100000000&roughness.spectrum=smooth (the keys of the command
// line's --set); arrays as comma-separated numbers.

export function toQuery(params, defaults) {
  const d = new Map(leaves(defaults));
  const out = [];
  for (const [key, value] of leaves(params)) {
    if (JSON.stringify(value) === JSON.stringify(d.get(key))) continue;
    // Commas stay readable; URLSearchParams (which reads it back) accepts them. An optional value
    // left automatic where the default is a number (not so with current cores) is written "auto".
    const text = value === null ? "auto" : Array.isArray(value) ? value.join(",") : String(value);
    out.push(`${key}=${encodeURIComponent(text).replaceAll("%2C", ",")}`);
  }
  return out.join("&");
}

/** A possibly partial parameter object (an imported file) on top of the defaults: {params} or {error}. */
export function merged(partial, defaults) {
  const params = structuredClone(defaults);
  const d = new Map(leaves(defaults));
  for (const [key, value] of leaves(partial)) {
    if (!d.has(key)) return { error: `${key}: no such parameter` };
    setPath(params, key, structuredClone(value));
  }
  return { params };
}

/** Text echoed in a message: at most 80 characters. */
const short = (s) => ([...s].length > 80 ? `${[...s].slice(0, 79).join("")}…` : s);

/**
 * Parameters from a query string, on top of the defaults. Returns {params} or {error}; the result
 * still has to pass wasm `validate`.
 */
export function fromQuery(search, defaults) {
  const params = structuredClone(defaults);
  const d = new Map(leaves(defaults));
  const seen = new Set();
  for (const [key, raw] of new URLSearchParams(search)) {
    if (!d.has(key)) return { error: `${short(key)}: no such parameter` };
    if (seen.has(key)) return { error: `${key} is given twice in the link: give it once` };
    seen.add(key);
    const def = d.get(key);
    let value;
    const optional = def === null || fieldByKey(key)?.auto;
    if (optional && ["", "auto"].includes(raw.trim())) {
      // An optional numeric value (default null): empty or "auto" is automatic.
      setPath(params, key, null);
      continue;
    }
    if (Array.isArray(def)) value = raw.trim() === "" ? [] : raw.split(",").map(parseNumber);
    else if (typeof def === "number" || def === null) value = parseNumber(raw);
    else if (typeof def === "boolean") value = raw === "true" ? true : raw === "false" ? false : null;
    else value = raw;
    const bad = value === null || (typeof value === "number" && !Number.isFinite(value)) || (Array.isArray(value) && !value.every(Number.isFinite));
    if (bad) return { error: `${key} = "${short(raw)}" in the link: not a ${typeof def === "boolean" ? "true/false" : Array.isArray(def) ? "list of numbers (20,-1,0.5,2.1e11)" : "number (write it as 20, -1, 0.5 or 2.1e11)"}` };
    setPath(params, key, value);
  }
  return { params };
}

// ---- Live sliders: the fields whose change keeps the track ---------------------------------------
// A numeric field whose change invalidates neither the rail kernels nor ESD1 (the schema's
// `invalidates`) reruns in a fraction of the track's time, so it gets a slider that reruns as it is
// dragged. The slider has SLIDER_STEPS positions over the field's range: logarithmic when the range
// spans a factor of 20 or more (wheel mass 50 … 5000 kg), else linear; a position gives a round
// display value (the schema's step on a linear slider, 3 significant digits on a log one).

export const SLIDER_STEPS = 1000;

/** Whether field `f` gets a live slider. */
export const isLive = (f) =>
  f.kind === "number" && Number.isFinite(f.min) && Number.isFinite(f.max) && !f.invalidates.kernel_tables && !f.invalidates.esd1;

/** The live fields, in form order. */
export const LIVE = FIELDS.filter(isLive);

const sliderIsLog = (f) => f.min > 0 && f.max / f.min >= 20;

/** The slider position (0 … SLIDER_STEPS) of SI value `si` of field `f`, clamped to the range. */
export function sliderPosition(f, si) {
  const t = sliderIsLog(f) ? Math.log(si / f.min) / Math.log(f.max / f.min) : (si - f.min) / (f.max - f.min);
  return Math.round(Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * SLIDER_STEPS);
}

/** The display value at slider position `pos` of field `f`: round, and inside the range. */
export function sliderValue(f, pos) {
  const t = Math.min(1, Math.max(0, pos / SLIDER_STEPS));
  const [lo, hi] = [toDisplay(f, f.min), toDisplay(f, f.max)];
  let v;
  if (sliderIsLog(f)) v = clean(lo * (hi / lo) ** t, 3);
  else v = clean(Math.round((lo + t * (hi - lo)) / f.step) * f.step, 12);
  // Rounding may step just outside the range: the nearest bound (itself round) instead.
  return Math.min(clean(hi, 12), Math.max(clean(lo, 12), v));
}
