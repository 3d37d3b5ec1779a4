// The page's benchmark (part of `npm run bench`): the what-if times a user waits for, in headless
// Chromium on this machine, each the median (and minimum) of REPEAT runs, printed as a table:
//
//   first run       page load → every visible chart drawn (a fresh Worker: no cached track), and
//                   the same run from its start (the page starts it when it has loaded, as a
//                   click on Run would) to its end and its last chart drawn, whichever is later
//   non-track what-if   roughness offset changed, Run → all charts updated (track reused), with
//                   the Sound power tab shown (its charts, tables and the headline), and again
//                   with the Contact force tab (three charts): to the end of the last chart's
//                   drawing, and to the animation frame at which the benchmark saw it
//                   (tests/e2e/helpers.mjs timeWhatIf)
//   pad change      pad stiffness changed, Run → all charts updated (the track is rebuilt), with
//                   the Sound power tab shown
//   live slider     the roughness-offset slider dragged for 3 s at one move per frame, with the
//                   Sound power tab shown:
//                   headline updates per second, and the longest main-thread task meanwhile
//   sweep           8 pad stiffnesses 100 … 2000 MN/m on the page's Workers, three times, and the
//                   CLI's sweep before and after each: each page sweep over the mean of the two
//                   CLI sweeps beside it, the median of those ratios
//   stage table     the default run's stages (moving kernel with its lag-0 tail, stationary kernel,
//                   time stepping, ESD1, spectra) on one thread each, cold caches: the wasm in a
//                   Worker of this browser against the native CLI (`ROLLNOISE_THREADS=1`), each the
//                   minimum of at least 5 runs (scripts/bench-stages.worker.js), and their ratio:
//                   the browser/native ratio of the same work
//
// plus the Worker's own compute times, and, for scale, the native CLI's cold default `simulate` (all
// threads) and sweep when a release build is there (target/release/rollnoise), with the page/CLI
// ratios of the first run (not the same work: the page's also computes the track report and draws)
// and of the sweep (the same runs).
// These are measurements, not checks: nothing here fails on a slow machine (tests/e2e/ checks what
// the page does). Needs www/pkg (scripts/build-wasm.sh). Run: node scripts/bench-page.mjs [REPEAT]

import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { join } from "node:path";
import { open, settled, showTab, timeWhatIf, ROOT } from "../tests/e2e/helpers.mjs";

const REPEAT = Math.max(1, Number(process.argv[2] ?? 5));
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const row = (name, xs, unit = "ms") =>
  `${name.padEnd(44)} ${median(xs).toFixed(unit === "ms" ? 0 : 1).padStart(8)} ${unit}   (min ${Math.min(...xs).toFixed(unit === "ms" ? 0 : 1)}, n = ${xs.length})`;

const b = await open();
const { page } = b;
const state = (expr) => page.evaluate(`(() => { const s = window.rollnoise.state; return ${expr}; })()`);

// A what-if's time to its charts drawn; the frame at which the benchmark saw them goes to `seen`.
const seen = { roughness: [], roughnessForce: [], pad: [] };
const whatIf = async (id, value, into) => {
  const t = await timeWhatIf(page, id, value);
  seen[into].push(t.seen);
  return t.drawn;
};

const step = (what) => process.stderr.write(`bench-page: ${what} …\n`);
step("first runs");
const first = [];
const firstRun = [];
const worker = { kernel: [], track: [], simulation: [] };
let kernelWorkers = 0;
for (let i = 0; i < REPEAT; i++) {
  const t0 = Date.now();
  await page.goto(`${b.server.url}?bench=${i}`);
  await settled(page);
  first.push(Date.now() - t0);
  firstRun.push(
    await page.evaluate(() => {
      const r = window.rollnoise;
      const job = r.jobLog.find((j) => j.name === "run");
      return Math.max(job.end, ...r.state.drawLog.map((d) => d.at)) - job.start;
    }),
  );
  worker.kernel.push(await state("s.timings.kernel_parts_ms"));
  kernelWorkers = await state("s.timings.kernel_workers");
  worker.track.push(await state("s.timings.track_ms"));
  worker.simulation.push(await state("s.timings.simulation_ms"));
}

// The what-ifs with the Sound power tab shown: its two charts, its A-weighted tables and the
// headline change with every run. (The first tab's track charts do not change with the roughness:
// timed there, a roughness what-if would draw no chart at all.) The roughness what-if also with the
// Contact force tab, whose three charts all change.
step("what-ifs");
await showTab(page, "sound");
const roughness = [];
const pad = [];
for (let i = 0; i < REPEAT; i++) {
  roughness.push(await whatIf("#f-roughness-offset_db", i % 2 ? 3 : -2, "roughness"));
  pad.push(await whatIf("#f-support-pad_stiffness_n_m", i % 2 ? 1000 : 800, "pad"));
}
await showTab(page, "force");
const roughnessForce = [];
// (The loop above left -2 dB: each value here differs from the one before, or nothing would run.)
for (let i = 0; i < REPEAT; i++) roughnessForce.push(await whatIf("#f-roughness-offset_db", i % 2 ? -2 : 3, "roughnessForce"));
await showTab(page, "sound");

