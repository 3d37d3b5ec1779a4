// The parameter form in the DOM: one field per entry of params.js GROUPS (label with the unit,
// input, message), reading it back as SI parameters, and marking invalid or changed fields.

import { validate } from "./wasm.js";
import * as P from "./params.js";
import { $, el, setText, symbolNode } from "./dom.js";
import { messageOf } from "./protocol.js";
import { recognise, showProvenance } from "./components.js";

function fieldNode(f) {
  const id = P.inputId(f.key);
  const msg = el("span", { className: "msg", id: `${id}-msg` });
  const unit = f.unit && f.unit !== "–" ? el("span", { className: "unit" }, ` (${f.unit})`) : f.unit === "–" ? el("span", { className: "unit" }, " (–)") : null;
  const label = el("label", { htmlFor: id }, f.label, f.symbol ? " " : "", f.symbol ? symbolNode(f.symbol) : null, unit);
  let input;
  if (f.kind === "select") {
    input = el("select", { id, name: f.key }, ...f.options.map(([v, text]) => el("option", { value: v }, text)));
  } else if (f.kind === "checkbox") {
    input = el("input", { id, name: f.key, type: "checkbox" });
  } else if (f.kind === "spectrum") {
    input = el("textarea", { id, name: f.key, rows: 4, spellcheck: false, placeholder: "e.g.\n100 -5\n50 -8\n25 -12" });
  } else {
    // The spinner (arrow keys) moves by the schema's step in display units (0.005 for a loss factor, 50
    // MN/m for pads); the form is `novalidate`, so a value between steps is still accepted.
    input = el("input", { id, name: f.key, type: "number", step: f.kind === "integer" ? "1" : String(f.step), inputMode: f.kind === "integer" ? "numeric" : "decimal", required: !f.auto });
    if (f.auto) {
      input.placeholder = "auto";
      input.dataset.auto = "true";
    }
  }
  const slider = P.isLive(f) ? sliderNode(f, id, input) : null;
  input.title = `${f.key}${f.scale && f.scale !== 1 ? " (converted to SI)" : ""}${f.auto ? "; leave empty for automatic (chosen from the physics), or enter a value to override" : ""}`;
  input.setAttribute("aria-describedby", msg.id);
  const cls = `field ${f.kind}`;
  return f.kind === "checkbox"
    ? el("div", { className: cls, id: `field-${id}` }, input, label, msg)
    : el("div", { className: cls, id: `field-${id}` }, label, input, ...(slider ?? []), msg);
}

/**
 * The live slider of field `f` beside its number box `input` (params.js LIVE): moving it writes a
 * round display value into the box (the form's `input` event then reruns: main.js); typing in the
 * box moves it.
 */
function sliderNode(f, id, input) {
  const slider = el("input", { type: "range", id: `${id}-slider`, className: "live", min: 0, max: P.SLIDER_STEPS, step: 1 });
  slider.dataset.live = f.key;
  const unit = f.unit && f.unit !== "–" ? ` ${f.unit}` : "";
  slider.title = `Drag to rerun as you go (${f.label} keeps the track, so only the rolling run is redone)`;
  slider.addEventListener("input", () => {
    const v = P.sliderValue(f, slider.valueAsNumber);
    input.value = String(v);
    slider.setAttribute("aria-valuetext", `${v}${unit}`);
  });
  input.addEventListener("input", () => syncSlider(f));
  const label = el("label", { htmlFor: slider.id, className: "sr-only" }, `${f.label}${unit ? ` (${f.unit})` : ""}, live: reruns as it moves`);
  return [label, slider];
}

/** Put the slider of live field `f` where its number box says (unchanged if the box holds no number). */
function syncSlider(f) {
  const slider = $(`${P.inputId(f.key)}-slider`);
  const x = $(P.inputId(f.key)).valueAsNumber;
  if (!slider || !Number.isFinite(x)) return;
  slider.value = String(P.sliderPosition(f, P.toSI(f, x)));
  slider.setAttribute("aria-valuetext", `${x}${f.unit && f.unit !== "–" ? ` ${f.unit}` : ""}`);
}

/** Build the fieldsets of GROUPS and the preset buttons; `onPreset(preset)`, `onReset()` on clicks. */
export function buildForm({ onPreset, onReset }) {
  const box = $("fields");
  for (const g of P.GROUPS) {
    const fields = g.fields.map(fieldNode);
    if (g.advanced) {
      box.append(el("details", { className: "group", id: `group-${g.id}` }, el("summary", {}, g.legend), el("fieldset", {}, el("legend", { className: "sr-only" }, g.legend), ...fields)));
    } else {
      box.append(el("fieldset", { className: "group", id: `group-${g.id}` }, el("legend", {}, g.legend), ...fields));
    }
  }
  for (const p of P.PRESETS) {
    const b = el("button", { type: "button", id: `preset-${p.id}`, className: "small", textContent: p.label, title: p.help });
    b.addEventListener("click", () => onPreset(p));
    $("presets").append(b);
  }
  const reset = el("button", { type: "button", id: "reset", className: "small", textContent: "Reset to defaults", title: "Every parameter back to Table 1 and the model defaults." });
  reset.addEventListener("click", onReset);
  $("presets").append(reset);
}

let filled = false;

