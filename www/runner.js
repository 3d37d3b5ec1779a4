// Compute Workers on the main-thread side: start them, send runs (protocol.js), turn replies into
// callbacks and a Promise, and stop a run at once by terminating its Worker.
//
//   const w = new ComputeWorker(wasmModule);  // or a Promise of it
//   const {timings, id} = await w.run(params, ["track", "simulation"], {onProgress, onPart});
//   w.onListening = ({id, listening}) => …;  // the run's signals to play, after the run
//   w.terminate();   // the pending run rejects with a RunError of kind "cancelled"
//
// `Runner` keeps one Worker for the page's runs plus one warm spare, so that Cancel swaps in a
// ready Worker (no script fetch, works offline), and helper Workers that build shares of a new
// moving kernel for them (protocol.js). `Pool` spreads many runs over several Workers.

import * as msg from "./protocol.js";

const WORKER_URL = new URL("./worker.js", import.meta.url);

/** Why a run ended without a result: kind is "failed" | "crashed" | "cancelled". */
export class RunError extends Error {
  constructor(kind, message, { part = null, fatal = false, detail = null } = {}) {
    super(message);
    this.name = "RunError";
    this.kind = kind;
    this.part = part;
    this.fatal = fatal;
    /** For invalid parameters: the wasm's structured description (protocol.js `error`). */
    this.detail = detail;
  }
}

let nextId = 1;

/** How long a run whose track report a helper Worker posted waits for it after `done` (ms). */
const TRACK_WAIT_MS = 5000;

/**
 * Give worker `w` ({worker, dead}) the compiled wasm `module`, or, if `module` is a Promise of it,
 * once it is compiled: a Worker started before the page's wasm is compiled loads its scripts
 * meanwhile. (A run posted after the module is sent finds it there; without one the Worker fetches
 * and compiles the wasm itself.)
 */
function sendModule(w, module) {
  if (module instanceof Promise) module.then((m) => sendModule(w, m), () => {});
  else if (module && !w.dead) w.worker.postMessage(msg.init(module));
}

/** What a person is told when a Worker's wasm instance trapped (its message: "unreachable", …). */
export function trapMessage(detail) {
  if (/^busy:/.test(detail)) return `its WebAssembly instance was left unusable by an earlier failure (${detail})`;
  return `the computation stopped its WebAssembly instance: it ran out of memory or hit an internal error (${detail})`;
}

/** One module Worker with its own wasm instance; one run at a time. */
export class ComputeWorker {
  constructor(module) {
    this.job = null; // {id, resolve, reject, handlers}
    this.dead = false;
    this.worker = new Worker(WORKER_URL, { type: "module" });
    this.worker.onmessage = (event) => this.#onMessage(event.data);
    // addEventListener, not onmessageerror: Chromium's Worker has no onmessageerror property.
    this.worker.addEventListener("error", (event) => {
      event.preventDefault();
      this.#crash(`the compute worker stopped: ${event.message || "its script failed to load, or it ran out of memory"}`);
    });
    this.worker.addEventListener("messageerror", () => this.#crash("a message from the compute worker could not be read (out of memory?)"));
    sendModule(this, module);
  }

  get busy() {
    return this.job !== null;
  }

  /**
   * Run `parts` for `params`; resolves with {timings, id}, rejects with a RunError. The
   * simulation's signals to play come after the run, to `onListening({id, listening})`;
   * `listening: false` skips them. `progressMs`: the least time between two progress messages
   * (protocol.js `progress_ms`), or null.
   */
  run(params, parts, handlers = {}, { listening = true, progressMs = null } = {}) {
    if (this.dead) return Promise.reject(new RunError("crashed", "the compute worker has stopped"));
    if (this.job) return Promise.reject(new RunError("failed", "the compute worker is busy"));
    const id = nextId++;
    return new Promise((resolve, reject) => {
      this.job = { id, resolve, reject, handlers };
      this.worker.postMessage(msg.run(id, params, parts, msg.TRACK_GRID, listening, progressMs));
    });
  }

  /** Stop at once; a pending run rejects as cancelled. The Worker cannot be used again. */
  terminate() {
    this.worker.terminate();
    this.dead = true;
    this.#finish((job) => job.reject(new RunError("cancelled", "cancelled")));
  }

  /**
   * The run's timings, from the compute Worker's last part or its `done`. If a helper computes the
   * track part (`track_on_helper`), the run ends when that part is here too. The last part's timings
   * come first (`confirmed` false), while the helper may still be computing; the `done` that
   * follows confirms that the helper posted its part, before it told the compute Worker, but
   * through another Worker, so it may still be on its way. If it is not here within TRACK_WAIT_MS
   * of that, the run fails rather than end with the track report of the run before.
   */
  #done(job, timings, { confirmed = true } = {}) {
    if (!timings?.track_on_helper || job.track) return this.#finish((j) => j.resolve({ timings: this.#timings(j, timings), id: j.id }));
    job.done = timings;
    if (!confirmed) return; // the last part's timings: the compute Worker's "done" follows
    setTimeout(() => {
      if (this.job === job) this.#finish((j) => j.reject(new RunError("failed", "the track report from the helper Worker did not arrive", { part: "track" })));
    }, TRACK_WAIT_MS);
  }

