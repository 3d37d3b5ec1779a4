// The parameters in the page's URL: the query holds the parameters that differ from the defaults
// (params.js toQuery/fromQuery), the hash the selected tab. writeUrl keeps the URL in step with the
// form; readUrl reads a link's parameters at start. urlFor and paramsOfLink are the pure parts.

import { validate } from "./wasm.js";
import * as P from "./params.js";
import { messageOf } from "./protocol.js";
import { state } from "./state.js";

/**
 * The URL (path, query, hash) of `location` with the query of `params`, or null if it is already
 * that one.
 */
export function urlFor({ pathname, search, hash }, params, defaults) {
  const q = P.toQuery(params, defaults);
  const url = `${pathname}${q ? `?${q}` : ""}${hash}`;
  return url === `${pathname}${search}${hash}` ? null : url;
}

// A live slider reruns about ten times a second, and history.replaceState takes a few ms each time
// in Chromium (which also warns of, and then throttles, more than about 200 in 10 s). The URL of
// such runs is written at most every THROTTLE_MS, the last one when the interval is over or when
// flushUrl() is called (the end of a run): the URL never stays behind the form.
const THROTTLE_MS = 300;
let lastWrite = -Infinity;
let pending = null; // the parameters of a throttled write not yet made
let trailing = 0;

/**
 * Put `params` into the page's URL (replacing the history entry; the hash is kept). With
 * `throttle` (live runs), a write soon after the last one is made later (see above).
 */
export function writeUrl(params, { throttle = false } = {}) {
  const wait = lastWrite + THROTTLE_MS - performance.now();
  if (throttle && wait > 0) {
    pending = params;
    trailing ||= setTimeout(flushUrl, wait);
    return;
  }
  pending = null;
  clearTimeout(trailing);
  trailing = 0;
  const url = urlFor(location, params, state.defaults);
  if (url === null) return;
  history.replaceState(null, "", url);
  lastWrite = performance.now();
}

/** Make the throttled write that is waiting, if any, now. */
export function flushUrl() {
  if (pending) writeUrl(pending);
  trailing = 0;
}

/**
 * The parameters of query string `search` on top of `defaults`: {params} (a copy of the defaults if
 * there is no query) or {error}. `check` (wasm validate) throws for parameters out of range.
 */
export function paramsOfLink(search, defaults, check = validate) {
  if (!search) return { params: structuredClone(defaults) };
  const r = P.fromQuery(search, defaults);
  if (r.error) return { error: r.error };
  try {
    check(r.params);
  } catch (e) {
    return { error: messageOf(e) };
  }
  return r;
}

/** The parameters of the page's URL: {params} (the defaults if none) or {error} (the page then shows the defaults). */
export const readUrl = () => paramsOfLink(location.search, state.defaults);
