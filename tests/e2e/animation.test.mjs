// End-to-end test of the rolling animation (www/animation.js, docs/theory.md §1.12) in headless
// Chromium: it plays at 30 frames/s or more with no main-thread task over 50 ms; the drawn rail's
// lowest point stays under the wheel while the sleepers pass beneath it (the rail line moves with
// the wheel); the rail under the wheel is the run's own computed displacement, rough or smooth; the
// small view under the headline is drawn. Saves target/animation.png (docs/animation.png). The
// stepping checks run again at 40 km/h on 0.8 m bays and at 400 km/h on soft-padded 0.5 m bays, where
// the note must say the line is only quasi-static (v > 0.3 c_min, computed here from the parameters).

import { test } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { open, settled, ink, TARGET } from "./helpers.mjs";

const RAIL = [0x1f, 0x4e, 0x9c];
const SLEEPER = [0x8a, 0x6d, 0x3b];

/** In the side view (top half) of the canvas: the mean column of the rail colour's lowest pixels,
 *  and the left edges of the sleeper-coloured runs along one row through the sleepers. */
const look = (page) =>
  page.evaluate(([rail, sleeper]) => {
    const c = document.getElementById("rolling-canvas");
    const w = c.width;
    const h = Math.floor(c.height / 2);
    const { data } = c.getContext("2d").getImageData(0, 0, w, h);
    const is = (i, rgb) => Math.abs(data[i] - rgb[0]) < 12 && Math.abs(data[i + 1] - rgb[1]) < 12 && Math.abs(data[i + 2] - rgb[2]) < 12;
    let low = -1;
    const cols = [];
    for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) if (is(4 * (y * w + x), rail)) {
      if (y > low) { low = y; cols.length = 0; }
      if (y === low) cols.push(x);
    }
    // The row through the sleepers: the row with the most sleeper-coloured pixels.
    let best = { y: -1, n: 0 };
    for (let y = 0; y < h; y++) {
      let n = 0;
      for (let x = 0; x < w; x++) if (is(4 * (y * w + x), sleeper)) n++;
      if (n > best.n) best = { y, n };
    }
    const edges = [];
    for (let x = 1; x < w; x++) {
      const i = 4 * (best.y * w + x);
      if (is(i, sleeper) && !is(i - 4, sleeper)) edges.push(x);
    }
    return { width: w, lowestColumn: cols.reduce((s, x) => s + x, 0) / cols.length, lowestRow: low, edges };
  }, [RAIL, SLEEPER]);

/** The excerpt's value of `key` at time t, linear between samples (as the page interpolates). */
const at = (e, key, t) => {
  const dt = e.time_s[1] - e.time_s[0];
  const u = t / dt;
  const i = Math.min(Math.floor(u), e.time_s.length - 2);
  return e[key][i] * (1 - (u - i)) + e[key][i + 1] * (u - i);
};

/**
 * Step the animation once and check it (on a bay of `l` m): the wheel advances L/20, the sleepers
 * pass under it by as much, the rail's lowest point stays under the wheel (the canvas's middle), and
 * the rail under the wheel is the run's computed displacement at that time. Returns the excerpt and
 * the state after the step.
 */
async function stepsWithTheWheel(page, l) {
  // Step: the wheel advances L/20; the sleepers pass under it by as much; the line's lowest point
  // stays under the wheel (the canvas's middle).
  const excerpt = await page.evaluate(() => window.rollnoise.state.current.simulation.excerpt);
  const before = await look(page);
  const s0 = await page.evaluate(() => window.rollnoise.animation.state);
  await page.click("#rolling-step");
  const after = await look(page);
  const s1 = await page.evaluate(() => window.rollnoise.animation.state);
  assert.ok(Math.abs(s1.info.wheel_x_m - s0.info.wheel_x_m - l / 20) < 1e-9, `the wheel moved L/20: ${s0.info.wheel_x_m} → ${s1.info.wheel_x_m}`);
  const pxPerM = s1.info.px_per_m;
  const shift = (l / 20) * pxPerM;
  const moved = after.edges.filter((x) => before.edges.some((x0) => Math.abs(x0 - shift - x) <= 1.5));
  assert.ok(moved.length >= Math.min(after.edges.length, before.edges.length) - 1 && moved.length >= 3,
    `the sleepers moved left by ${shift.toFixed(1)} px: ${before.edges} → ${after.edges}`);
  for (const f of [before, after]) {
    assert.ok(Math.abs(f.lowestColumn - f.width / 2) < 0.3 * l * pxPerM, `the rail's lowest point is under the wheel: column ${f.lowestColumn} of ${f.width}`);
  }
  // The rail under the wheel is the run's computed displacement at that time.
  assert.ok(Math.abs(s1.info.rail_m - at(excerpt, "rail_displacement_m", s1.info.t_s)) < 1e-12, "rough rail: the excerpt's rail displacement");
  assert.ok(Math.abs(s1.info.force_n - at(excerpt, "force_n", s1.info.t_s)) < 1e-6, "rough rail: the excerpt's force");
  return { excerpt, s1 };
}

