// Listening: play a run's radiated rail sound with Web Audio (docs/theory.md §7.7). The signals come
// from wasm `simulate` (`listening`, kept beside the report in state.current.listening, never
// exported). One audio graph, used by the live AudioContext and by an OfflineAudioContext (the page
// test renders through it):
//
//   AudioBufferSourceNode (loop) → GainNode (calibrated level, crossfade) → limiter (WaveShaper) →
//   AnalyserNode (level meter) → destination
//
// No autoplay: the AudioContext is created on the first click on Play.

import { $, el } from "./dom.js";
import { state } from "./state.js";
import { comparisonOf } from "./compare.js";

/** Length of the crossfade when a source starts, stops or is switched (s). */
export const CROSSFADE_S = 0.03;
/** The limiter is exactly linear up to this peak (full scale 1: −6 dBFS), and saturates above it. */
export const LIMIT_PEAK = 0.5;
/** Time constant of the level meter's running mean square (s). */
export const METER_TAU_S = 0.3;

/**
 * The limiter's transfer curve for a WaveShaperNode: `y = x` for |x| ≤ LIMIT_PEAK (exactly: the curve
 * is linear there and the node interpolates linearly between its points), and above it
 * `sign(x)·(k + (1 − k)·tanh((|x| − k)/(1 − k)))`, reaching 0.88 at |x| = 1 (inputs beyond ±1 hold
 * the end values). `n` odd, so that 0 is a point of the curve.
 */
export function limiterCurve(n = 4097, k = LIMIT_PEAK) {
  const curve = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    const x = (2 * i) / (n - 1) - 1;
    const a = Math.abs(x);
    curve[i] = a <= k ? x : Math.sign(x) * (k + (1 - k) * Math.tanh((a - k) / (1 - k)));
  }
  return curve;
}

/** The largest |sample| of a signal's samples, computed once per samples array (a run's signals
 * do not change, and the Listen section is drawn again at every run). */
const peaks = new WeakMap();
function peakOf(samples) {
  let p = peaks.get(samples);
  if (p === undefined) {
    p = samples.reduce((a, x) => Math.max(a, Math.abs(x)), 0);
    peaks.set(samples, p);
  }
  return p;
}

/** Digital amplitude per √W: calibration_rms at calibration_level_db (dB re 1 pW). */
export const gainOf = (listening) => listening.calibration_rms / Math.sqrt(1e-12 * 10 ** (listening.calibration_level_db / 10));

/** The sound power level (dB re 1 pW) that plays at digital RMS `rms`: the calibration read back. */
export const levelOfRms = (listening, rms) => listening.calibration_level_db + 20 * Math.log10(rms / listening.calibration_rms);

/**
 * The audio graph on context `ctx` (an AudioContext or an OfflineAudioContext): the limiter, the
 * meter's analyser and the destination, and voices that start and stop on it with a crossfade.
 * Returns {input, limiter, analyser, start(buffer, gain, when), stop(voice, when)}.
 */
export function buildGraph(ctx) {
  const limiter = new WaveShaperNode(ctx, { curve: limiterCurve(), oversample: "none" });
  const analyser = new AnalyserNode(ctx, { fftSize: 2048, smoothingTimeConstant: 0 });
  limiter.connect(analyser).connect(ctx.destination);
  return {
    input: limiter,
    limiter,
    analyser,
    /** Loop `buffer` at `gain` from `when` (s, context time), fading in over CROSSFADE_S. */
    start(buffer, gain, when = ctx.currentTime) {
      const source = new AudioBufferSourceNode(ctx, { buffer, loop: true });
      const level = new GainNode(ctx, { gain: 0 });
      level.gain.setValueAtTime(0, when);
      level.gain.linearRampToValueAtTime(gain, when + CROSSFADE_S);
      source.connect(level).connect(limiter);
      source.start(when);
      return { source, level };
    },
    /** Fade `voice` out over CROSSFADE_S from `when`, then stop it. */
    stop(voice, when = ctx.currentTime) {
      const g = voice.level.gain;
      g.cancelScheduledValues(when);
      g.setValueAtTime(g.value, when);
      g.linearRampToValueAtTime(0, when + CROSSFADE_S);
      voice.source.stop(when + CROSSFADE_S + 0.01);
    },
  };
}

/** One signal of `listening` as an AudioBuffer (mono, at the signal's own sample rate, √W). */
export function bufferOf(listening, key) {
  const samples = listening.signals[key].samples;
  const buffer = new AudioBuffer({ numberOfChannels: 1, length: samples.length, sampleRate: listening.sample_rate_hz });
  buffer.copyToChannel(samples, 0);
  return buffer;
}

/**
 * The playable sources of the page state: [{key, label, listening, signal}] (signal: the key in
 * listening.signals), the current run's models and, if it has signals, the compared run's time domain.
 */
