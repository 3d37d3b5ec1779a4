// Chart views on the main thread: a figure per chart (canvas sized by devicePixelRatio, caption,
// hover read-out, CSV and PNG downloads) and a scheduler that draws, per animation frame, the charts
// that fit in a frame's budget (at least one), only charts that are visible and whose data or size
// changed.
//
// Every chart is drawn by wasm (src/charts/line.rs). A view's `source()` returns what to draw:
//   charts of a report (kind track | wheel | simulation): {report, reference} → wasm drawReportChart(WithReference)
//     (of the reports as the wasm read them once: wasm.js chartReport)
//   charts the page builds of several runs (kind js):     {chart, caption}    → wasm drawLineChart
// or null when there is nothing to draw yet. `chart` is a plain object in the shape of line.rs'
// LineChart ({title, x_label, y_label, x_log, series: [{name, x, y, colour, dash?, points?}],
// markers?, y_span?, legend?}; colours are palette indices, NaN y are gaps), as www/fig7.js and
// www/sweep.js build it.

import { chartReport, drawReportChart, drawReportChartWithReference, reportChartCsv, reportChartSeries, drawLineChart, lineChartCsv } from "./wasm.js";

const el = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};

/** "Frequency (Hz)" → ["Frequency", "Hz"]. */
function splitLabel(label) {
  const m = /^(.*?)\s*\(([^()]*(?:\([^()]*\)[^()]*)*)\)\s*$/.exec(label ?? "");
  return m ? [m[1], m[2]] : [label ?? "", ""];
}

export function fmt(v, digits = 4) {
  if (!Number.isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(digits - 1);
  return String(Number(v.toPrecision(digits)));
}

/** Index of the point of sorted `xs` nearest to `x` (on a log scale if `log`). */
function nearest(xs, x, log) {
  let lo = 0;
  let hi = xs.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] < x) lo = mid;
    else hi = mid;
  }
  const d = (a) => (log ? Math.abs(Math.log(a / x)) : Math.abs(a - x));
  return d(xs[lo]) <= d(xs[hi]) ? lo : hi;
}

