// Shared set-up of the page tests: a static server on a free 127.0.0.1 port, Debian's Chromium
// driven by playwright-core (no browser is downloaded), and small helpers to wait for runs and to
// look at canvases. Not a test file itself (node --test runs *.test.mjs).

import assert from "node:assert/strict";
import { existsSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../../scripts/serve.mjs";

export const ROOT = resolve(fileURLToPath(new URL("../..", import.meta.url)));
export const TARGET = join(ROOT, "target");
const CHROMIUM = process.env.CHROMIUM_PATH || "/usr/bin/chromium";
const ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

/**
 * Server + browser + one page at 1280×720 (CSS px; `scale`: devicePixelRatio, 1.5 for 150 % browser
 * zoom of a 1280×720 screen at 853×480). `problems` collects console errors and failed requests.
 */
export async function open({ width = 1280, height = 720, scale = 1 } = {}) {
  assert.ok(existsSync(join(ROOT, "www/pkg/rollnoise_bg.wasm")), "www/pkg missing: run scripts/build-wasm.sh first");
  assert.ok(existsSync(CHROMIUM), `no Chromium at ${CHROMIUM} (set CHROMIUM_PATH or run scripts/setup.sh)`);
  mkdirSync(TARGET, { recursive: true });
  const server = await startServer({ root: ROOT });
  const profile = mkdtempSync(join(tmpdir(), "rollnoise-chromium-"));
  // launchPersistentContext: Playwright's way of giving Chromium a --user-data-dir (a fresh one here).
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: ARGS,
    viewport: { width, height },
    deviceScaleFactor: scale,
    acceptDownloads: true,
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const problems = [];
  const foreign = [];
  page.on("console", (m) => {
    if (m.type() === "error") problems.push(`console: ${m.text()} @ ${JSON.stringify(m.location())}`);
  });
  page.on("pageerror", (e) => problems.push(`pageerror: ${e.message}`));
  // An aborted request is one the browser dropped on purpose: a navigation (page.goto) or a Worker
  // terminated while it still fetched its modules (the warm spare, Cancel). Network errors count.
  page.on("requestfailed", (r) => {
    if (r.failure()?.errorText !== "net::ERR_ABORTED") problems.push(`requestfailed: ${r.url()} ${r.failure()?.errorText}`);
  });
  context.on("request", (r) => {
    if (!r.url().startsWith(server.url) && !r.url().startsWith("blob:") && !r.url().startsWith("data:")) foreign.push(r.url());
  });
  const close = async () => {
    await context.close();
    await server.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { server, context, page, problems, foreign, close };
}

/** Resolves when no run is going on, every visible chart is drawn and the run's sound is in. */
export async function settled(page, timeout = 90_000) {
  await page.waitForFunction(
    () => {
      const r = window.rollnoise;
      return r?.state && r.scheduler && r.state.status !== "loading" && r.state.job === null && r.scheduler.idle && !r.state.listeningPending;
    },
    null,
    { timeout, polling: 50 },
  );
  return page.evaluate(() => ({
    status: window.rollnoise.state.status,
    runs: window.rollnoise.state.runs,
    stage: document.getElementById("stage").textContent,
    error: document.getElementById("error").textContent,
  }));
}

/** Do `action` (which starts a run), wait for it, and check it ended as `status`. */
export async function runs(page, action, status = "done", timeout = 90_000) {
  const before = await page.evaluate(() => window.rollnoise.state.runs);
  await action();
  await page.waitForFunction(() => window.rollnoise.state.job !== null || window.rollnoise.state.status !== "running", null, { timeout: 5000 });
  const s = await settled(page, timeout);
  assert.equal(s.status, status, `run ended as ${s.status}: ${s.stage} ${s.error}`);
  if (status === "done") assert.ok(s.runs > before, `a run completed (${s.stage})`);
  return s;
}

/** Non-white pixels of a canvas and a cheap fingerprint of them. */
export const ink = (page, id) =>
  page.evaluate((id) => {
    const c = document.getElementById(id);
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    let count = 0;
    let hash = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i + 3] !== 0 && (data[i] < 250 || data[i + 1] < 250 || data[i + 2] < 250)) {
        count++;
        hash = (hash * 31 + i + data[i] * 7 + data[i + 2]) | 0;
      }
    }
    return { count, hash, width: c.width, height: c.height, cssWidth: c.clientWidth, visible: c.checkVisibility() && !c.classList.contains("blank") };
  }, id);

/** Select a result tab and wait until its charts are drawn. */
export async function showTab(page, id) {
  await page.click(`#tab-${id}`);
  await settled(page);
}

/**
 * Change field `selector` to `value`, press Run, and time it in the page (ms): `drawn`, to the end of
 * the last chart's drawing (or the run's end, if no chart changed), which the browser then paints
 * in the same frame; and `seen`, to the first animation frame after which every visible chart is
 * drawn (up to a frame later: a frame's callbacks run in the order they were asked for, so the
 * frame that draws the charts has already run the poll). Then wait until the page has settled. For
 * the benchmarks (scripts/bench-page*.mjs), not a check.
 */
export async function timeWhatIf(page, selector, value) {
  await page.fill(selector, String(value));
  const ms = await page.evaluate(async () => {
    const r = window.rollnoise;
    const frame = () => new Promise((resolve) => requestAnimationFrame(resolve));
    const draws = r.state.drawLog.length;
    const t0 = performance.now();
    document.getElementById("run").click();
    if (r.state.job === null) throw new Error(`the run did not start: ${document.getElementById("stage").textContent}`);
    const job = r.jobLog.at(-1);
    while (!(r.state.job === null && r.scheduler.idle)) await frame();
    const seen = performance.now() - t0;
    const drawn = Math.max(job.end, ...r.state.drawLog.slice(draws).map((d) => d.at)) - t0;
    return { drawn, seen };
  });
  await settled(page);
  return ms;
}

/** The ids of the chart views of a tab. */
export const chartsOf = (page, tab) => page.evaluate((tab) => window.rollnoise.views.filter((v) => v.tab === tab).map((v) => v.id), tab);
