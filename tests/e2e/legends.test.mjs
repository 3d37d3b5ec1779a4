// End-to-end test of the chart legends in headless Chromium: at 1280×720 and on a 390×844 phone, no
// legend box, as wasm drew it (drawChart's legend_px), covers a point or a line of a series (the
// series as chartSeries gives them, mapped to the canvas by the drawn plot box and ranges), also with
// a pinned baseline drawn beside a changed run (its dashed series and the longer legend). As a
// control, the same count over the whole plot box must find the data. The same
// check on SVG at more sizes and operating points, with the marker labels, is the native
// tests/fast/charts_layout.rs.

import { test } from "node:test";
import assert from "node:assert/strict";
import { open, settled, showTab, runs } from "./helpers.mjs";

const TABS = ["track", "moving", "wheel", "force", "vibration", "sound"];

/** For every drawn wasm chart of the tab: what its legend covers (in canvas pixels). */
const covered = (page, tab) =>
  page.evaluate((tab) => {
    const r = window.rollnoise;
    const out = [];
    for (const v of r.views.filter((v) => v.tab === tab && v.kind !== "js")) {
      const info = v.info;
      const data = v.source();
      if (!info || !data) continue;
      const box = info.legend_px;
      if (!box) {
        out.push({ chart: v.id, legend: null, hits: 0, inside: null, series: null });
        continue;
      }
      const [left, top, right, bottom] = info.plot_px;
      const [x0, x1] = info.x_range;
      const [y0, y1] = info.y_range;
      const px = (x) => left + (info.x_log ? Math.log(x / x0) / Math.log(x1 / x0) : (x - x0) / (x1 - x0)) * (right - left);
      const py = (y) => top + ((y1 - y) / (y1 - y0)) * (bottom - top);
      const inBox = ([x, y]) => x > box[0] && x < box[2] && y > box[1] && y < box[3];
      const inPlot = ([x, y]) => x >= left && x <= right && y >= top && y <= bottom;
      let hits = 0;
      let inside = 0;
      const series = [...r.wasm.api.chartSeries(v.kind, v.name, data.report)];
      if (data.reference) series.push(...r.wasm.api.chartSeries(v.kind, v.name, data.reference));
      for (const s of series) {
        let prev = null;
        for (let i = 0; i < s.x.length; i++) {
          const p = Number.isFinite(s.y[i]) && s.x[i] > 0 ? [px(s.x[i]), py(s.y[i])] : null;
          if (p && inPlot(p)) {
            inside++;
            if (inBox(p)) hits++;
            // The segment from the previous point, sampled: a line crossing the box between points.
            if (prev && inPlot(prev)) for (let k = 1; k < 8; k++) if (inBox([prev[0] + ((p[0] - prev[0]) * k) / 8, prev[1] + ((p[1] - prev[1]) * k) / 8])) { hits++; break; }
          }
          prev = p;
        }
      }
      out.push({ chart: v.id, legend: box, hits, inside, series: series.length });
    }
    return out;
  }, tab);

for (const [width, height, baseline] of [[1280, 720, false], [390, 844, false], [1280, 720, true]]) {
  const what = `${width}×${height}${baseline ? " against a pinned baseline" : ""}`;
  test(`no legend covers a curve at ${what}`, async () => {
    const b = await open({ width, height });
    try {
      const { page } = b;
      await page.goto(`${b.server.url}?simulation.duration_s=0.2`);
      const s = await settled(page);
      assert.equal(s.status, "done", `${s.stage} ${s.error}`);
      if (baseline) {
        await page.click("#pin-baseline");
        await page.fill("#f-support-pad_stiffness_n_m", "200");
        await runs(page, () => page.click("#run"));
      }
      const all = [];
      for (const tab of TABS) {
        await showTab(page, tab);
        all.push(...(await covered(page, tab)));
      }
      const drawn = all.length;
      const withLegend = all.filter((c) => c.legend);
      console.log(`${what}: ${drawn} charts, ${withLegend.length} with a legend, covering ${all.reduce((n, c) => n + c.hits, 0)} points or segments`);
      assert.ok(drawn >= 13, `every wasm chart was checked: ${drawn}`);
      assert.ok(withLegend.length >= 8, `most charts have a legend: ${withLegend.length}`);
      // The control: the mapping puts each chart's data inside its plot box.
      assert.deepEqual(withLegend.filter((c) => !(c.inside > 0)), [], "every chart's data lands in its plot");
      if (baseline) assert.ok(withLegend.filter((c) => c.series >= 4).length >= 6, "the baseline's series are checked too");
      assert.deepEqual(all.filter((c) => c.hits > 0), [], "no legend covers data");
      assert.deepEqual(b.problems, []);
    } finally {
      await b.close();
    }
  });
}