  /** The run's timings, with the track part's as it came (from a helper, or this Worker). */
  #timings(job, timings) {
    if (!job.track) return timings;
    return { ...timings, track_ms: job.track.ms, track_on_helper: job.track.helper };
  }

  #finish(settle) {
    const job = this.job;
    this.job = null;
    if (job) settle(job);
  }

  #crash(message) {
    this.worker.terminate();
    this.dead = true;
    this.#finish((job) => job.reject(new RunError("crashed", message)));
  }

  /** A run's part that a helper Worker posted to the page (its track report), taken as this Worker's. */
  deliver(m) {
    if (m?.type === "part") this.#onMessage(m, true);
  }

  #onMessage(m, fromHelper = false) {
    // A run's signals to listen to come after its `done`, when the run has ended here.
    if (m?.type === "listening") return this.onListening?.(m);
    const job = this.job;
    if (!job || m?.id !== job.id) return;
    if (m.type === "progress") job.handlers.onProgress?.(m);
    else if (m.type === "part") {
      job.handlers.onPart?.(m.part, m.report, m.ms);
      if (m.part === "track") job.track = { ms: m.ms, helper: fromHelper };
      // The compute Worker's last part carries the run's timings (protocol.js): with the track part
      // from a helper still to come, the run ends when that is here.
      if (m.done) this.#done(job, m.done, { confirmed: !m.done.track_on_helper });
      else if (job.done && job.track) this.#finish((j) => j.resolve({ timings: this.#timings(j, j.done), id: j.id }));
    } else if (m.type === "done") this.#done(job, m.timings);
    else if (m.type === "error") {
      if (m.fatal) this.#crash(trapMessage(m.message));
      else this.#finish((j) => j.reject(new RunError("failed", m.message, { part: m.part, detail: m.detail ?? null })));
    }
  }
}

/**
 * Helper Workers besides the compute Worker: the machine's cores less one, at most 3. Each builds a
 * share of a new moving kernel for the compute Worker (worker.js buildKernelInParts).
 */
export const KERNEL_HELPERS = Math.max(0, Math.min(3, (globalThis.navigator?.hardwareConcurrency || 1) - 1));

/** A Worker that only serves kernel parts to the compute Workers connected to it. */
class HelperWorker {
  /** `onPart(message)`: a run's part that this helper posted to the page (its track report). */
  constructor(module, onPart) {
    this.dead = false;
    this.worker = new Worker(WORKER_URL, { type: "module" });
    this.worker.onmessage = (event) => onPart(event.data);
    this.worker.addEventListener("error", (event) => {
      event.preventDefault();
      this.dead = true; // the compute Workers build its parts themselves after their grace period
    });
    sendModule(this, module);
  }

  /** Connect compute Worker `w` to this helper by a MessageChannel. */
  serve(w) {
    const channel = new MessageChannel();
    this.worker.postMessage({ type: "serve", port: channel.port1 }, [channel.port1]);
    w.worker.postMessage({ type: "helper", port: channel.port2 }, [channel.port2]);
  }
}

/**
 * The page's Worker plus a warm spare, and the kernel helpers they share; `cancel()` stops the
 * current run at once.
 */
export class Runner {
  constructor(module, helpers = KERNEL_HELPERS) {
    this.module = module;
    // A helper's track part goes to the compute Worker whose run it belongs to (by the run's id).
    this.onHelperPart = (m) => [this.active, this.spare].forEach((w) => w?.deliver(m));
    this.helpers = Array.from({ length: helpers }, () => new HelperWorker(module, this.onHelperPart));
    this.active = this.#connect(new ComputeWorker(module));
    this.spare = null;
    this.replacements = 0; // Workers replaced after a crash or trap
    /** `({id, listening})`: a run's signals to play, after the run (protocol.js `listening`). */
    this.onListening = null;
  }

