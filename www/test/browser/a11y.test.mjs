// Accessibility in headless Chromium against the built site (www/dist): an
// axe-core audit of the playground, the embed page and the example lesson in
// light and dark, at desktop and phone size, and the figure worked from the
// keyboard alone (and by touch-sized buttons) with its charts' text
// alternatives. Each audit's counts by impact go to
// www/test-results/axe.json; serious and critical ones fail the test.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile, mkdir } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { serve } from './serve.mjs';
import { launch, openPage, stateOf, until, LOAD_TIMEOUT_MS } from './browser.mjs';

const TIMEOUT = { timeout: 180_000 };
const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const AXE = await readFile(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const PAGES = ['index.html', 'embed.html?preset=seed&seed=1', 'examples/lesson.html', 'examples/parts.html'];
const SIZES = { desktop: { width: 1280, height: 900 }, phone: { width: 390, height: 844 } };
const FAILING = ['serious', 'critical'];

let server;
const counts = {};

before(async () => {
  server = await serve();
});

after(async () => {
  await server?.close();
  await mkdir(RESULTS, { recursive: true });
  await writeFile(`${RESULTS}axe.json`, `${JSON.stringify(counts, null, 2)}\n`);
});

// Every figure on the page (every playground, every run of parts) has loaded and made its first run.
async function loaded(page) {
  await page.waitForFunction(() => {
    const all = [...document.querySelectorAll('a2c-playground, a2c-run')];
    return all.length > 0 && all.every((el) => (el.debugState ?? el).config);
  }, null, { timeout: LOAD_TIMEOUT_MS });
}

// Runs axe on the page (it looks into open shadow roots); returns the
// violations as "impact rule: target" lines, and records the counts.
async function audit(page, key) {
  if (!(await page.evaluate(() => 'axe' in window))) await page.addScriptTag({ content: AXE });
  const violations = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
    .map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.map((n) => n.target.join(' ')), summary: v.nodes[0]?.failureSummary })));
  counts[key] = Object.fromEntries(['minor', 'moderate', 'serious', 'critical'].map((impact) => [impact, violations.filter((v) => v.impact === impact).reduce((s, v) => s + v.nodes.length, 0)]));
  return violations.filter((v) => FAILING.includes(v.impact)).map((v) => `${v.impact} ${v.id}: ${v.nodes.join(', ')}\n  ${v.summary}`);
}

// The end-of-episode markers show for a moment only; copies of both stand
// beside the readouts of every cart shown while the page is audited, so
// their colours are checked.
function showMarkers(page) {
  return page.evaluate(() => {
    for (const el of document.querySelectorAll('a2c-playground, a2c-figure')) {
      const line = el.shadowRoot.querySelector('.env-line');
      line?.insertAdjacentHTML('beforeend', '<span class="marker fell">pole fell (return 20)</span><span class="marker time">time limit (return 500)</span>');
    }
  });
}

for (const scheme of ['light', 'dark']) {
  for (const [size, viewport] of Object.entries(SIZES)) {
    test(`axe: no serious or critical violations, ${scheme}, ${size}`, TIMEOUT, async () => {
      const browser = await launch({ ...viewport, colorScheme: scheme });
      try {
        const found = [];
        for (const path of PAGES) {
          const { page, problems } = await openPage(browser.context, server.url + path);
          await loaded(page);
          await showMarkers(page);
          found.push(...(await audit(page, `${path} ${scheme} ${size}`)).map((v) => `${path}: ${v}`));
          if (path === 'index.html') {
            // What a run shows beyond the first view: the push buttons and a chart's table.
            await page.locator('a2c-playground button[data-ref="step"]').click();
            await page.locator('a2c-playground button[data-ref="watch"]').click();
            await until(page, (s) => s.policy === 'watch', 5_000, 'expected the policy to be watched');
            await page.locator('a2c-playground [data-panel="reward"] .table-toggle').click();
            found.push(...(await audit(page, `${path} (watching, table open) ${scheme} ${size}`)).map((v) => `${path} watching: ${v}`));
            await page.screenshot({ path: `${RESULTS}a11y-${scheme}-${size}.png`, fullPage: true });
          }
          assert.deepEqual(problems, []);
          await page.close();
        }
        assert.deepEqual(found, []);
      } finally {
        await browser.close();
      }
    });
  }
}

