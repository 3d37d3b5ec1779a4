// End-to-end test of Listening (www/listen.js, docs/theory.md §7.7): each model rendered through the
// page's own audio graph in an OfflineAudioContext plays at its computed level, so the level
// difference heard between the time-domain and the frequency-domain playbacks is the computed L_W
// difference over the played bands (within 1 dB); nothing plays before a click, a source can be
// switched while playing, and the meter shows a finite level.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { open, settled, runs, TARGET } from "./helpers.mjs";

let b;
let page;

before(async () => {
  b = await open();
  page = b.page;
});
after(async () => b?.close());

/** 10 lg Σ 10^(L/10) of the report's band levels `key` over the played bands. */
const bandSum = (s, l, key) =>
  10 * Math.log10(s.third_octave_nominal_hz.reduce((a, f, i) => (l.played_nominal_hz.includes(f) && Number.isFinite(s[key][i]) ? a + 10 ** (s[key][i] / 10) : a), 0));

test("every model plays through the page's graph at its computed level", async () => {
  await page.goto(`${b.server.url}?simulation.duration_s=0.2#sound`);
  const s0 = await settled(page);
  assert.equal(s0.status, "done", `${s0.stage} ${s0.error}`);
  // Nothing plays before a click: no AudioContext exists yet.
  assert.equal(await page.evaluate(() => window.rollnoise.listen.player.context), null);
  assert.match(await page.textContent("#listen-status"), /Nothing plays until you press Play/);
  assert.equal(await page.isEnabled("#listen-play"), true);

  const r = await page.evaluate(async () => {
    const L = window.rollnoise.listen;
    const st = window.rollnoise.state;
    const l = st.current.listening;
    const out = { fs: l.sample_rate_hz, played: l.played_nominal_hz, peak: {}, db: {}, computed: {}, report: {} };
    for (const key of ["time", "freq", "local", "smooth"]) {
      const source = L.sourcesOf().find((x) => x.key === key);
      const n = l.signals[key].samples.length;
      // Skip the fade-in, then measure whole loops (the graph renders at the signal's own rate).
      const skip = Math.ceil(L.CROSSFADE_S * l.sample_rate_hz) + 1;
      const loops = 3;
      const data = await L.renderOffline(source, (skip + loops * n) / l.sample_rate_hz);
      let ms = 0;
      let peak = 0;
      for (let i = skip; i < skip + loops * n; i++) {
        ms += data[i] * data[i];
        peak = Math.max(peak, Math.abs(data[i]));
      }
      ms /= loops * n;
      out.db[key] = L.levelOfRms(l, Math.sqrt(ms));
      out.peak[key] = peak;
      out.computed[key] = l.signals[key].lw_played_db;
      out.report[key] = l.signals[key].lw_report_db;
    }
    return out;
  });
  const s = await page.evaluate(() => window.rollnoise.state.current.simulation);
  assert.ok(r.fs >= 3000 && r.fs <= 768000, `sample rate ${r.fs}`);
  assert.deepEqual([r.played[0], r.played.at(-1)], [50, 5000], "bands 50 Hz … 5 kHz played at 17.8 kHz");
  const l = { played_nominal_hz: r.played };
  const lwTime = bandSum(s, l, "lw_third_octave_time_db");
  const lwFreq = bandSum(s, l, "lw_third_octave_freq_db");
  const lwSmooth = bandSum(s, l, "lw_third_octave_smooth_db");
  const heard = r.db.time - r.db.freq;
  const computed = lwTime - lwFreq;
  console.log(`rendered L: time ${r.db.time.toFixed(2)}, freq ${r.db.freq.toFixed(2)}, local ${r.db.local.toFixed(2)}, smooth ${r.db.smooth.toFixed(2)} dB; ` +
    `report L_W over the played bands: time ${lwTime.toFixed(2)}, freq ${lwFreq.toFixed(2)}, smooth ${lwSmooth.toFixed(2)} dB; ` +
    `ΔL heard ${heard.toFixed(2)} dB, computed ${computed.toFixed(2)} dB, difference ${(heard - computed).toFixed(2)} dB; peaks ${JSON.stringify(r.peak)}`);
  assert.ok(Math.abs(heard - computed) < 1, `ΔL(time − freq): rendered ${heard} dB, computed ${computed} dB`);
  assert.ok(Math.abs(r.db.smooth - r.db.time - (lwSmooth - lwTime)) < 1, "the smooth rail's level below the rough rail's, as computed");
  // The graph is linear below the limiter: each render is its signal's own power to 0.01 dB.
  for (const key of ["time", "freq", "local", "smooth"]) {
    assert.ok(r.peak[key] < 0.5, `${key}: peak ${r.peak[key]} below the limiter`);
    assert.ok(Math.abs(r.db[key] - r.computed[key]) < 0.01, `${key}: rendered ${r.db[key]} dB, signal ${r.computed[key]} dB`);
  }
  assert.ok(Math.abs(r.report.time - lwTime) < 1e-6 && Math.abs(r.report.freq - lwFreq) < 1e-6, "the signals' report levels are the band sums");
});