// The live slider: one move per animation frame for 3 s, then released.
step("live slider");
const rates = [];
const longest = [];
for (let i = 0; i < Math.min(REPEAT, 3); i++) {
  await settled(page);
  const r = await page.evaluate(async () => {
    const s = document.getElementById("f-roughness-offset_db-slider");
    const headline = document.getElementById("h-lwa-time");
    let updates = 0;
    const watch = new MutationObserver(() => updates++);
    watch.observe(headline, { childList: true, characterData: true, subtree: true });
    const tasks = [];
    const obs = new PerformanceObserver((l) => tasks.push(...l.getEntries().map((e) => e.duration)));
    obs.observe({ type: "longtask" });
    const t0 = performance.now();
    let k = 0;
    while (performance.now() - t0 < 3000) {
      // 23 positions a frame (more than the field's step of 1 dB), so that every frame asks for a
      // new value: the count is then the page's rate, not the drag's.
      s.value = String(300 + ((23 * k++) % 400));
      s.dispatchEvent(new Event("input", { bubbles: true }));
      await new Promise((r) => requestAnimationFrame(r));
    }
    const seconds = (performance.now() - t0) / 1000;
    watch.disconnect();
    obs.disconnect();
    return { perSecond: updates / seconds, longest: tasks.length ? Math.max(...tasks) : 0 };
  });
  rates.push(r.perSecond);
  longest.push(r.longest);
}
await settled(page);

// The sweep of 8 pad stiffnesses (100 … 2000 MN/m, the CLI's `rollnoise bench` sweep), SWEEPS
// times on the page, and, with a release build here, the CLI's sweep before and after each: the
// machine's speed drifts within seconds, so each page sweep is set against the CLI sweeps on
// either side of it (their mean), and the ratio reported is the median of those.
step("sweep");
const cli = join(ROOT, "target/release/rollnoise");
const hasCli = existsSync(cli);
const SWEEPS = 3;
const cliSweep = () => {
  const t = Date.now();
  execFileSync(cli, ["sweep", "--set-range", "support.pad_stiffness_n_m=1e8:2e9:8"], { maxBuffer: 1 << 28 });
  return Date.now() - t;
};
await showTab(page, "sweep");
await page.selectOption("#sweep-key", "support.pad_stiffness_n_m");
await page.fill("#sweep-lo", "100");
await page.fill("#sweep-hi", "2000");
await page.fill("#sweep-n", "8");
const sweeps = [];
const cliSweeps = hasCli ? [cliSweep()] : [];
for (let i = 0; i < SWEEPS; i++) {
  // Click → the frame after "Sweep done" is shown, timed in the page. Not by polling at every
  // animation frame (waitForFunction's default), which would have the browser render 60 frames a
  // second on the cores the sweep's Workers compute on: about 3 % of the sweep's time here.
  sweeps.push(
    await page.evaluate(
      () =>
        new Promise((resolve) => {
          const status = document.getElementById("sweep-status");
          const t0 = performance.now();
          const seen = new MutationObserver(() => {
            if (!/Sweep done/.test(status.textContent)) return;
            seen.disconnect();
            requestAnimationFrame(() => resolve(performance.now() - t0));
          });
          seen.observe(status, { childList: true, characterData: true, subtree: true });
          document.getElementById("sweep-run").click();
        }),
    ),
  );
  if (hasCli) cliSweeps.push(cliSweep());
}
const sweepRatios = hasCli ? sweeps.map((ms, i) => ms / ((cliSweeps[i] + cliSweeps[i + 1]) / 2)) : [];

// The default run's stages in a module Worker of its own (one wasm instance, one thread), each run
// with a new Workspace (cold caches) in the same instance: the first pays the engine's compilation,
// the minimum over REPEAT runs is the stage's cost.
step("stage table");
const wasmStages = await page.evaluate(async (repeat) => {
  const w = new Worker(new URL("scripts/bench-stages.worker.js", location.href), { type: "module" });
  const out = await new Promise((resolve) => {
    w.onmessage = (e) => resolve(e.data);
    w.onerror = (e) => resolve({ error: e.message || "the stage Worker did not load" });
    w.postMessage(repeat);
  });
  w.terminate();
  if (out.error) throw new Error(`stage table: ${out.error}`);
  return out.runs;
}, Math.max(REPEAT, 5));

