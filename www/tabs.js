// The result tabs (story.js TABS, in the order of the paper's story) and the chart views placed in
// them: each wasm chart that this wasm module offers, the Fig. 7 chart with its button, the sweep,
// the Listen section (listen.js), the sound tables and the wheel's provenance; keyboard navigation of the tab list and the selected
// tab in the URL's hash. The views go into page.views, in tab order.

import { chartNames } from "./wasm.js";
import { TABS, UNPLACED_TAB } from "./story.js";
import { $, el } from "./dom.js";
import { ChartView } from "./charts.js";
import { buildSweep } from "./sweep.js";
import { state, page } from "./state.js";
import { overBudget } from "./budget.js";
import { checkForm, runFig7 } from "./run.js";
import { comparisonOf } from "./compare.js";
import { buildAnimation } from "./animation.js";
import { buildListen } from "./listen.js";

/**
 * What a wasm chart of `kind` draws: the pending or current report, and as its reference (faint,
 * dashed) the pinned baseline, else the previous run (while a run is going: the last completed one).
 */
function wasmSource(kind) {
  return () => {
    const pending = state.pending?.[kind];
    const report = pending ?? state.current?.[kind];
    if (!report) return null;
    const cmp = state.baseline ? comparisonOf(state) : { run: pending ? state.current : state.previous, label: "previous" };
    const ref = cmp.run?.[kind];
    const reference = state.showReference && ref && ref !== report ? ref : null;
    return { report, reference, referenceLabel: reference ? cmp.label : null };
  };
}

/** Build the tab list and the panels with their charts (call once, after the wasm is loaded). */
export function buildTabs() {
  const { views } = page;
  const names = { track: chartNames("track"), wheel: chartNames("wheel"), simulation: chartNames("simulation"), js: ["fig7"] };
  const tablist = $("tabs");
  for (const tab of TABS) {
    const button = el("button", { type: "button", id: `tab-${tab.id}`, textContent: tab.title, tabIndex: -1 });
    button.setAttribute("role", "tab");
    button.setAttribute("aria-controls", `panel-${tab.id}`);
    button.addEventListener("click", () => selectTab(tab.id, true));
    tablist.append(button);
    const panel = el("div", { id: `panel-${tab.id}`, className: "panel", hidden: true });
    panel.setAttribute("role", "tabpanel");
    panel.setAttribute("aria-labelledby", button.id);
    if (tab.intro) panel.append(el("p", { className: "intro" }, tab.intro));
    const grid = el("div", { className: "chart-grid" });
    panel.append(grid);
    for (const [kind, name, title] of tab.charts) {
      if (!names[kind].includes(name)) continue; // the wasm module does not offer this chart
      const view = kind === "js" ? fig7View() : new ChartView({ id: name, kind, name, title, source: wasmSource(kind) });
      view.tab = tab.id;
      views.push(view);
      grid.append(view.figure);
    }
    // A chart that the wasm module offers but this list does not place goes into its kind's tab.
    for (const kind of Object.keys(UNPLACED_TAB).filter((k) => UNPLACED_TAB[k] === tab.id)) {
      for (const name of names[kind].filter((n) => !TABS.some((t) => t.charts.some(([k, c]) => k === kind && c === n)))) {
        const view = new ChartView({ id: name, kind, name, title: name.replaceAll("_", " "), source: wasmSource(kind) });
        view.tab = tab.id;
        views.push(view);
        grid.append(view.figure);
      }
    }
    if (tab.id === "force") grid.querySelector("#figure-fig7")?.append(fig7Controls());
    if (tab.id === "sound") panel.append(buildListen());
    if (tab.tables) panel.append(el("div", { id: "sound-tables", className: "tables" }));
    if (tab.id === "wheel") panel.append(el("details", { className: "provenance" }, el("summary", {}, "Where the wheel modes come from"), el("p", { id: "wheel-provenance" })));
    if (tab.animation) page.animation = buildAnimation(panel, $("mini-roll"));
    if (tab.sweep) {
      page.sweep = buildSweep(grid, { module: page.module, readBase: (mark) => { const c = checkForm({ mark }); return c.params ? { params: c.params } : { error: c.errors.map((e) => e.message).join("; ") }; }, onChange: () => page.scheduler?.schedule(), checkCost: overBudget });
      page.sweep.view.tab = tab.id;
      views.push(page.sweep.view);
    }
    $("panels").append(panel);
  }
  tablist.addEventListener("keydown", (e) => {
    const i = TABS.findIndex((t) => `tab-${t.id}` === document.activeElement?.id);
    const step = { ArrowRight: 1, ArrowLeft: -1, Home: -i, End: TABS.length - 1 - i }[e.key];
    if (i < 0 || step === undefined) return;
    e.preventDefault();
    selectTab(TABS[(i + step + TABS.length) % TABS.length].id, true);
  });
}

/** Show tab `id` (the first tab if there is no such tab), and put it in the URL's hash. */
export function selectTab(id, focus = false) {
  if (!TABS.some((t) => t.id === id)) id = TABS[0].id;
  for (const t of TABS) {
    const on = t.id === id;
    const b = $(`tab-${t.id}`);
    b.setAttribute("aria-selected", String(on));
    b.tabIndex = on ? 0 : -1;
    $(`panel-${t.id}`).hidden = !on;
  }
  if (focus) $(`tab-${id}`).focus();
  if (id === "rolling") page.animation?.redraw();
  // The sweep's Workers load while the person fills in its form (not beside a run, whose Workers
  // need the cores; a sweep started before then starts them itself).
  if (id === "sweep" && !state.job && state.current) page.sweep?.warm();
  if (location.hash !== `#${id}`) history.replaceState(null, "", `${location.pathname}${location.search}#${id}`);
  page.scheduler?.schedule();
}

// ---- Fig. 7: the chart of the three runs and its button (run.js runFig7 computes them) -----------
function fig7View() {
  const view = new ChartView({
    id: "fig7",
    kind: "js",
    title: "Contact force for three roughness levels (cf. Fig. 7)",
    source: () => (state.fig7 ? { chart: state.fig7.chart, caption: state.fig7.caption } : null),
  });
  view.emptyText = "Press “Run the Fig. 7 comparison” to simulate smooth, TSI − 10 dB and TSI + 3 dB roughness.";
  return view;
}

function fig7Controls() {
  const b = el("button", { type: "button", id: "fig7-run", textContent: "Run the Fig. 7 comparison" });
  b.title = "Three simulations with the form's parameters and roughness smooth, TSI − 10 dB and TSI + 3 dB.";
  b.addEventListener("click", runFig7);
  return el("div", { className: "actions" }, b, el("span", { id: "fig7-status", className: "stage", role: "status" }));
}
