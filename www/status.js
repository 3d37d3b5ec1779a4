// The status line under Run: state.status (mirrored on <body data-status>), the stage text and
// progress bar, which buttons are enabled, the elapsed-time clock, and the error message above the
// charts.

import { state } from "./state.js";
import { $, setText } from "./dom.js";

/** Set state.status and show it: `stage` text, progress `fraction` (0 … 1, null: indeterminate). */
export function setStatus(status, stage = "", fraction = null) {
  state.status = status;
  // Written only when they change: the status is on <body>, which the page's CSS selects on, and
  // a run's progress comes many times a second.
  if (document.body.dataset.status !== status) document.body.dataset.status = status;
  const bar = $("progress");
  if (fraction === null) bar.removeAttribute("value");
  else if (bar.value !== fraction) bar.value = fraction;
  setText($("stage"), stage);
  const busy = !!state.job;
  $("run").disabled = busy || status === "loading";
  $("run").setAttribute("aria-busy", String(busy));
  $("cancel").disabled = !busy;
  if ($("fig7-run")) $("fig7-run").disabled = busy || status === "loading";
  $("export").disabled = !state.current;
}

/** The message above the charts ("" clears it). */
export function setError(message) {
  $("error").textContent = message;
}

let elapsedTimer = 0;
/** Show the seconds since `t0` (performance.now()), ten times a second, until stopElapsed(). */
export function startElapsed(t0) {
  clearInterval(elapsedTimer);
  const tick = () => ($("elapsed").textContent = `${((performance.now() - t0) / 1000).toFixed(1)} s`);
  tick();
  elapsedTimer = setInterval(tick, 100);
}
export const stopElapsed = () => clearInterval(elapsedTimer);

export const PART_LABELS = { track: "track", wheel: "wheel", simulation: "rolling simulation" };

/** A run's duration for the page: "48 ms" under a second (a rerun), else "1.2 s". */
export const durationText = (ms) => (ms < 1000 ? `${Math.round(ms)} ms` : `${(ms / 1000).toFixed(1)} s`);

/** The stage text of a progress message {part, stage, fraction}: "track: ESD1 … 40 %". */
export const progressText = (m, prefix = "") =>
  `${prefix}${m.part ? `${PART_LABELS[m.part]}: ` : ""}${m.stage} … ${Math.round(m.fraction * 100)} %`;
