// The parts: <a2c-run> and <a2c-figure>. Two figures of one run follow that
// one run in its one worker; a figure without `run` trains alone; minimal
// controls are Train/Pause and Reset and nothing else; a run pauses only
// when none of its figures is seen; each figure is compact.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { siteAndBrowser, collectErrors } from './site.mjs';
import { openPage, stateOf, until } from './browser.mjs';

const TIMEOUT = { timeout: 120_000 };
const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const site = siteAndBrowser({ width: 700, height: 900 });

// A page of the site's own origin holding `body`, with the element's module;
// new Worker is counted in window.workers, a2c-error collected in window.a2cErrors.
async function partsPage(body) {
  const url = `${site.server.url}parts-${Math.random().toString(36).slice(2)}.html`;
  const html = `<!doctype html><html lang="en"><head><meta charset="utf-8"><script type="module" src="./a2c-playground.js"></script>
<style>body { margin: 0; } .spacer { height: 3000px; }</style></head><body>${body}</body></html>`;
  await site.browser.context.route(url, (route) => route.fulfill({ contentType: 'text/html', body: html }));
  const opened = await openPage(site.browser.context, url, {
    init: () => {
      window.workers = 0;
      const Real = window.Worker;
      window.Worker = class extends Real {
        constructor(...args) {
          super(...args);
          window.workers += 1;
        }
      };
      window.a2cErrors = [];
      document.addEventListener('a2c-error', (e) => window.a2cErrors.push(e.detail));
    },
  });
  return opened;
}

const steps = (s) => s.metrics?.global_step ?? 0;

test('two figures of one run follow that run, through its one worker', TIMEOUT, async () => {
  const { page, problems } = await partsPage(`
    <a2c-run id="r" preset="fast" seed="4" controls="minimal"></a2c-run>
    <a2c-figure id="a" run="r" show="reward"></a2c-figure>
    <a2c-figure id="b" run="r" show="cartpole"></a2c-figure>`);
  await page.waitForFunction(() => document.querySelector('#r').config !== null, null, { timeout: 30_000 });
  await page.evaluate(() => document.querySelector('#r').play());
  const a = await until(page, (s) => s.chartPoints.reward > 5, 30_000, 'expected the reward figure to plot episodes', '#a');
  const b = await until(page, (s) => s.cartDrawn !== null && steps(s) > 0, 30_000, 'expected the cart figure to draw', '#b');
  assert.equal(a.view, 'reward');
  // Both read the one run: the same metrics object, the run's own.
  assert.ok(await page.evaluate(() => {
    const run = document.querySelector('#r');
    return document.querySelector('#a').metrics === run.metrics && document.querySelector('#b').metrics === run.metrics;
  }));
  assert.ok(steps(b) > 0);
  assert.equal(await page.evaluate(() => window.workers), 1, 'one worker for the run and its two figures');
  // Pause from the run: both figures stop with it.
  await page.evaluate(() => document.querySelector('#r').pause());
  await until(page, (s) => !s.running, 5_000, 'expected the run to pause', '#a');
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a figure without run trains a run of its own, from its own attributes', TIMEOUT, async () => {
  const { page, problems } = await partsPage('<a2c-figure id="solo" show="reward" preset="fast" seed="7" n_envs="4" autoplay></a2c-figure>');
  const s = await until(page, (st) => st?.chartPoints.reward > 0 && st.running, 30_000, 'expected the figure to train by itself', '#solo');
  assert.ok(steps(s) > 0);
  const config = await page.evaluate(() => document.querySelector('#solo').config);
  assert.equal(config.seed, 7);
  assert.equal(config.n_envs, 4);
  assert.equal(await page.evaluate(() => window.workers), 1);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a figure naming no view or no run, or setting what its run sets, says so and fires a2c-error', TIMEOUT, async () => {
  const { page } = await partsPage(`<a2c-figure show="rewards"></a2c-figure><a2c-figure run="nope" show="reward"></a2c-figure>
    <a2c-run id="r"></a2c-run><a2c-figure run="r" show="reward" preset="seed" n_envs="4"></a2c-figure>`);
  await page.waitForFunction(() => window.a2cErrors.length === 3, null, { timeout: 10_000 });
  const errors = await page.evaluate(() => window.a2cErrors);
  assert.match(errors[0], /^show must be one of cartpole, reward, .*got "rewards"$/);
  assert.match(errors[1], /^run="nope": no <a2c-run id="nope"> on this page$/);
  assert.equal(errors[2], 'run="r": this figure shows <a2c-run id="r">\'s run, which its own attributes set; preset, n_envs on the figure would be ignored: put them on <a2c-run id="r">');
  assert.equal(await page.locator('a2c-figure >> .error').first().isVisible(), true);
  await page.close();
});

// The controls a user can reach in `selector`'s shadow roots, but the
// disclosures ("What am I seeing?", a panel's summary).
function controlsIn(page, selector) {
  return page.evaluate((sel) => {
    const found = [];
    const visit = (root) => {
      for (const el of root.querySelectorAll('button, input, select, textarea')) {
        if (el.getClientRects().length > 0) found.push(el.dataset.ref || el.name || el.className || el.localName);
      }
      for (const el of root.querySelectorAll('*')) if (el.shadowRoot) visit(el.shadowRoot);
    };
    for (const el of document.querySelectorAll(sel)) visit(el.shadowRoot);
    return found;
  }, selector);
}