export function download(filename, blob) {
  const url = URL.createObjectURL(blob);
  const a = el("a", { href: url, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

export class ChartView {
  /** spec: {id, kind, name, title, source: () => data | null, alt?: (data) => string} */
  constructor(spec) {
    Object.assign(this, spec);
    this.info = null; // geometry of the last drawing (drawReportChart's return value)
    this.drawn = null; // what was drawn: {a, b, w, h}
    this.series = null; // hover data of the current drawing (lazy)
    this.cursor = null; // read-out position as a fraction 0 … 1 of the plot width (keyboard)
    this.lastMs = 0;
    this.#build();
  }

  #build() {
    const id = `chart-${this.id}`;
    this.canvas = el("canvas", { id, tabIndex: 0 });
    this.canvas.setAttribute("role", "img");
    this.canvas.setAttribute("aria-label", this.title);
    this.canvas.setAttribute("aria-describedby", `${id}-caption ${id}-readout`);
    this.cross = el("div", { className: "crosshair", hidden: true });
    this.empty = el("p", { className: "empty" });
    this.#idleText();
    this.caption = el("figcaption", { id: `${id}-caption` });
    this.readout = el("output", { id: `${id}-readout`, className: "readout" });
    this.readout.setAttribute("aria-live", "off");
    this.readout.textContent = "Point at the chart (or focus it and use ← →) to read values.";
    const csv = el("button", { type: "button", className: "small", id: `${id}-csv`, textContent: "CSV" });
    const png = el("button", { type: "button", className: "small", id: `${id}-png`, textContent: "PNG" });
    csv.setAttribute("aria-label", `Download ${this.title} as CSV`);
    png.setAttribute("aria-label", `Download ${this.title} as PNG`);
    csv.addEventListener("click", () => this.downloadCsv());
    png.addEventListener("click", () => this.downloadPng());
    this.buttons = [csv, png];
    this.wrap = el("div", { className: "plot" }, this.canvas, this.cross, this.empty);
    this.figure = el("figure", { className: "chart", id: `figure-${this.id}` },
      el("div", { className: "chart-head" }, el("h3", {}, this.title), el("span", { className: "downloads" }, csv, png)),
      this.wrap, this.readout, this.caption);
    this.canvas.addEventListener("pointermove", (e) => {
      this.readout.setAttribute("aria-live", "off"); // no chatter while the mouse moves
      this.#hover(e);
    });
    this.canvas.addEventListener("pointerleave", () => this.#hide());
    this.canvas.addEventListener("keydown", (e) => this.#key(e));
    this.canvas.addEventListener("blur", () => this.#hide());
    this.setEmpty(true);
  }

  get visible() {
    return this.wrap.offsetParent !== null && this.wrap.clientWidth > 0;
  }

  /** The empty chart's default text, which follows the page's status (CSS on body[data-status]):
   * "Computing …" while a run is going or the wasm loads, else "No result yet: press Run." */
  #idleText() {
    this.empty.replaceChildren(
      el("span", { className: "when-idle" }, "No result yet: press Run."),
      el("span", { className: "when-busy" }, "Computing … the charts appear when the run is done."),
    );
  }

  setEmpty(empty, text) {
    this.empty.hidden = !empty;
    this.canvas.classList.toggle("blank", empty);
    if (text) this.empty.textContent = text;
    else if (empty && !this.empty.querySelector(".when-idle")) this.#idleText();
    for (const b of this.buttons) b.disabled = empty;
  }

  /** Size the bitmap to the element's box at device resolution; true if it changed. */
  #size() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width === w && this.canvas.height === h) return false;
    this.canvas.width = w;
    this.canvas.height = h;
    return true;
  }

  /** The page's text size at the chart (CSS px): the chart's text follows it (zoom, projector mode). */
  #textPx() {
    const px = parseFloat(getComputedStyle(this.canvas).fontSize);
    return Number.isFinite(px) ? Math.min(Math.max(px, 6), 48) : undefined;
  }

  /** Whether the chart must be drawn again (data, size or text size changed). */
  get dirty() {
    const data = this.source();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.round(this.canvas.clientWidth * dpr);
    const h = Math.round(this.canvas.clientHeight * dpr);
    const [a, b, c] = this.#identity(data);
    const d = this.drawn;
    return !d || d.a !== a || d.b !== b || d.c !== c || d.w !== w || d.h !== h || d.t !== this.#textPx();
  }

  #identity(data) {
    if (!data) return [null, null];
    return this.kind === "js" ? [data.chart, null] : [data.report, data.reference ?? null, data.referenceLabel ?? null];
  }

  draw() {
    const data = this.source();
    const t = performance.now();
    this.#size();
    const [a, b, c] = this.#identity(data);
    const textPx = this.#textPx();
    this.drawn = { a, b, c, w: this.canvas.width, h: this.canvas.height, t: textPx };
    this.series = null;
    if (!data) {
      this.canvas.getContext("2d").clearRect(0, 0, this.canvas.width, this.canvas.height);
      this.info = null;
      this.setEmpty(true, this.emptyText);
      this.caption.textContent = "";
      return 0;
    }
    let caption;
    if (this.kind === "js") {
      this.info = drawLineChart(this.canvas, { ...data.chart, pixel_ratio: window.devicePixelRatio || 1, text_px: textPx ?? 0 });
      caption = data.caption;
    } else {
      const report = chartReport(this.kind, data.report);
      const ratio = window.devicePixelRatio || 1;
      this.info = data.reference
        ? drawReportChartWithReference(this.canvas, this.name, report, chartReport(this.kind, data.reference), ratio, data.referenceLabel ?? undefined, textPx)
        : drawReportChart(this.canvas, this.name, report, ratio, textPx);
      caption = this.info.caption;
    }
    this.caption.textContent = caption;
    const alt = this.alt?.(data);
    this.canvas.setAttribute("aria-label", `${this.title}${alt ? `. ${alt}` : ""}`);
    this.setEmpty(false);
    if (this.cursor !== null) this.#showAt(this.cursor);
    this.lastMs = performance.now() - t;
    return this.lastMs;
  }

  /** The current run's series in chart units, for the read-out and the CSV. */
  #hoverSeries() {
    if (this.series) return this.series;
    const data = this.source();
    if (!data) return [];
    this.series = this.kind === "js" ? data.chart.series : reportChartSeries(this.name, chartReport(this.kind, data.report));
    return this.series;
  }

  #hover(event) {
    if (!this.info) return;
    const r = this.canvas.getBoundingClientRect();
    const sx = this.canvas.width / r.width;
    const [left, , right] = this.info.plot_px;
    const px = (event.clientX - r.left) * sx;
    const py = (event.clientY - r.top) * sx;
    const frac = (px - left) / (right - left);
    if (frac < 0 || frac > 1) return this.#hide();
    this.#showAt(frac, py);
  }

  #key(event) {
    if (!this.info) return;
    const steps = { ArrowLeft: -0.01, ArrowRight: 0.01, Home: -2, End: 2 };
    if (!(event.key in steps)) return;
    event.preventDefault();
    this.readout.setAttribute("aria-live", "polite"); // stepping by keyboard: read the values out
    const step = steps[event.key] * (event.shiftKey ? 10 : 1);
    this.cursor = Math.min(1, Math.max(0, (this.cursor ?? 0.5) + step));
    this.#showAt(this.cursor);
  }

  /** Show the read-out at fraction `frac` of the plot width (and cursor y in canvas px, if any). */
  #showAt(frac, py = null) {
    const { plot_px: [left, top, right, bottom], x_range: [x0, x1], y_range: [y0, y1], x_log } = this.info;
    const x = x_log ? Math.exp(Math.log(x0) + frac * (Math.log(x1) - Math.log(x0))) : x0 + frac * (x1 - x0);
    const [xName, xUnit] = splitLabel(this.info.x_label);
    const [, yUnit] = splitLabel(this.info.y_label);
    const parts = [`${xName} ${fmt(x)} ${xUnit}`.trim()];
    if (py !== null && py >= top && py <= bottom) {
      parts.push(`cursor ${fmt(y1 - ((py - top) / (bottom - top)) * (y1 - y0))} ${yUnit}`.trim());
    }
    for (const s of this.#hoverSeries()) {
      if (!s.x.length) continue;
      const i = nearest(s.x, x, x_log);
      if (Number.isFinite(s.y[i])) parts.push(`${s.name}: ${fmt(s.y[i])} ${yUnit} at ${fmt(s.x[i])}`);
    }
    this.readout.textContent = parts.join(" · ");
    const cssX = (left + frac * (right - left)) / (this.canvas.width / this.canvas.clientWidth);
    const scale = this.canvas.clientHeight / this.canvas.height;
    Object.assign(this.cross.style, { left: `${cssX}px`, top: `${top * scale}px`, height: `${(bottom - top) * scale}px` });
    this.cross.hidden = false;
  }

  #hide() {
    this.cross.hidden = true;
  }

  csvText() {
    const data = this.source();
    if (!data) return "";
    return this.kind === "js" ? lineChartCsv(data.chart) : reportChartCsv(this.name, chartReport(this.kind, data.report));
  }

  downloadCsv() {
    const text = this.csvText();
    if (text) download(`rollnoise-${this.id}.csv`, new Blob([text], { type: "text/csv" }));
  }

  downloadPng() {
    if (!this.info) return;
    this.canvas.toBlob((blob) => blob && download(`rollnoise-${this.id}.png`, blob), "image/png");
  }
}