  #connect(w) {
    this.helpers = this.helpers.map((h) => (h.dead ? new HelperWorker(this.module, this.onHelperPart) : h));
    for (const h of this.helpers) h.serve(w);
    w.onListening = (m) => this.onListening?.(m);
    return w;
  }

  get busy() {
    return this.active?.busy ?? false;
  }

  /** ComputeWorker.run on the page's Worker (`options`: {listening}). */
  async run(params, parts, handlers, options) {
    if (!this.active || this.active.dead) this.active = this.#take();
    const worker = this.active;
    try {
      return await worker.run(params, parts, handlers, options);
    } catch (e) {
      // A Worker that crashed or trapped is dead: put a fresh one in its place at once, so that
      // the next run starts on a clean instance.
      if (e instanceof RunError && e.kind === "crashed" && this.active === worker) {
        this.replacements++;
        this.active = this.#take();
        this.warmSpare();
        e.replaced = true;
      }
      throw e;
    } finally {
      if (this.active?.dead) this.active = null;
    }
  }

  /** Terminate the running Worker (its cache is lost) and swap in the spare. */
  cancel() {
    this.active?.terminate();
    this.active = this.#take();
    this.warmSpare();
  }

  /** Start a spare Worker if there is none (call when the machine is idle). */
  warmSpare() {
    if (!this.spare || this.spare.dead) this.spare = this.#connect(new ComputeWorker(this.module));
  }

  #take() {
    const w = this.spare && !this.spare.dead ? this.spare : this.#connect(new ComputeWorker(this.module));
    this.spare = null;
    return w;
  }
}

/** The least time between two progress messages of a Pool's run (ms): a sweep shows its progress in sum, four times a second. */
export const POOL_PROGRESS_MS = 250;

/**
 * Workers for many runs at once (a sweep), simulation only (without its signals to play), kept
 * between them: `warm()` starts them ahead (when the sweep's form is shown), so that a sweep's first
 * runs do not wait for new Workers to load and instantiate the wasm, and a sweep after another
 * finds Workers whose wasm memory has already grown. `cancel()` of a run terminates them all (wasm
 * cannot be interrupted); the next `warm()` or run starts fresh ones.
 */
export class Pool {
  constructor(module, size) {
    this.module = module;
    this.size = Math.max(1, size);
    this.workers = [];
  }

  /** Start the Workers that are not running. */
  warm() {
    this.workers = this.workers.filter((w) => !w.dead);
    while (this.workers.length < this.size) this.workers.push(new ComputeWorker(this.module));
  }

  /**
   * Run `jobs` (an array of params) on the Workers, each taking the next job when it is done. Calls
   * `onResult(index, report, ms)` and `onError(index, RunError)` per job and `onProgress(fraction)`.
   * Returns {promise, cancel}; `cancel()` terminates every Worker at once.
   */
  run(jobs, { onResult, onError, onProgress } = {}) {
    this.warm();
    const pool = this.workers.slice(0, Math.max(1, Math.min(this.size, jobs.length)));
    const fractions = new Array(jobs.length).fill(0);
    let next = 0;
    let cancelled = false;
    const report = () => onProgress?.(fractions.reduce((a, b) => a + b, 0) / jobs.length);
    const drain = async (slot) => {
      while (!cancelled && next < jobs.length) {
        const i = next++;
        if (pool[slot].dead) pool[slot] = new ComputeWorker(this.module);
        try {
          const handlers = {
            onProgress: (m) => {
              fractions[i] = m.fraction;
              report();
            },
            onPart: (_part, r, ms) => onResult?.(i, r, ms),
          };
          // A sweep plots levels: no signals to play; and it shows the progress of all its runs
          // in sum, a few times a second (www/sweep.js).
          await pool[slot].run(jobs[i], ["simulation"], handlers, { listening: false, progressMs: POOL_PROGRESS_MS });
        } catch (e) {
          if (cancelled) return;
          onError?.(i, e);
        }
        fractions[i] = 1;
        report();
      }
    };
    const promise = Promise.all(pool.map((_, slot) => drain(slot))).then(() => {
      // A Worker replaced after a crash stays for the next run.
      for (const w of pool) if (!this.workers.includes(w) && !w.dead) this.workers.push(w);
    });
    return {
      promise,
      cancel: () => {
        cancelled = true;
        pool.forEach((w) => w.terminate());
      },
    };
  }
}