test("the rolling animation plays smoothly, the rail line moves with the wheel, from the run's own response", async () => {
  const b = await open({ width: 1280, height: 720 });
  try {
    const { page } = b;
    await page.goto(`${b.server.url}#rolling`);
    const s = await settled(page);
    assert.equal(s.status, "done", `${s.stage} ${s.error}`);
    const note = await page.textContent("#rolling-note");
    assert.match(note, /300 km\/h: a bay every 7\.20 ms/, note);
    assert.equal(await page.isEnabled("#rolling-play"), true);
    const mini = await ink(page, "rolling-mini");
    assert.ok(mini.visible && mini.count > 2000, `the small view under the headline is drawn: ${JSON.stringify(mini)}`);

    const { excerpt, s1 } = await stepsWithTheWheel(page, 0.6);
    await page.selectOption("#rolling-which", "smooth");
    await page.click("#rolling-step");
    const s2 = await page.evaluate(() => window.rollnoise.animation.state);
    assert.equal(s2.which, "smooth");
    assert.ok(Math.abs(s2.info.rail_m - at(excerpt, "smooth_rail_displacement_m", s2.info.t_s)) < 1e-12, "smooth rail: its own displacement");
    assert.ok(Math.abs(s2.info.force_n - at(excerpt, "smooth_force_n", s2.info.t_s)) < 1e-6, "smooth rail: its own force");

    // Play for 2 s: frames per second, and the main thread's long tasks meanwhile.
    await page.evaluate(() => {
      window.__long = [];
      new PerformanceObserver((list) => window.__long.push(...list.getEntries().map((e) => e.duration))).observe({ type: "longtask" });
    });
    const f0 = await page.evaluate(() => ({ frames: window.rollnoise.animation.state.frames, t: performance.now(), x: window.rollnoise.animation.state.info.wheel_x_m }));
    await page.click("#rolling-play");
    await page.waitForTimeout(2000);
    const f1 = await page.evaluate(() => ({ frames: window.rollnoise.animation.state.frames, t: performance.now(), playing: window.rollnoise.animation.state.playing, long: window.__long }));
    await page.locator("#panel-rolling").screenshot({ path: join(TARGET, "animation.png") });
    await page.click("#rolling-play");
    const fps = ((f1.frames - f0.frames) * 1000) / (f1.t - f0.t);
    console.log(`animation: ${fps.toFixed(1)} frames/s over ${((f1.t - f0.t) / 1000).toFixed(2)} s; long tasks ${JSON.stringify(f1.long)}`);
    assert.ok(f1.playing, "it was playing");
    assert.ok(fps >= 30, `≥ 30 frames/s: ${fps.toFixed(1)}`);
    assert.deepEqual(f1.long.filter((d) => d > 50), [], "no main-thread task over 50 ms while it plays");
    const paused = await page.evaluate(() => window.rollnoise.animation.state);
    assert.equal(paused.playing, false, "the button pauses it");
    assert.notEqual(paused.info.t_s, s2.info.t_s, "the wheel rolled on while playing");
    assert.deepEqual(b.problems, []);
  } finally {
    await b.close();
  }
});

/** c_min = (4 s EI / m²)^¼ of docs/theory.md §1.12, from the run's parameters (written out here). */
const criticalSpeed = (p) => {
  const s = (p.support.pad_stiffness_n_m * p.support.ballast_stiffness_n_m) / (p.support.pad_stiffness_n_m + p.support.ballast_stiffness_n_m) / p.support.spacing_m;
  const m = p.rail.mass_per_length_kg_m + p.support.sleeper_mass_kg / p.support.spacing_m;
  return ((4 * s * p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4) / (m * m)) ** 0.25;
};

// Off the default: slow on wide bays, and fast on close, soft-padded ones (where the note says the
// line is only quasi-static).
for (const [kmh, l, pad] of [[40, 0.8, 1e9], [400, 0.5, 1e8]]) {
  test(`the rolling animation at ${kmh} km/h on ${l} m bays`, async () => {
    const b = await open({ width: 1280, height: 720 });
    try {
      const { page } = b;
      await page.goto(`${b.server.url}?speed_m_s=${kmh / 3.6}&support.spacing_m=${l}&support.pad_stiffness_n_m=${pad}&simulation.duration_s=0.2#rolling`);
      const s = await settled(page);
      assert.equal(s.status, "done", `${s.stage} ${s.error}`);
      const p = await page.evaluate(() => window.rollnoise.state.current.params);
      const bayMs = (l / (kmh / 3.6)) * 1e3;
      const note = await page.textContent("#rolling-note");
      assert.ok(note.includes(`${kmh} km/h: a bay every ${bayMs.toFixed(2)} ms`), note);
      const c = criticalSpeed(p);
      console.log(`${kmh} km/h on ${l} m: v/c_min = ${(kmh / 3.6 / c).toFixed(2)}`);
      assert.equal(note.includes("only the quasi-static shape"), kmh / 3.6 > 0.3 * c, `${kmh / 3.6} m/s against c_min ${c} m/s: ${note}`);
      await stepsWithTheWheel(page, l);
      assert.deepEqual(b.problems, []);
    } finally {
      await b.close();
    }
  });
}