/**
 * Main-thread time (ms) a frame may spend drawing charts: another dirty chart is drawn in the same
 * frame while the frame's drawings took less than this (a chart takes 3–20 ms), so that a change
 * that redraws three charts shows them together, and no frame comes near a long task (50 ms).
 */
export const FRAME_BUDGET_MS = 12;

/**
 * Draw dirty visible views, as many per animation frame as fit its budget; `onDrawn(view, ms)` after
 * each. `now()` draws at once (within the same budget, the rest at the next frame): for data that
 * just arrived, whose charts then need not wait up to a frame for an animation frame to be drawn in.
 */
export class Scheduler {
  constructor(views, { onDrawn, onError } = {}) {
    this.views = views;
    this.onDrawn = onDrawn;
    this.onError = onError;
    this.pending = false;
    const ro = new ResizeObserver(() => this.schedule());
    for (const v of views) ro.observe(v.wrap);
  }

  schedule() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => this.#frame());
  }

  /** True when every visible view is drawn. */
  get idle() {
    return !this.pending && !this.views.some((v) => v.visible && v.dirty);
  }

  /** Draw the dirty visible views now, as many as fit the frame budget; the rest at the next frame. */
  now() {
    this.#draw();
    if (this.views.some((v) => v.visible && v.dirty)) this.schedule();
  }

  #frame() {
    this.pending = false;
    this.#draw();
    if (this.views.some((v) => v.visible && v.dirty)) this.schedule();
  }

  #draw() {
    const start = performance.now();
    let view;
    while (performance.now() - start < FRAME_BUDGET_MS && (view = this.views.find((v) => v.visible && v.dirty))) {
      try {
        const ms = view.draw();
        this.onDrawn?.(view, ms);
      } catch (e) {
        // view.drawn is already set, so a failing chart is not retried until its data change.
        this.onError?.(view, e);
      }
    }
  }
}