test("Play starts on a click, the source switches while playing, the meter reads a level", async () => {
  assert.equal(await page.evaluate(() => window.rollnoise.listen.player.context), null, "still no AudioContext");
  await page.click("#listen-play");
  await page.waitForFunction(() => window.rollnoise.listen.player.playing === "time" && window.rollnoise.listen.player.context?.state === "running", null, { timeout: 10_000 });
  assert.match(await page.textContent("#listen-status"), /^Playing: time domain, rough rail/);
  assert.equal(await page.isEnabled("#listen-stop"), true);
  // The meter follows the played level (dB re 1 pW through the calibration): within 1.5 dB once
  // its running mean (0.3 s) has settled on the live context's output (resampled to its rate).
  await page.waitForFunction(() => {
    const p = window.rollnoise.listen.player;
    const want = window.rollnoise.state.current.listening.signals.time.lw_played_db;
    return Number.isFinite(p.levelDb) && Math.abs(p.levelDb - want) < 1.5;
  }, null, { timeout: 10_000 });
  // Settled (3 s, 10 time constants after the start): the calibrated read-out is the signal's level.
  await page.waitForTimeout(2000);
  const settledDb = await page.evaluate(() => window.rollnoise.listen.player.levelDb - window.rollnoise.state.current.listening.signals.time.lw_played_db);
  assert.ok(Math.abs(settledDb) < 1, `the settled meter reads ${settledDb} dB from the signal's level`);
  const text = await page.textContent("#listen-level");
  assert.match(text, /^\d+\.\d dB$/, text);
  console.log(`meter: ${text} while the time domain plays (signal ${await page.evaluate(() => window.rollnoise.state.current.listening.signals.time.lw_played_db.toFixed(1))} dB; settled ${settledDb.toFixed(2)} dB from it)`);
  const meter = await page.evaluate(() => document.getElementById("listen-meter").value);
  assert.ok(meter > 90 && meter < 130, `meter ${meter}`);

  // Switch to the frequency-domain model while playing: by keyboard on the radio group.
  await page.focus("#listen-time");
  await page.keyboard.press("ArrowRight");
  await page.waitForFunction(() => window.rollnoise.listen.player.playing === "freq", null, { timeout: 5000 });
  assert.match(await page.textContent("#listen-status"), /^Playing: frequency-domain model \(a\)/);
  await page.check("#listen-smooth");
  await page.waitForFunction(() => window.rollnoise.listen.player.playing === "smooth", null, { timeout: 5000 });

  // A pinned baseline, then a second run: the baseline's time domain becomes a source (A/B), and
  // playing goes on; unpinned, it is the previous run's.
  assert.equal(await page.$("#listen-compare"), null, "no previous run yet");
  await page.click("#pin-baseline");
  assert.equal(await page.$("#listen-compare"), null, "the baseline is this run itself");
  await page.fill("#f-support-pad_stiffness_n_m", "200");
  await runs(page, () => page.click("#run"));
  await page.waitForSelector("#listen-compare");
  assert.match(await page.textContent('label[for="listen-compare"]'), /time domain, baseline \(pinned\)/);
  assert.equal(await page.evaluate(() => window.rollnoise.listen.player.playing), "smooth", "still playing, now the new run");
  await page.check("#listen-compare");
  await page.waitForFunction(() => window.rollnoise.listen.player.playing === "compare", null, { timeout: 5000 });
  const ab = await page.evaluate(() => {
    const st = window.rollnoise.state;
    return [window.rollnoise.listen.player.source.listening === st.previous.listening, st.previous.listening !== st.current.listening];
  });
  assert.deepEqual(ab, [true, true]);
  await page.click("#clear-baseline");
  assert.match(await page.textContent('label[for="listen-compare"]'), /time domain, previous run/);

  await page.click("#listen-stop");
  assert.equal(await page.evaluate(() => window.rollnoise.listen.player.playing), null);
  assert.match(await page.textContent("#listen-status"), /^Stopped/);
  assert.deepEqual(b.problems, []);
});

test("the Listen section fits a phone and says what the signal is not", async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  const box = await page.evaluate(() => {
    const all = [document.getElementById("listen"), ...document.querySelectorAll("#listen *")];
    return { left: Math.min(...all.map((e) => e.getBoundingClientRect().left)), right: Math.max(...all.map((e) => e.getBoundingClientRect().right)) };
  });
  assert.ok(box.left >= 0 && box.right <= 390, `every part of Listen within 390 px: ${JSON.stringify(box)}`);
  const what = await page.textContent(".listen-what");
  assert.match(what, /not a pass-by recording/);
  assert.match(await page.textContent("#listen-calibration"), /limiter/);
  // An exported run holds no samples; imported, it has nothing to play: the page says to re-run.
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#export")]);
  const path = join(TARGET, "e2e-listen-run.json");
  await dl.saveAs(path);
  const text = readFileSync(path, "utf8");
  assert.equal(text.includes("listening") || text.includes("samples"), false, "no signals in the export");
  await page.setInputFiles("#import-file", path);
  await page.waitForFunction(() => /Imported/.test(document.getElementById("stage").textContent));
  assert.match(await page.textContent("#listen-status"), /loaded from a file, which holds no sound: re-run to listen/);
  assert.equal(await page.$("#listen-time"), null, "no source of the imported run");
  assert.deepEqual(b.problems, []);
});
