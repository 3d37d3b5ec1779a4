// The rolling animation (docs/theory.md §1.12): the rail over its sleepers, deflected by the computed
// response around the wheel, the wheel rolling at the simulated speed (slowed down), and the
// contact force and the static stiffness under the wheel scrolling with it.
//
// What is drawn, and from what:
// - the rail under the wheel: the simulated rail displacement u_r(t) (the run's excerpt, from the
//   moving Green's function and the contact-force history); around it the quasi-static line
//   w(x_w + d) = u_r(t)·S(d; ξ) of wasm deflectionTable (the static line of these supports);
// - the sleepers at the static pad–ballast transfer K_p/(K_p + K_b) of the rail above them;
// - the force trace: the excerpt's contact force at the positions the wheel has passed;
// - the stiffness trace: k(ξ) = 1/G₀(ξ|ξ), the static stiffness the wheel sees along the bay.
// Deflections are exaggerated (the factor is shown); lengths along the track are to scale.
//
// One clock drives every canvas (the tab's and the small one under the headline). Frames are drawn
// only while playing and while a canvas is on screen; a frame costs a few hundred canvas path points.

import { deflectionTable } from "./wasm.js";
import { el } from "./dom.js";

/** Wheel positions per bay and offsets per bay of the deflection table. */
const POSITIONS = 32;
const POINTS = 24;
/** Bays either side of the wheel in view, at most (fewer if the height limits the scale). */
const VIEW_BAYS = 2.5;
/** Slow-motion factors offered (simulated time per real time). */
const SLOW = [1 / 20, 1 / 50, 1 / 100, 1 / 200, 1 / 500, 1 / 1000, 1 / 2000];
/** A bay should take about this long (s) at the default slow-motion factor. */
const BAY_SECONDS = 1.5;
/** The quasi-static line is flagged above this fraction of c_min. */
const QUASI_STATIC_LIMIT = 0.3;

const fmt = (x, d = 1) => x.toLocaleString("en-GB", { minimumFractionDigits: d, maximumFractionDigits: d });
const slowLabel = (s) => `1/${Math.round(1 / s)}`;

/** The data of one run that the animation needs, or why there is none. */
export function animationData(run, table) {
  const sim = run?.simulation;
  const e = sim?.excerpt;
  if (!e || !(e.time_s?.length > 1)) return { why: "No time-domain run yet: press Run." };
  const p = run.params;
  const v = p.speed_m_s;
  const l = p.support.spacing_m;
  const smooth = e.smooth_force_n?.length === e.time_s.length && e.smooth_rail_displacement_m?.length === e.time_s.length;
  const span = e.time_s.at(-1);
  const bays = Math.floor((v * span) / l + 1e-9);
  return {
    v, l,
    radius: p.wheel.radius_m,
    sleeperWidth: p.radiation?.sleeper_width_m ?? 0.25,
    sleeperTransfer: p.support.pad_stiffness_n_m / (p.support.pad_stiffness_n_m + p.support.ballast_stiffness_n_m),
    dt: e.time_s[1] - e.time_s[0],
    time: e.time_s,
    rough: { force: e.force_n, rail: e.rail_displacement_m },
    smooth: smooth ? { force: e.smooth_force_n, rail: e.smooth_rail_displacement_m } : null,
    // Loop over whole bays, so that the wheel's place in the bay continues across the loop.
    loop_s: bays >= 1 ? (bays * l) / v : span,
    wholeBays: bays >= 1,
    table,
    preload: p.wheel.preload_n,
  };
}

/** Linear interpolation of samples `y` (step dt, from 0) at time t. */
function sample(y, dt, t) {
  const u = t / dt;
  const i = Math.min(Math.max(Math.floor(u), 0), y.length - 2);
  const a = Math.min(Math.max(u - i, 0), 1);
  return y[i] * (1 - a) + y[i + 1] * a;
}