test('the figure from the keyboard alone: train, watch and poke, play yourself; charts as text', TIMEOUT, async () => {
  const browser = await launch({ width: 1280, height: 1600 });
  try {
    const { page, problems } = await openPage(browser.context, server.url);
    await loaded(page);
    const active = () => page.evaluate(() => {
      const el = document.querySelector('a2c-playground').shadowRoot.activeElement;
      return el && { ref: el.dataset.ref ?? el.className, outline: getComputedStyle(el).outlineStyle };
    });
    await page.evaluate(() => {
      const el = document.querySelector('a2c-playground');
      const send = el.worker.postMessage.bind(el.worker);
      window.sent = [];
      el.worker.postMessage = (m, t) => { window.sent.push(m); send(m, t); };
    });
    const sent = (type) => page.evaluate((t) => window.sent.filter((m) => m.type === t), type);

    // The first Tab reaches Train, with a visible focus ring; Enter trains.
    await page.keyboard.press('Tab');
    assert.deepEqual(await active(), { ref: 'train', outline: 'solid' });
    await page.keyboard.press('Enter');
    await until(page, (s) => s.running && s.episodesPlotted > 0, 10_000, 'expected Enter on Train to train');
    await page.keyboard.press('Enter');
    await until(page, (s) => !s.running, 5_000, 'expected Enter on Pause to pause');

    // Watch: the push buttons appear; arrows on them, and on the pole, poke it.
    await page.locator('a2c-playground button[data-ref="watch"]').focus();
    await page.keyboard.press('Enter');
    await until(page, (s) => s.policy === 'watch', 5_000, 'expected the policy to be watched');
    await page.locator('a2c-playground button[data-ref="pushLeft"]').focus();
    await page.keyboard.press('Enter');
    await page.keyboard.press('ArrowRight');
    await page.locator('a2c-playground canvas.cartpole').focus();
    await page.keyboard.press('ArrowLeft');
    assert.deepEqual((await sent('poke')).map((m) => m.direction), [-1, 1, -1]);

    // Play yourself: arrows push while held, also once focus has moved on
    // to another control of the figure; leaving the figure lets go.
    await page.locator('a2c-playground button[data-ref="playYourself"]').focus();
    await page.keyboard.press('Enter');
    await until(page, (s) => s.policy === 'play', 5_000, 'expected play mode');
    assert.equal((await active()).ref, 'cartpole');
    await page.keyboard.down('ArrowRight');
    await page.keyboard.up('ArrowRight');
    await page.keyboard.press('Tab');
    assert.equal((await active()).ref, 'watch');
    await page.keyboard.down('ArrowLeft');
    await page.locator('.foot a').focus();
    await page.keyboard.up('ArrowLeft');
    await page.locator('a2c-playground button[data-ref="pushRight"]').focus();
    await page.keyboard.down(' ');
    await page.keyboard.up(' ');
    const box = await page.locator('a2c-playground button[data-ref="pushLeft"]').boundingBox();
    assert.ok(box.height >= 44, `a push button is ${box.height} px high, too small for a finger`);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.up();
    assert.deepEqual((await sent('key')).map((m) => m.action), [1, null, 0, null, 1, null, 0, null]);

    // Each chart has a one-line summary of its latest values and a table of them.
    const reward = page.locator('a2c-playground [data-panel="reward"]');
    // The summary follows the chart, which redraws a few times a second.
    await reward.locator('.chart-text p', { hasText: /^Episode reward at / }).waitFor({ timeout: 20_000 });
    assert.match(await reward.locator('.chart-text p').textContent(), /^Episode reward at [\d.k]+ env steps: episode [\d.]+, 100-episode mean [\d.]+ \(\d+ points\)\.$/);
    await reward.locator('.table-toggle').click();
    const cells = await reward.locator('table.values tbody tr').first().locator('td').allTextContents();
    assert.equal(cells.length, 3);
    assert.ok(cells.every((c) => /^[\d.k]+$/.test(c)), `cells: ${cells}`);
    const state = await stateOf(page);
    assert.equal(await reward.locator('table.values tbody tr').count(), Math.min(10, state.episodesPlotted));
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});