export function sourcesOf(s = state) {
  const cur = s.current?.listening;
  const out = [];
  if (cur?.signals) {
    out.push({ key: "time", label: "time domain, rough rail (c)", listening: cur, signal: "time" });
    out.push({ key: "freq", label: "frequency-domain model (a), synthesised", listening: cur, signal: "freq" });
    out.push({ key: "local", label: "frequency-domain model, local receptance (b), synthesised", listening: cur, signal: "local" });
    out.push({ key: "smooth", label: "time domain, smooth rail (d)", listening: cur, signal: "smooth" });
  }
  const cmp = comparisonOf(s);
  const other = cmp.run && cmp.run !== s.current ? cmp.run.listening : null;
  if (other?.signals) {
    const label = cmp.label === "baseline" ? "time domain, baseline (pinned)" : "time domain, previous run";
    out.push({ key: "compare", label, listening: other, signal: "time" });
  }
  return out;
}

/**
 * Render `seconds` of `source` through the page's graph in an OfflineAudioContext at the signal's
 * sample rate (no resampling). Resolves with the rendered Float32Array.
 */
export async function renderOffline(source, seconds) {
  const fs = source.listening.sample_rate_hz;
  const ctx = new OfflineAudioContext({ numberOfChannels: 1, length: Math.round(seconds * fs), sampleRate: fs });
  const graph = buildGraph(ctx);
  graph.start(bufferOf(source.listening, source.signal), gainOf(source.listening), 0);
  const rendered = await ctx.startRendering();
  return rendered.getChannelData(0);
}

// ---- The live player on the sound tab ------------------------------------------------------------
export const player = {
  context: null, // the AudioContext, made on the first click on Play
  graph: null,
  voice: null, // the playing {source, level}, or null
  playing: null, // the key of the playing source, or null
  meanSquare: 0, // the meter's running mean square (digital)
  levelDb: NaN, // the meter's read-out (dB re 1 pW, through the calibration)
  frame: 0,
};

const chosenKey = () => document.querySelector('input[name="listen-source"]:checked')?.value ?? "time";
const fmt1 = (v) => (Number.isFinite(v) ? v.toFixed(1) : "–");

/** Start or switch to the chosen source (crossfade), creating the AudioContext on first use. */
async function play() {
  const source = sourcesOf().find((s) => s.key === chosenKey());
  if (!source) return;
  if (!player.context) {
    player.context = new AudioContext();
    player.graph = buildGraph(player.context);
  }
  if (player.context.state === "suspended") await player.context.resume();
  const g = player.graph;
  if (player.voice) g.stop(player.voice);
  player.voice = g.start(bufferOf(source.listening, source.signal), gainOf(source.listening));
  player.playing = source.key;
  player.source = source;
  if (!player.frame) player.frame = requestAnimationFrame(meter);
  renderListen();
}

function stop() {
  if (player.voice) player.graph.stop(player.voice);
  player.voice = null;
  player.playing = null;
  player.source = null;
  renderListen();
}

let lastFrame = 0;
const scratch = new Float32Array(2048);
/** The level meter: running mean square of the analyser's output, as dB re 1 pW. */
function meter(t) {
  player.frame = 0;
  if (!player.graph) return;
  player.graph.analyser.getFloatTimeDomainData(scratch);
  const ms = scratch.reduce((a, x) => a + x * x, 0) / scratch.length;
  const dt = lastFrame ? Math.min(1, (t - lastFrame) / 1000) : 0.016;
  lastFrame = t;
  player.meanSquare += (1 - Math.exp(-dt / METER_TAU_S)) * (ms - player.meanSquare);
  const cal = player.source?.listening ?? state.current?.listening;
  player.levelDb = cal?.calibration_rms ? levelOfRms(cal, Math.sqrt(player.meanSquare)) : NaN;
  const m = $("listen-meter");
  if (m) {
    m.value = Number.isFinite(player.levelDb) ? Math.max(m.min, Math.min(m.max, player.levelDb)) : m.min;
    $("listen-level").textContent = Number.isFinite(player.levelDb) && player.meanSquare > 1e-14 ? `${fmt1(player.levelDb)} dB` : "silence";
  }
  if (player.voice || player.meanSquare > 1e-14) player.frame = requestAnimationFrame(meter);
  else lastFrame = 0;
}

