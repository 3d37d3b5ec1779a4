// Two tiny DOM helpers shared by the page's modules.

export const $ = (id) => document.getElementById(id);

/**
 * Set `node`'s text to `text` only if it differs: a write, even of the same text, makes the page
 * lay out again (a run's progress and a rerun's tables write many a second).
 */
export function setText(node, text) {
  if (node.textContent !== text) node.textContent = text;
}

/** el("p", {className: "x"}, "text", child, …): a new element with properties and children. */
export function el(tag, props = {}, ...children) {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children.filter((c) => c !== null && c !== undefined));
  return node;
}

/** A symbol like "K_p" as K<sub>p</sub> in a <var>. */
export function symbolNode(symbol) {
  const [base, sub] = symbol.split("_");
  return el("span", { className: "sym" }, el("var", {}, base), sub ? el("sub", {}, sub) : null);
}