const lines = [
  `rollnoise page benchmark: headless Chromium, ${REPEAT} repetitions (medians)`,
  row("first run: load → all charts", first),
  row("first run: its start → all charts and its end", firstRun),
  row(`  of which the moving kernel in parts (${kernelWorkers} Workers)`, worker.kernel),
  row("  of which the Worker's track report", worker.track),
  row("  of which the Worker's simulation", worker.simulation),
  row("non-track what-if (roughness): Run → charts", roughness),
  row("  the same, seen at the next frame", seen.roughness),
  row("  the same, Contact force tab (3 charts)", roughnessForce),
  row("  the same, seen at the next frame", seen.roughnessForce),
  row("pad-stiffness change: Run → charts", pad),
  row("  the same, seen at the next frame", seen.pad),
  row("live slider: headline updates", rates, "/s"),
  row("live slider: longest main-thread task", longest),
  row("sweep of 8 pad stiffnesses on the page", sweeps),
];

// The native CLI on the same default run, if a release build is there.
if (hasCli) {
  const totals = [];
  for (let i = 0; i < REPEAT; i++) {
    const out = JSON.parse(execFileSync(cli, ["simulate"], { maxBuffer: 1 << 28 }).toString());
    totals.push(out.timings_s.total * 1000);
  }
  lines.push(row("native CLI: default simulate, cold (kernels, ESD1, loop)", totals));
  // The browser/native ratio of a run: the page's first run (its start to its end and its charts)
  // over the CLI's cold default simulate, medians. The page's run also computes the track report
  // (on a helper Worker, beside the simulation) and draws; the CLI's does neither.
  lines.push(`page first run / CLI simulate                ${(median(firstRun) / median(totals)).toFixed(2).padStart(8)}`);
  lines.push(row("native CLI: the same sweep (before and after each)", cliSweeps));
  lines.push(`page sweep / CLI sweeps beside it (median)   ${median(sweepRatios).toFixed(2).padStart(8)}   (${sweepRatios.map((r) => r.toFixed(2)).join(", ")})`);
  // The stage table: the same cold default run on one thread natively and in wasm.
  const nativeStages = [];
  for (let i = 0; i < Math.max(REPEAT, 5); i++) {
    const out = execFileSync(cli, ["simulate"], { maxBuffer: 1 << 28, env: { ...process.env, ROLLNOISE_THREADS: "1" } });
    nativeStages.push(JSON.parse(out.toString()).timings_s);
  }
  lines.push("", ...stageTable(nativeStages, wasmStages));
} else {
  lines.push("(no target/release/rollnoise: `cargo build --release` for the browser/native ratio)");
}
console.log(lines.join("\n"));
await b.close();

/**
 * The stage table of the default run: per stage the minimum over the runs (ms) natively and in
 * wasm, and wasm/native. `native`, `wasm`: arrays of `timings_s` (SimulationTimings, s).
 */
function stageTable(native, wasm) {
  const rest = (t) => t.track_tables - t.moving_kernel - t.stationary_kernel;
  const stages = [
    ["moving IRF table (incl. lag-0 tail)", (t) => t.moving_kernel],
    ["stationary table", (t) => t.stationary_kernel],
    ["kernel for the loop, tail check", rest],
    ["roughness profile", (t) => t.roughness],
    ["time stepping (2 runs)", (t) => t.time_stepping],
    ["ESD1 table", (t) => t.esd1],
    ["spectra, FD model, sound power", (t) => t.spectra],
    ["simulate total", (t) => t.total],
  ];
  const min = (runs, f) => 1000 * Math.min(...runs.map(f));
  const out = [
    `stage of the default run, one thread, cold caches (min of ${Math.min(native.length, wasm.length)})`.padEnd(52) +
      "native ms".padStart(10) + "wasm ms".padStart(10) + "wasm/native".padStart(13),
  ];
  for (const [name, f] of stages) {
    const [n, w] = [min(native, f), min(wasm, f)];
    out.push(`  ${name}`.padEnd(52) + n.toFixed(1).padStart(10) + w.toFixed(1).padStart(10) + (n > 0.5 ? (w / n).toFixed(2) : "—").padStart(13));
  }
  out.push(`  the first wasm run (the engine compiling)`.padEnd(52) + "".padStart(10) + (1000 * wasm[0].total).toFixed(1).padStart(10));
  const ratio = min(wasm, (t) => t.total) / min(native, (t) => t.total);
  out.push(`browser/native ratio (simulate total, one thread each)  ${ratio.toFixed(2)}`);
  return out;
}