/** The table's shape at bay position ξ (m), linear between its wheel positions: [S(d_j)]. */
function shapeAt(table, xi) {
  const q = table.positions_m.length;
  const u = ((xi / table.spacing_m) * q) % q;
  const i = Math.floor(u);
  const a = u - i;
  const s0 = table.shape[i];
  const s1 = table.shape[(i + 1) % q];
  return s0.map((s, j) => s * (1 - a) + s1[j] * a);
}

/** Static stiffness the wheel sees at bay position ξ (N/m). */
function stiffnessAt(table, xi) {
  const g = table.point_compliance_m_per_n;
  const q = g.length;
  const u = (((xi / table.spacing_m) * q) % q + q) % q;
  const i = Math.floor(u);
  const a = u - i;
  return 1 / (g[i] * (1 - a) + g[(i + 1) % q] * a);
}

/** Colours from the page's stylesheet (so a projector or dark theme follows it). */
function palette(canvas) {
  const cs = getComputedStyle(canvas);
  const v = (name, fallback) => cs.getPropertyValue(name).trim() || fallback;
  return {
    ink: v("--ink", "#111"),
    muted: v("--muted", "#555"),
    rail: v("--anim-rail", "#1f4e9c"),
    wheel: v("--anim-wheel", "#333"),
    sleeper: v("--anim-sleeper", "#8a6d3b"),
    ballast: v("--anim-ballast", "#d9d2c3"),
    force: v("--anim-force", "#c0392b"),
    stiff: v("--anim-stiffness", "#1e7d32"),
    bg: v("--bg", "#fff"),
  };
}

/**
 * Draw one frame of `d` at simulated time `t` (s, within the loop) and wheel travel `travel` (m,
 * cumulative, for the wheel's rotation) on `canvas`; `compact` draws the side view only. Returns
 * what a test reads: the wheel's position and the track position of the drawn line's lowest point.
 */
