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

/** Put `params` into the page's URL (replacing the history entry; the hash is kept). */
export function writeUrl(params) {
  const url = urlFor(location, params, state.defaults);
  if (url !== null) history.replaceState(null, "", url);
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