/** The Listen section of the sound tab (call once; renderListen fills it). */
export function buildListen() {
  const radios = el("div", { id: "listen-sources", className: "listen-sources" });
  const box = el("section", { id: "listen", className: "listen", ariaLabel: "Listen to the run" },
    el("h3", {}, "Listen"),
    el("p", { className: "listen-what" },
      "What plays is the rail's radiated sound power per wheel as a signal, in the third-octave bands listed below: the contact force of the run ",
      "through the rail's bay-averaged radiation transfer ρ₀c₀σwω²·ESD1, looped over the run's record (docs/theory.md §7.7). The frequency-domain models are ",
      "synthesised with random phases to their computed spectrum. It is not a pass-by recording: no wheel or sleeper radiation, no propagation to a listener, ",
      "no Doppler shift, no room; and a short record loops audibly."),
    el("fieldset", { className: "listen-choice" }, el("legend", {}, "Source (its L_W in dB re 1 pW over the played bands; switch while playing)"), radios),
    el("div", { className: "actions" },
      el("button", { type: "button", id: "listen-play", textContent: "Play" }),
      el("button", { type: "button", id: "listen-stop", textContent: "Stop", disabled: true }),
      el("label", { htmlFor: "listen-meter", className: "listen-meter-label" }, "Level"),
      el("meter", { id: "listen-meter", min: 40, max: 130, low: 40, high: 125, optimum: 80, value: 40 }),
      el("output", { id: "listen-level", htmlFor: "listen-meter", className: "listen-level" }, "silence"),
    ),
    el("p", { id: "listen-status", className: "small", role: "status", ariaLive: "polite" }),
    el("p", { id: "listen-calibration", className: "small muted" }),
  );
  box.addEventListener("change", (e) => {
    if (e.target.name === "listen-source" && player.voice) play();
  });
  box.querySelector("#listen-play").addEventListener("click", play);
  box.querySelector("#listen-stop").addEventListener("click", stop);
  return box;
}

/** Fill the Listen section from the page state (after every run, pin or import). */
export function renderListen() {
  const radios = $("listen-sources");
  if (!radios) return;
  const sources = sourcesOf();
  const want = player.playing ?? chosenKey();
  radios.replaceChildren(...sources.map((s) => {
    const input = el("input", { type: "radio", name: "listen-source", value: s.key, id: `listen-${s.key}`, checked: s.key === want });
    const lw = s.listening.signals[s.signal].lw_played_db;
    return el("label", { className: "listen-option", htmlFor: input.id }, input, ` ${s.label} `, el("span", { className: "muted" }, `(${fmt1(lw)} dB)`));
  }));
  if (sources.length && !radios.querySelector("input:checked")) radios.querySelector("input").checked = true;
  const cur = state.current;
  const l = cur?.listening;
  $("listen-play").disabled = !sources.length;
  $("listen-stop").disabled = !player.voice;
  $("listen-play").textContent = player.voice ? "Play the chosen source" : "Play";
  let status;
  if (!cur?.simulation) status = "No run yet.";
  else if (!l && state.listeningPending) status = "Preparing the sound of this run …";
  else if (!l) status = "This run was loaded from a file, which holds no sound: re-run to listen.";
  else if (l.error) status = `No sound for this run: ${l.error}.`;
  else if (player.voice) {
    const sig = player.source.listening.signals[player.source.signal];
    status = `Playing: ${player.source.label}, ${fmt1(sig.lw_played_db)} dB re 1 pW (the report's levels summed over these bands: ${fmt1(sig.lw_report_db)} dB).`;
  }
  else status = "Stopped. Nothing plays until you press Play.";
  $("listen-status").textContent = status;
  if (l?.signals) {
    const bands = l.played_nominal_hz;
    const peak = (key) => peakOf(l.signals[key].samples) * gainOf(l);
    const limited = ["time", "freq", "local", "smooth"].filter((k) => peak(k) > LIMIT_PEAK);
    $("listen-calibration").textContent =
      `Bands ${bands[0]} Hz – ${bands.at(-1)} Hz (${l.band_lo_hz.toFixed(0)}–${l.band_hi_hz.toFixed(0)} Hz), ${l.sample_rate_hz.toFixed(0)} samples/s, ` +
      `a loop of ${l.duration_s.toFixed(2)} s. Calibration, the same for every source and run: ${l.calibration_level_db} dB re 1 pW plays at an RMS of ` +
      `${l.calibration_rms} of full scale, so the level differences you hear are the computed ones. The figures in brackets are each signal's power; ` +
      `the time-domain ones are the periodogram of the loop (the record less one bay), which differs by chance from the report's Welch estimate (about 0.5 dB in a 0.2 s run, ` +
      `less in longer runs). The level read-out is the played level through the same calibration. ` +
      `A limiter protects the speakers: it is exactly linear up to a peak of ${LIMIT_PEAK} of full scale (−6 dBFS) and acts only above it` +
      (limited.length ? `, which the peaks of ${limited.join(", ")} reach in this run: what you hear of them is limited.` : "; no source of this run reaches it.");
  } else $("listen-calibration").textContent = "";
  // A new run while playing: the same choice, now of the new run (crossfaded), once its signals
  // are in (until then the old one plays on).
  if (player.voice && player.source && !state.listeningPending && !sources.some((s) => s.listening === player.source.listening && s.key === player.source.key)) {
    if (sources.some((s) => s.key === player.playing)) play();
    else stop();
  }
}