test('controls="minimal" is Train/Pause and Reset, nothing else: the playground, a run\'s bar, a figure', TIMEOUT, async () => {
  const { page } = await partsPage(`
    <a2c-playground id="p" preset="entropy-collapse" seed="1" controls="minimal" compare="remedy"></a2c-playground>
    <a2c-run id="r" preset="fast" controls="minimal"></a2c-run>
    <a2c-figure id="c" run="r" show="controls" controls="minimal"></a2c-figure>
    <a2c-figure id="m" run="r" show="maps" controls="minimal"></a2c-figure>
    <a2c-figure id="k" run="r" show="cartpole" controls="minimal"></a2c-figure>`);
  await page.waitForFunction(() => document.querySelector('#p').debugState.config && document.querySelector('#r').config, null, { timeout: 30_000 });
  // The note with its remedy button is there (entropy-collapse has one), but not its button.
  assert.notEqual((await stateOf(page, '#p')).note, null);
  assert.deepEqual(await controlsIn(page, '#p'), ['train', 'reset']);
  assert.deepEqual(await controlsIn(page, '#r'), ['train', 'reset']);
  assert.deepEqual(await controlsIn(page, '#c'), ['train', 'reset']);
  assert.deepEqual(await controlsIn(page, '#m'), []);
  assert.deepEqual(await controlsIn(page, '#k'), []);
  // The bar's Train is Pause while training.
  await page.locator('#r >> button[data-ref="train"]').click();
  await page.waitForFunction(() => document.querySelector('#c').shadowRoot.querySelector('[data-ref="train"]').textContent === 'Pause', null, { timeout: 20_000 });
  await page.close();
});

test('a run pauses only when none of its figures is seen', TIMEOUT, async () => {
  const { page } = await partsPage(`
    <a2c-run id="r" preset="fast" seed="2" autoplay></a2c-run>
    <a2c-figure id="a" run="r" show="reward"></a2c-figure>
    <div class="spacer"></div>
    <a2c-figure id="b" run="r" show="losses"></a2c-figure>`);
  await until(page, (s) => steps(s) > 0 && !s.suspended, 30_000, 'expected the run to train', '#a');
  // One figure off screen: the other is seen, so the run trains on.
  assert.equal((await stateOf(page, '#b')).onScreen, false);
  const from = steps(await stateOf(page, '#a'));
  await until(page, (s) => steps(s) > from + 2000 && !s.suspended, 20_000, 'expected training with one figure seen', '#a');
  // Scrolled to the other: still seen, still training.
  await page.evaluate(() => document.querySelector('#b').scrollIntoView());
  await until(page, (s) => s.onScreen && !s.suspended, 10_000, 'expected the second figure to keep the run going', '#b');
  // Neither seen: the run pauses.
  await page.evaluate(() => { document.querySelector('#a').hidden = true; document.querySelector('#b').hidden = true; });
  await until(page, (s) => s.suspended, 10_000, 'expected the run to pause with no figure seen', '#a');
  await page.waitForTimeout(500);
  const paused = steps(await stateOf(page, '#a'));
  await page.waitForTimeout(1500);
  assert.equal(steps(await stateOf(page, '#a')), paused, 'no training while no figure is seen');
  await page.evaluate(() => { document.querySelector('#b').hidden = false; });
  await until(page, (s) => !s.suspended && steps(s) > paused, 10_000, 'expected the run to resume when a figure is seen again', '#a');
  await page.close();
});

test('each figure is compact at 700 px wide: a chart at most 360 px tall, the cart at most 320 px', TIMEOUT, async () => {
  const views = ['cartpole', 'reward', 'losses', 'entropy', 'entropy-coef', 'value', 'grad-norms', 'pg-variance', 'speed', 'scatter', 'inside', 'maps', 'seeds', 'note', 'controls'];
  const { page, problems } = await partsPage(`<div style="width: 700px">
    <a2c-run id="r" preset="coupling-instability" seed="1"></a2c-run>
    ${views.map((v) => `<a2c-figure run="r" show="${v}"></a2c-figure>`).join('\n')}</div>`);
  await page.waitForFunction(() => document.querySelector('#r').config !== null, null, { timeout: 30_000 });
  await page.evaluate(() => document.querySelector('#r').step());
  await page.waitForFunction(() => document.querySelector('#r').metrics?.updates >= 1, null, { timeout: 20_000 });
  await page.waitForTimeout(1000);
  const heights = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('a2c-figure')].map((f) => [f.getAttribute('show'), Math.round(f.getBoundingClientRect().height)])));
  await mkdir(RESULTS, { recursive: true });
  for (const view of views) await page.locator(`a2c-figure[show="${view}"]`).screenshot({ path: `${RESULTS}parts-${view}.png` });
  const tooTall = Object.entries(heights).filter(([view, h]) => h > (view === 'cartpole' ? 320 : 360));
  assert.deepEqual(tooTall, [], `heights at 700 px: ${JSON.stringify(heights)}`);
  assert.deepEqual(problems, []);
  await page.close();
});
