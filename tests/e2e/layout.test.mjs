// End-to-end test of the page's layouts: on a phone (390×844) the results come first, above the
// form, with links between the two and the header's subtitle kept; a laptop at 150 % zoom (1280 px
// wide, 853 CSS px) keeps the two columns, and its chart text is 1.5 times as many screen pixels;
// the projector toggle makes the page's and the charts' text larger, and is kept for the next
// visit; an empty chart says "Computing" while the first run goes.
// It saves the phone layout to target/phone.png (docs/phone.png is made from it).

import { test } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { open, settled, runs, showTab, TARGET } from "./helpers.mjs";
import { TABS } from "../../www/story.js";

const box = (page, selector) =>
  page.evaluate((s) => {
    const r = document.querySelector(s).getBoundingClientRect();
    return { top: r.top + window.scrollY, left: r.left, width: r.width, height: r.height, visible: r.width > 0 && r.height > 0 };
  }, selector);

test("on a phone the results come first, the form below, with links between them", async () => {
  const b = await open({ width: 390, height: 844 });
  try {
    const { page } = b;
    await page.goto(`${b.server.url}?simulation.duration_s=0.1`);
    // While the first automatic run goes, an empty chart says so (not "press Run").
    await page.waitForFunction(() => ["running", "done"].includes(window.rollnoise?.state?.status), null, { timeout: 60_000, polling: 20 });
    const during = await page.evaluate(() => ({
      status: window.rollnoise.state.status,
      text: [...document.querySelectorAll(".plot .empty")].find((p) => p.checkVisibility())?.innerText ?? null,
    }));
    if (during.status === "running") assert.match(during.text ?? "", /^Computing/, JSON.stringify(during));
    const s = await settled(page);
    assert.equal(s.status, "done", `${s.stage} ${s.error}`);

    const headline = await box(page, "#headline");
    const form = await box(page, "#params");
    const tabs = await box(page, "#tabs");
    assert.ok(headline.top < form.top && tabs.top < form.top, `results above the form: ${JSON.stringify({ headline, form, tabs })}`);
    assert.ok(headline.top < 844 * 0.25, `the headline starts in the first quarter of the screen (${headline.top} px)`);
    assert.ok(headline.left >= 0 && headline.width <= 390, "the headline fits the width");
    assert.equal(await page.evaluate(() => document.documentElement.scrollWidth <= 390), true, "no sideways scrolling");
    assert.equal((await box(page, "header p")).visible, true, "the header keeps its subtitle");

    // The link to the form reaches it, and the one back reaches the results.
    await page.click(".results a.jump");
    await page.waitForFunction(() => Math.abs(document.getElementById("params-title").getBoundingClientRect().top) < 120, null, { timeout: 5000 });
    await page.click(".runbar a.jump");
    await page.waitForFunction(() => Math.abs(document.getElementById("headline").getBoundingClientRect().top) < 120, null, { timeout: 5000 });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: join(TARGET, "phone.png") });

    // No tab makes the page scroll sideways (a wide table scrolls in its own box), also with the
    // baseline's extra columns.
    for (const baseline of [false, true]) {
      if (baseline) {
        await page.click("#pin-baseline");
        await page.fill("#f-support-pad_stiffness_n_m", "200");
        await runs(page, () => page.click("#run"));
      }
      for (const tab of TABS.map((t) => t.id)) {
        await showTab(page, tab);
        const width = await page.evaluate(() => document.documentElement.scrollWidth);
        assert.ok(width <= 390, `${tab}${baseline ? " with a baseline" : ""}: the page is ${width} px wide`);
      }
    }
    assert.deepEqual(b.problems, []);
  } finally {
    await b.close();
  }
});

/** The chart text size (CSS px) of the track receptance chart, as drawn. */
const chartFont = (page) => page.evaluate(() => window.rollnoise.views.find((v) => v.id === "receptance").info.font_css_px);

test("chart text follows the page: at 100 % zoom 15 px, in projector mode 20 px, kept for the next visit", async () => {
  const b = await open({ width: 1280, height: 720 });
  try {
    const { page } = b;
    await page.goto(`${b.server.url}?simulation.duration_s=0.1`);
    const s = await settled(page);
    assert.equal(s.status, "done", `${s.stage} ${s.error}`);
    assert.equal(await chartFont(page), 15, "the page's 15 px");
    assert.equal(await page.getAttribute("#projector", "aria-pressed"), "false");
    await page.click("#projector");
    await settled(page);
    assert.equal(await page.getAttribute("#projector", "aria-pressed"), "true");
    assert.equal(await chartFont(page), 20, "projector mode: 20 px");
    const sizes = await page.evaluate(() => ({ root: getComputedStyle(document.documentElement).fontSize, form: getComputedStyle(document.getElementById("params")).fontSize }));
    assert.deepEqual(sizes, { root: "20px", form: "18.6px" }, "the page's text grows too");
    await page.reload();
    await settled(page);
    assert.equal(await page.getAttribute("#projector", "aria-pressed"), "true", "kept for the next visit");
    assert.equal(await chartFont(page), 20);
    await page.click("#projector");
    await settled(page);
    assert.equal(await chartFont(page), 15, "off again");
    assert.deepEqual(b.problems, []);
  } finally {
    await b.close();
  }
});

test("a laptop at 150 % zoom keeps the form beside the results, its chart text grows with the zoom; the jump links are hidden", async () => {
  const b = await open({ width: 853, height: 480, scale: 1.5 });
  try {
    const { page } = b;
    await page.goto(`${b.server.url}?simulation.duration_s=0.1`);
    const s = await settled(page);
    assert.equal(s.status, "done", `${s.stage} ${s.error}`);
    const headline = await box(page, "#headline");
    const form = await box(page, "#params");
    assert.ok(form.left < headline.left && Math.abs(form.top - headline.top) < 80, `two columns: ${JSON.stringify({ headline, form })}`);
    assert.equal((await box(page, ".results a.jump")).visible, false);
    // 15 CSS px at devicePixelRatio 1.5: 22.5 screen pixels against 15 at 100 % zoom.
    const font = await chartFont(page);
    assert.ok(font * 1.5 >= 1.4 * 15, `the chart text grows with the zoom: ${font} CSS px at 1.5 device px each`);
    assert.deepEqual(b.problems, []);
  } finally {
    await b.close();
  }
});
