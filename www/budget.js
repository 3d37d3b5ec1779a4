// The browser's budget: the core's cost model (wasm costEstimate) decides whether a run may start.
// A run above the budget is never started: not from a link, a preset, Run, Fig. 7 or a sweep (the
// core would refuse it with the same message). The message, which names the settings to lower,
// stands under Run until the parameters fit or it is dismissed.

import * as W from "./wasm.js";
import { $, el } from "./dom.js";
import { messageOf } from "./protocol.js";
import { setStatus } from "./status.js";

/**
 * The verdict of cost model `estimate` (a function of the parameters, or null if there is none) on
 * `params`: null if they fit, else {text, cost} (text: what is over and which settings to lower).
 */
export function budgetVerdict(estimate, params) {
  if (!estimate) return null;
  let c;
  try {
    c = estimate(params);
  } catch (e) {
    return { text: `its cost could not be estimated (${messageOf(e)})` };
  }
  if (c?.ok !== false) return null;
  // The core's message says what is over (time or memory, and the budget) and which settings to lower.
  return { text: typeof c.message === "string" && c.message ? c.message : "it is above what this browser tab may compute", cost: c };
}

/** null if `params` fit the browser's budget (or this build has no cost model), else {text, cost}. */
export const overBudget = (params) => budgetVerdict(W.has("costEstimate") ? W.costEstimate : null, params);

export const clearBudget = () => $("budget").replaceChildren();

/** Refuse a run above the budget: the message under Run, the status line says so. */
export function holdForBudget(over, { what = "This run" } = {}) {
  const dismiss = el("button", { type: "button", id: "budget-dismiss", className: "small", textContent: "Dismiss" });
  dismiss.addEventListener("click", () => {
    clearBudget();
    $("run").focus();
  });
  $("budget").replaceChildren(el("p", {}, `${what} was not started: ${over.text}.`), dismiss);
  setStatus("held", "Not run: above this browser's budget; lower the settings named under Run.", 0);
}