/** Show SI parameters in the form (display units). */
export function fillForm(params) {
  // The form's values before the fill (on top of `params` where a box holds no valid entry).
  const before = filled ? readForm(params).params : null;
  filled = true;
  for (const f of P.FIELDS) {
    const input = $(P.inputId(f.key));
    if (f.kind === "spectrum") input.value = P.spectrumText(params);
    else if (f.kind === "checkbox") input.checked = !!P.getPath(params, f.key);
    else if (f.kind === "select") input.value = P.getPath(params, f.key);
    else if (P.getPath(params, f.key) === null) {
      // Automatic (an optional value): an empty box with the placeholder "auto".
      input.value = "";
      input.dataset.shown = "";
      input.dataset.si = "";
    } else {
      // Remember the exact SI value shown, so that an untouched box gives it back unrounded.
      input.value = String(P.clean(P.toDisplay(f, P.getPath(params, f.key))));
      input.dataset.shown = input.value;
      input.dataset.si = String(P.getPath(params, f.key));
    }
    if (P.isLive(f)) syncSlider(f);
  }
  syncSpectrumVisibility();
  recognise(params, before);
  showProvenance(params);
}

/** The form as SI parameters on top of `defaults`; errors [{key, message}] for boxes that do not
 * hold a valid entry. */
export function readForm(defaults) {
  const params = structuredClone(defaults);
  const errors = [];
  for (const f of P.FIELDS) {
    const input = $(P.inputId(f.key));
    if (f.kind === "select") P.setPath(params, f.key, input.value);
    else if (f.kind === "checkbox") P.setPath(params, f.key, input.checked);
    else if (f.kind === "spectrum") {
      const s = P.parseSpectrum(input.value);
      if (s.error) errors.push({ key: f.key, message: s.error });
      else {
        params.roughness.custom_wavelengths_mm = s.wavelengths;
        params.roughness.custom_levels_db = s.levels;
      }
    } else if (P.isAuto(f, defaults) && input.value.trim() === "" && !input.validity.badInput) {
      P.setPath(params, f.key, null); // automatic
    } else {
      const x = input.valueAsNumber;
      if (!Number.isFinite(x)) errors.push({ key: f.key, message: `${f.key}: enter a number${f.unit && f.unit !== "–" ? ` (in ${f.unit})` : ""}` });
      else if (f.kind === "integer" && !(Number.isInteger(x) && x >= 0)) errors.push({ key: f.key, message: `${f.key}: enter a whole number ≥ 0` });
      else if (input.value === input.dataset.shown) P.setPath(params, f.key, Number(input.dataset.si));
      else P.setPath(params, f.key, f.kind === "integer" ? x : P.toSI(f, x));
    }
  }
  return { params, errors };
}

/**
 * Show in the placeholder of every optional field what the last run chose automatically, from the
 * simulation report's `grid` (e.g. "auto (last run: 128)"); plain "auto" without one.
 */
export function showAutoValues(grid) {
  for (const f of P.FIELDS.filter((x) => x.auto)) {
    const input = $(P.inputId(f.key));
    const v = grid?.[f.key.split(".").pop()];
    input.placeholder = typeof v === "number" && Number.isFinite(v) ? `auto (last run: ${P.clean(P.toDisplay(f, v), 6)})` : "auto";
  }
}

/**
 * The form error of a thrown wasm error: {key, message} with the key of the field it is about (null
 * for none) and, for an invalid parameter, the message in the form's units. wasm puts the structured
 * description {field, label, unit, allowed, message, si_message} (src/schema.rs ErrorDetail) on the
 * Error as `detail`; a worker passes it on as `detail` of its error message.
 */
export function formError(e) {
  const detail = e?.detail ?? null;
  const key = detail?.field ? (P.fieldByKey(detail.field)?.key ?? null) : null;
  return { key, message: detail?.message ?? messageOf(e) };
}

/** Read and validate (wasm) the form: {params} or {errors}. Marks every invalid field in place if `mark`. */
export function checkForm(defaults, { mark = true } = {}) {
  const { params, errors } = readForm(defaults);
  if (!errors.length) {
    try {
      validate(params);
    } catch (e) {
      errors.push(formError(e));
    }
  }
  if (mark) markFields(errors);
  return errors.length ? { errors } : { params };
}

/** Mark the fields of `errors` [{key, message}] invalid, with the message next to them; clear the rest. */
export function markFields(errors) {
  for (const f of P.FIELDS) {
    const id = P.inputId(f.key);
    const e = errors.find((x) => x.key === f.key);
    const input = $(id);
    if (e) input.setAttribute("aria-invalid", "true");
    else input.removeAttribute("aria-invalid");
    setText($(`${id}-msg`), e ? e.message : "");
    if (e) input.closest("details")?.setAttribute("open", "");
  }
  const general = errors.filter((e) => !e.key).map((e) => e.message);
  $("form-error").textContent = general.length ? `Invalid parameters: ${general.join("; ")}` : "";
}

/** The custom spectrum box only when the custom spectrum is chosen. */
export function syncSpectrumVisibility() {
  const custom = $(P.inputId("roughness.spectrum")).value === "custom";
  $(`field-${P.inputId("roughness.custom")}`).hidden = !custom;
}

/** Mark the fields whose value differs from `shown` (the parameters of the results on screen). */
export function markChanged(params, shown) {
  for (const f of P.FIELDS) {
    const keys = f.kind === "spectrum" ? ["roughness.custom_wavelengths_mm", "roughness.custom_levels_db"] : [f.key];
    const changed = !!shown && keys.some((k) => JSON.stringify(P.getPath(params, k)) !== JSON.stringify(P.getPath(shown, k)));
    $(`field-${P.inputId(f.key)}`).classList.toggle("changed", changed);
  }
}
