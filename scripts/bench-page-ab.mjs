// Two versions of the page compared on its first run, their page loads alternating in one headless
// Chromium (the VM here drifts by 20–40 % within minutes, so separate benchmark runs of two versions
// are hard to compare). OTHER is the root of another checkout with its own www/pkg, e.g.
//
//   git worktree add /tmp/before <commit> && (cd /tmp/before && bash scripts/build-wasm.sh)
//   node scripts/bench-page-ab.mjs /tmp/before [LOADS]
//
// Prints, per version, the medians over LOADS page loads (default 8) of the page's own timings of
// its first run: the moving kernel in parts, the run from its start to its end (the Worker's parts
// received) and to its end and last chart drawn, whichever is later (NaN for a version that does
// not log it), the Worker's
// simulation and track report (ms); and, after each first run, the median of two roughness-only
// what-ifs from Run to the end of the last chart's drawing, with the Sound power tab shown (as
// bench-page.mjs times them). A measurement, not a check.

import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { chromium } from "playwright-core";
import { startServer } from "./serve.mjs";
import { ROOT, settled, timeWhatIf } from "../tests/e2e/helpers.mjs";

const other = process.argv[2];
if (!other) {
  console.error("usage: node scripts/bench-page-ab.mjs OTHER_ROOT [LOADS]");
  process.exit(2);
}
const LOADS = Math.max(1, Number(process.argv[3] ?? 8));
const roots = { other: resolve(other), this: ROOT };
const servers = {};
for (const [k, r] of Object.entries(roots)) servers[k] = await startServer({ root: r });
const profile = mkdtempSync(join(tmpdir(), "rollnoise-ab-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM_PATH || "/usr/bin/chromium",
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu"],
  viewport: { width: 1280, height: 720 },
});
const page = context.pages()[0] ?? (await context.newPage());
const got = { other: [], this: [] };
const whatIfs = { other: [], this: [] };
for (let i = 0; i < LOADS; i++) {
  for (const k of i % 2 ? ["this", "other"] : ["other", "this"]) {
    await page.goto(`${servers[k].url}?ab=${i}`);
    await page.waitForFunction(
      () => {
        const r = window.rollnoise;
        return r?.state?.current && r.scheduler && r.state.job === null && r.scheduler.idle;
      },
      null,
      { timeout: 120_000, polling: 50 },
    );
    got[k].push(
      await page.evaluate(() => {
        const r = window.rollnoise;
        const s = r.state;
        // From the run's start to its end and its last chart drawn, whichever is later (versions
        // that log both).
        const job = r.jobLog?.find((j) => j.name === "run");
        const drawn = s.drawLog.map((d) => d.at).filter(Number.isFinite);
        const charts = job && drawn.length ? Math.max(job.end, ...drawn) - job.start : NaN;
        return { kernel: s.timings.kernel_parts_ms, run: s.current.timings.run_ms, charts, simulation: s.timings.simulation_ms, track: s.timings.track_ms };
      }),
    );
    await page.click("#tab-sound");
    await settled(page);
    const offset = "#f-roughness-offset_db";
    for (const value of [-2, 3]) whatIfs[k].push((await timeWhatIf(page, offset, value)).drawn);
  }
}
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
console.log(`first run, ${LOADS} page loads each, alternating (medians, ms)`);
for (const k of ["other", "this"]) {
  const f = (key) => median(got[k].map((r) => r[key])).toFixed(0).padStart(6);
  console.log(
    `${(k === "this" ? ROOT : roots.other).padEnd(40)} kernel in parts ${f("kernel")}  run ${f("run")}  to the end and all charts ${f("charts")}  simulation ${f("simulation")}  track ${f("track")}  what-if ${median(whatIfs[k]).toFixed(0).padStart(5)}`,
  );
}
await context.close();
for (const s of Object.values(servers)) await s.close();
rmSync(profile, { recursive: true, force: true });
