// The Worker of bench-page.mjs's stage table: the default run in this Worker's own wasm instance (one
// thread), `repeat` times, each with a new Workspace (cold caches); posts the runs' `timings_s`.
import init, { Workspace, defaults } from "../www/pkg/rollnoise.js";

self.onmessage = async ({ data: repeat }) => {
  try {
    await init();
    const p = defaults();
    const runs = [];
    for (let i = 0; i < repeat; i++) {
      const ws = new Workspace();
      runs.push(ws.simulate(p, null, false).timings_s);
      ws.free();
    }
    self.postMessage({ runs });
  } catch (e) {
    self.postMessage({ error: String(e?.message ?? e) });
  }
};