export function drawFrame(canvas, d, t, travel, { which = "rough", compact = false } = {}) {
  const dpr = window.devicePixelRatio || 1;
  const cssW = canvas.clientWidth || 600;
  const cssH = canvas.clientHeight || (compact ? 120 : 380);
  if (canvas.width !== Math.round(cssW * dpr) || canvas.height !== Math.round(cssH * dpr)) {
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const c = palette(canvas);
  ctx.fillStyle = c.bg;
  ctx.fillRect(0, 0, cssW, cssH);
  const font = parseFloat(getComputedStyle(canvas).fontSize) || 15;
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.textBaseline = "alphabetic";

  const run = d[which] ?? d.rough;
  const xw = d.v * t; // wheel position (m) in the loop; sleepers at nL
  const xi = ((xw % d.l) + d.l) % d.l;
  const ur = sample(run.rail, d.dt, t);
  const force = sample(run.force, d.dt, t);
  const table = d.table;
  const shape = shapeAt(table, xi);
  const offsets = table.offsets_m;

  // Side view: the wheel in the middle, lengths to scale: as many bays as the width holds with the
  // wheel (to scale too) fitting the side view's height under the text lines.
  const sideH = compact ? cssH : Math.round(cssH * 0.56);
  const textH = compact ? font + 8 : 2 * font + 14;
  const below = Math.max(0.2 * sideH, 2.2 * font);
  const pxPerM = Math.min(cssW / (2 * VIEW_BAYS * d.l), (sideH - textH - below) / (2 * d.radius * 1.04));
  const halfView = cssW / 2 / pxPerM; // m either side of the wheel
  const cx = cssW / 2;
  const toX = (x) => cx + (x - xw) * pxPerM;
  const railY0 = sideH - below;
  // Exaggeration: the largest displacement of the excerpt is drawn as a third of the space under the rail.
  const peak = Math.max(...run.rail.map(Math.abs), 1e-12);
  const exaggeration = (0.33 * below) / (peak * pxPerM);
  const yOf = (w) => railY0 - 0.33 * below + w * exaggeration * pxPerM; // down positive, as the model

  // Ballast, sleepers (displaced by the static transfer of the rail above them), rail.
  const sleeperH = 0.45 * below;
  ctx.fillStyle = c.ballast;
  ctx.fillRect(0, railY0 + 0.2 * below, cssW, sideH - railY0);
  const first = Math.floor((xw - halfView) / d.l) - 1;
  const last = Math.ceil((xw + halfView) / d.l) + 1;
  const railAt = (x) => {
    const dd = x - xw;
    const step = offsets[1] - offsets[0];
    const u = (dd - offsets[0]) / step;
    if (u <= 0 || u >= offsets.length - 1) return 0;
    const j = Math.floor(u);
    return ur * (shape[j] * (1 - (u - j)) + shape[j + 1] * (u - j));
  };
  ctx.fillStyle = c.sleeper;
  const sw = Math.max(d.sleeperWidth * pxPerM, 3);
  for (let n = first; n <= last; n++) {
    const x = n * d.l;
    const y = yOf(d.sleeperTransfer * railAt(x)) + 4;
    ctx.fillRect(toX(x) - sw / 2, y, sw, sleeperH);
  }
  ctx.strokeStyle = c.rail;
  ctx.lineWidth = compact ? 3 : 5;
  ctx.beginPath();
  let lowest = { y: -Infinity, x: xw };
  ctx.moveTo(0, yOf(railAt(xw - halfView)));
  for (let j = 0; j < offsets.length; j++) {
    const x = xw + offsets[j];
    const y = yOf(ur * shape[j]);
    if (y > lowest.y) lowest = { y, x };
    ctx.lineTo(toX(x), y);
  }
  ctx.lineTo(cssW, yOf(railAt(xw + halfView)));
  ctx.stroke();

  // The wheel: on the rail at the contact, rotating with the distance rolled.
  const r = d.radius * pxPerM;
  const wy = yOf(ur) - ctx.lineWidth / 2 - r;
  ctx.strokeStyle = c.wheel;
  ctx.lineWidth = compact ? 2 : 3;
  ctx.beginPath();
  ctx.arc(cx, wy, r, 0, 2 * Math.PI);
  ctx.stroke();
  const angle = travel / d.radius;
  ctx.beginPath();
  for (let k = 0; k < 6; k++) {
    const a = angle + (k * Math.PI) / 3;
    ctx.moveTo(cx + 0.15 * r * Math.cos(a), wy + 0.15 * r * Math.sin(a));
    ctx.lineTo(cx + 0.92 * r * Math.cos(a), wy + 0.92 * r * Math.sin(a));
  }
  ctx.stroke();
  ctx.beginPath();
  ctx.arc(cx, wy, 0.15 * r, 0, 2 * Math.PI);
  ctx.stroke();

  // Where the wheel is in the bay: a bar from sleeper to sleeper under the wheel.
  ctx.fillStyle = c.ink;
  const barY = sideH - 0.2 * below;
  const x0 = toX(xw - xi);
  const x1 = toX(xw - xi + d.l);
  ctx.fillRect(x0, barY, x1 - x0, 2);
  ctx.beginPath();
  ctx.arc(cx, barY + 1, 5, 0, 2 * Math.PI);
  ctx.fill();

  const info = { px_per_m: pxPerM, t_s: t, wheel_x_m: xw, lowest_x_m: lowest.x, bay_fraction: xi / d.l, rail_m: ur, force_n: force, exaggeration };
  ctx.fillStyle = c.ink;
  if (compact) {
    ctx.fillText(`${fmt(force / 1e3)} kN · ξ/L = ${fmt(xi / d.l, 2)}`, 8, font + 4);
    return info;
  }
  ctx.fillText(`t = ${fmt(t * 1e3, 2)} ms   wheel at ξ/L = ${fmt(xi / d.l, 2)} of the bay   rail under the wheel ${fmt(ur * 1e3, 3)} mm`, 8, font + 4);
  ctx.fillStyle = c.muted;
  ctx.fillText(`vertical deflection drawn × ${fmt(exaggeration, 0)}; lengths along the track to scale (sleepers ${fmt(d.l, 2)} m apart)`, 8, 2 * font + 8);

  // Traces against position along the track (the side view's axis): force behind the wheel,
  // stiffness over the whole view; a marker at the wheel.
  const traceTop = sideH + 6;
  const traceH = (cssH - traceTop) / 2 - 6;
  const forceLo = Math.min(...run.force);
  const forceHi = Math.max(...run.force);
  // A label on a backing of the background colour, so that no curve runs through its text.
  const labelAt = (text, x, y, align = "left") => {
    ctx.textAlign = align;
    const w = ctx.measureText(text).width;
    ctx.globalAlpha = 0.85;
    ctx.fillStyle = c.bg;
    ctx.fillRect(align === "left" ? x - 3 : x - w - 3, y - font, w + 6, font * 1.3);
    ctx.globalAlpha = 1;
    ctx.fillStyle = c.ink;
    ctx.fillText(text, x, y);
    ctx.textAlign = "left";
  };
  const trace = (top, label, values, lo, hi, colour, marker, unit) => {
    const pad = (hi - lo) * 0.1 || Math.abs(hi) * 0.01 || 1;
    const y = (val) => top + traceH - ((val - (lo - pad)) / (hi - lo + 2 * pad)) * traceH;
    ctx.strokeStyle = c.muted;
    ctx.lineWidth = 1;
    ctx.strokeRect(0.5, top + 0.5, cssW - 1, traceH);
    for (let n = first; n <= last; n++) {
      const x = toX(n * d.l);
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + traceH);
      ctx.setLineDash([3, 4]);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    values.forEach(([x, val], i) => (i ? ctx.lineTo(toX(x), y(val)) : ctx.moveTo(toX(x), y(val))));
    ctx.stroke();
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.arc(cx, y(marker), 5, 0, 2 * Math.PI);
    ctx.fill();
    labelAt(label, 8, top + font + 2);
    const inside = (yy) => Math.min(Math.max(yy, top + font + 2), top + traceH - 3);
    labelAt(`${unit(hi)} (largest)`, cssW - 8, inside(y(hi) + font / 2), "right");
    labelAt(`${unit(lo)} (smallest)`, cssW - 8, inside(y(lo) + font / 2), "right");
  };
  // The force at the positions passed in the left half of the view (the loop's earlier part wraps).
  const forceTrail = [];
  const steps = Math.min(400, Math.ceil(halfView / (d.v * d.dt)));
  for (let k = 0; k <= steps; k++) {
    const back = (k / steps) * halfView;
    let tt = t - back / d.v;
    if (tt < 0) tt += d.loop_s;
    if (tt < 0) break;
    forceTrail.push([xw - back, sample(run.force, d.dt, tt)]);
  }
  trace(traceTop, `contact force ${fmt(force / 1e3, 2)} kN (trace: where the wheel has been)`, forceTrail, forceLo, forceHi, c.force, force, (f) => `${fmt(f / 1e3, 2)} kN`);
  const kTrail = [];
  for (let k = 0; k <= 200; k++) {
    const x = xw - halfView + (k / 200) * 2 * halfView;
    kTrail.push([x, stiffnessAt(table, x) / 1e6]);
  }
  const ks = table.point_compliance_m_per_n.map((g) => 1 / g / 1e6);
  const kNow = stiffnessAt(table, xw) / 1e6;
  trace(traceTop + traceH + 12, `static stiffness under the wheel ${fmt(kNow, 1)} MN/m (sleepers: dashed lines)`, kTrail, Math.min(...ks), Math.max(...ks), c.stiff, kNow, (k) => `${fmt(k, 1)} MN/m`);
  return info;
}

/** The animation's controls and canvases in `panel`, and the small view in `mini` (or null). */
export function buildAnimation(panel, mini) {
  const canvas = el("canvas", { id: "rolling-canvas", className: "rolling" });
  canvas.setAttribute("role", "img");
  canvas.setAttribute("aria-label", "Animation: the wheel rolling over the sleepers, the rail deflecting under it, and the contact force and stiffness under the wheel");
  const play = el("button", { type: "button", id: "rolling-play", textContent: "Play" });
  const step = el("button", { type: "button", id: "rolling-step", textContent: "Step ▸", title: "One twentieth of a bay further" });
  const slow = el("select", { id: "rolling-slow" });
  for (const s of SLOW) slow.append(el("option", { value: String(s), textContent: `${slowLabel(s)} of real time` }));
  const which = el("select", { id: "rolling-which" },
    el("option", { value: "rough", textContent: "rough rail (the run's roughness)" }),
    el("option", { value: "smooth", textContent: "smooth rail (sleepers only)" }));
  const note = el("p", { id: "rolling-note", className: "stage" });
  const controls = el("div", { className: "actions rolling-controls" },
    play, step,
    el("label", {}, "Slow motion ", slow),
    el("label", {}, "Rail ", which));
  panel.append(controls, canvas, note);

  let miniCanvas = null;
  let miniPlay = null;
  if (mini) {
    miniCanvas = el("canvas", { id: "rolling-mini", className: "rolling-mini" });
    miniCanvas.setAttribute("role", "img");
    miniCanvas.setAttribute("aria-label", "Small animation of the wheel rolling over the sleepers");
    miniPlay = el("button", { type: "button", id: "rolling-mini-play", className: "small", textContent: "▶ See it roll" });
    mini.append(miniCanvas, miniPlay);
  }

  const a = {
    data: null, run: null, tableKey: null, table: null,
    t: 0, travel: 0, playing: false, raf: 0, last: 0, frames: 0, info: null,
  };

  const visible = (cv) => cv && cv.offsetParent !== null && !document.hidden;
  const draw = () => {
    if (!a.data || a.data.why) return;
    const opts = { which: which.value };
    if (visible(canvas)) a.info = drawFrame(canvas, a.data, a.t, a.travel, opts);
    if (visible(miniCanvas)) {
      const info = drawFrame(miniCanvas, a.data, a.t, a.travel, { ...opts, compact: true });
      a.info ??= info;
    }
    a.frames += 1;
  };
  // A new run is drawn at the next animation frame, not at once: the run's end changes the page
  // (headline, tables), and asking then whether the canvases are visible would lay the page out
  // once more before the frame does (about 12 ms of a what-if).
  let soon = 0;
  const drawSoon = () => {
    if (soon || a.playing) return; // a playing animation draws at its next frame anyway
    soon = requestAnimationFrame(() => {
      soon = 0;
      draw();
    });
  };
  const advance = (simulated) => {
    a.t += simulated;
    a.travel += simulated * a.data.v;
    a.t %= a.data.loop_s;
  };
  const frame = (now) => {
    if (!a.playing) return;
    const dtReal = Math.min((now - (a.last || now)) / 1000, 0.1);
    a.last = now;
    advance(dtReal * Number(slow.value));
    if (!visible(canvas) && !visible(miniCanvas)) return stop(); // hidden: nothing to animate
    draw();
    a.raf = requestAnimationFrame(frame);
  };
  const start = () => {
    if (!a.data || a.data.why || a.playing) return;
    a.playing = true;
    a.last = 0;
    a.raf = requestAnimationFrame(frame);
    label();
  };
  function stop() {
    a.playing = false;
    cancelAnimationFrame(a.raf);
    label();
  }
  function label() {
    play.textContent = a.playing ? "Pause" : "Play";
    play.setAttribute("aria-pressed", String(a.playing));
    if (miniPlay) miniPlay.textContent = a.playing ? "❚❚ Pause" : "▶ See it roll";
  }
  const toggle = () => (a.playing ? stop() : start());
  play.addEventListener("click", toggle);
  miniPlay?.addEventListener("click", toggle);
  step.addEventListener("click", () => {
    if (!a.data || a.data.why) return;
    stop();
    advance(a.data.l / a.data.v / 20);
    draw();
  });
  which.addEventListener("change", () => draw());
  slow.addEventListener("change", () => {
    slow.dataset.touched = "1"; // the user's choice outlives the next run's default
    describe();
  });

  function describe() {
    const d = a.data;
    if (!d || d.why) {
      note.textContent = d?.why ?? "";
      return;
    }
    const bay = d.l / d.v;
    const s = Number(slow.value);
    const parts = [
      `${fmt(d.v * 3.6, 0)} km/h: a bay every ${fmt(bay * 1e3, 2)} ms, shown in ${fmt(bay / s, 1)} s at ${slowLabel(s)} of real time.`,
      d.wholeBays ? `The run's first ${fmt(d.loop_s * 1e3, 1)} ms (${Math.round((d.loop_s * d.v) / d.l)} bays) loop.` : `The run is shorter than a bay: its ${fmt(d.loop_s * 1e3, 1)} ms loop, and the wheel's place in the bay jumps at the loop.`,
      "The rail under the wheel moves as computed; around it the line has the shape a static load gives on these supports (docs/theory.md §1.12).",
    ];
    if (!d.smooth) parts.push("This run has no smooth-rail history (saved before it was recorded): re-run to see the smooth rail.");
    if (d.v > QUASI_STATIC_LIMIT * d.table.critical_speed_m_s) {
      parts.push(`Note: ${fmt(d.v, 0)} m/s is ${fmt((100 * d.v) / d.table.critical_speed_m_s, 0)} % of the track's slowest bending wave (${fmt(d.table.critical_speed_m_s, 0)} m/s): the drawn line away from the wheel is only the quasi-static shape.`);
    }
    note.textContent = parts.join(" ");
    which.querySelector('option[value="smooth"]').disabled = !d.smooth;
    if (!d.smooth) which.value = "rough";
  }

  return {
    /** A completed run (state.current), or null. */
    setRun(run) {
      if (run === a.run) return;
      a.run = run;
      const p = run?.params;
      let table = null;
      if (p) {
        const key = JSON.stringify([p.rail, p.support]);
        if (key !== a.tableKey) {
          try {
            a.table = deflectionTable(p, POSITIONS, POINTS);
            a.tableKey = key;
          } catch (e) {
            a.table = null;
            a.tableKey = null;
            a.data = { why: `The deflection line could not be computed: ${e?.message ?? e}` };
          }
        }
        table = a.table;
      }
      if (table) {
        a.data = animationData(run, table);
        if (!a.data.why) {
          const s = SLOW.reduce((best, x) => (Math.abs(Math.log((a.data.l / a.data.v / x) / BAY_SECONDS)) < Math.abs(Math.log((a.data.l / a.data.v / best) / BAY_SECONDS)) ? x : best));
          if (!slow.dataset.touched) slow.value = String(s);
          a.t %= a.data.loop_s;
        }
      } else if (!p) a.data = { why: "No time-domain run yet: press Run." };
      play.disabled = step.disabled = !a.data || !!a.data.why;
      if (miniPlay) miniPlay.disabled = play.disabled;
      describe();
      drawSoon();
    },
    /** Redraw (a tab was shown, the window resized). */
    redraw: draw,
    get state() {
      return { playing: a.playing, frames: a.frames, info: a.info, slow: Number(slow.value), which: which.value, loop_s: a.data?.loop_s ?? null };
    },
    play: start,
    pause: stop,
  };
}
