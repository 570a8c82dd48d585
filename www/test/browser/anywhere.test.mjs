// Where the figure may find itself, in headless Chromium against the built
// site (www/dist): the single file opened from disk with the network off and
// inside <iframe sandbox="allow-scripts">; embed.html and index.html where
// they cannot work (opaque origin, file://) saying what to do instead; a
// chart library that fails or a locale Intl rejects; a worker that dies.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { serve, DIST } from './serve.mjs';
import { openPage, stateOf, until } from './browser.mjs';
import { siteAndBrowser, collectErrors, exact } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 90_000 };
const SINGLE = 'a2c-playground.html';

const site = siteAndBrowser();

const loaded = (target, selector = 'a2c-playground') => target.waitForFunction((sel) => document.querySelector(sel)?.debugState.loaded, selector, { timeout: 30_000 });

// Runs n updates through the element's Step and waits for them.
async function stepN(target, n) {
  await target.evaluate((k) => { for (let i = 0; i < k; i++) document.querySelector('a2c-playground').step(); }, n);
  await target.waitForFunction((k) => document.querySelector('a2c-playground').debugState.metrics?.updates === k, n, { timeout: 30_000 });
  return target.evaluate(() => document.querySelector('a2c-playground').debugState);
}

// A host page at the server's origin (the test server by default) holding one sandboxed iframe.
async function hostPage(src, at = site.server) {
  const page = await site.browser.context.newPage();
  const host = `${at.url}__host.html`;
  await page.route(host, (route) => route.fulfill({
    contentType: 'text/html',
    body: `<!doctype html><title>host</title><iframe sandbox="allow-scripts" src="${src}" width="1200" height="760"></iframe>`,
  }));
  await page.goto(host);
  const frame = await (await page.waitForSelector('iframe')).contentFrame();
  return { page, frame };
}

test('the single file works from disk with the network off, with the same URL parameters as embed.html', TIMEOUT, async () => {
  const page = await site.browser.context.newPage();
  const requests = [];
  page.on('request', (req) => requests.push(req.url()));
  const problems = [];
  page.on('pageerror', (err) => problems.push(err.message));
  await site.browser.context.setOffline(true);
  try {
    await page.goto(`${pathToFileURL(`${DIST}${SINGLE}`).href}?preset=fast&seed=4&charts=reward,cartpole`);
    await loaded(page);
    const state = await stepN(page, 3);
    assert.equal(state.error, null);
    assert.equal(state.config.seed, 4);
    assert.ok(state.hidden.includes('losses') && !state.hidden.includes('reward'), 'the charts parameter applies');
    const outside = requests.filter((u) => !/^(file|data|blob):/.test(u));
    assert.deepEqual(outside, [], 'nothing but the file itself is fetched');
    // Its link is to the file itself, with every setting in the query, and replays the run there.
    const link = await page.evaluate(() => document.querySelector('a2c-playground').shareLink);
    assert.ok(link.startsWith(`${pathToFileURL(`${DIST}${SINGLE}`).href}?preset=fast&seed=4&`), link);
    const again = await site.browser.context.newPage();
    await again.goto(link);
    await loaded(again);
    assert.deepEqual(exact((await stepN(again, 3)).metrics), exact(state.metrics), 'the link replays the run bit for bit');
    await again.close();
    assert.deepEqual(problems, []);
    await mkdir(RESULTS, { recursive: true });
    await page.screenshot({ path: `${RESULTS}single-file.png`, fullPage: true });
  } finally {
    await site.browser.context.setOffline(false);
    await page.close();
  }
});

test('the single file trains inside <iframe sandbox="allow-scripts">', TIMEOUT, async () => {
  const { page, frame } = await hostPage(`${SINGLE}?preset=fast&seed=2`);
  assert.equal(await frame.evaluate(() => self.origin), 'null', 'the frame has an opaque origin');
  await loaded(frame);
  const state = await stepN(frame, 3);
  assert.equal(state.error, null);
  assert.equal(state.config.seed, 2);
  await page.close();
});

test('embed.html in a sandboxed iframe, and index.html and the example lessons from disk, say to use the single file', TIMEOUT, async () => {
  const { page, frame } = await hostPage('embed.html?preset=fast');
  const shown = await frame.waitForFunction(() => document.querySelector('.a2c-origin-problem')?.textContent, null, { timeout: 20_000 });
  assert.match(await shown.jsonValue(), /opaque origin.*allow-same-origin.*a2c-playground\.html/s);
  await page.close();
  for (const path of ['index.html', 'examples/lesson.html', 'examples/parts.html']) {
    const disk = await site.browser.context.newPage();
    await disk.goto(pathToFileURL(`${DIST}${path}`).href);
    const line = await disk.waitForFunction(() => document.querySelector('.a2c-origin-problem')?.textContent, null, { timeout: 20_000 });
    assert.match(await line.jsonValue(), /file:\/\/.*a2c-playground\.html/s, path);
    await disk.close();
  }
});

test('where the element itself loads in an opaque origin, it says so and points to the single file', TIMEOUT, async () => {
  // A server that allows any origin lets the module load into the sandbox; the worker still cannot start.
  const open = await serve(undefined, { headers: { 'access-control-allow-origin': '*' } });
  try {
    const { page, frame } = await hostPage('embed.html?preset=fast', open);
    await frame.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.error, null, { timeout: 20_000 });
    const shown = await frame.evaluate(() => document.querySelector('a2c-playground').shadowRoot.querySelector('.error').textContent);
    assert.match(shown, /opaque origin.*a2c-playground\.html/s);
    await page.close();
  } finally {
    await open.close();
  }
});

test('under a locale Intl rejects (navigator.language "C") the charts still draw', TIMEOUT, async () => {
  const page = await site.browser.context.newPage();
  await page.addInitScript(() => Object.defineProperty(Navigator.prototype, 'language', { get: () => 'C' }));
  const problems = [];
  page.on('pageerror', (err) => problems.push(err.message));
  await page.goto(site.server.url);
  await loaded(page);
  assert.equal(await page.evaluate(() => navigator.language), 'C');
  await stepN(page, 5);
  await until(page, (s) => s.chartPoints.losses > 0, 10_000, 'expected the losses chart to plot');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a chart library that fails to load costs the charts only: one line each, and training goes on', TIMEOUT, async () => {
  const page = await site.browser.context.newPage();
  await page.route('**/assets/charts-*.js', (route) => route.fulfill({ contentType: 'text/javascript', body: "throw new RangeError('invalid language tag: C');" }));
  await page.goto(site.server.url);
  await loaded(page);
  await page.evaluate(() => document.querySelector('a2c-playground').play());
  const state = await until(page, (s) => s.episodes >= 5 && s.cartpole, 30_000, 'expected training and the cart to go on');
  assert.equal(state.error, null);
  assert.equal(state.chartPoints.reward, 0);
  const lines = await page.evaluate(() => [...document.querySelector('a2c-playground').shadowRoot.querySelectorAll('[data-chart] .fallback')].map((p) => p.textContent));
  assert.ok(lines.length >= 5, `a line in each chart's place: ${lines.length}`);
  assert.match(lines[0], /cannot be shown in this browser \(invalid language tag: C\); training goes on/);
  await mkdir(RESULTS, { recursive: true });
  await page.screenshot({ path: `${RESULTS}charts-failed.png`, fullPage: true });
  await page.close();
});

test('a worker that dies: the figure says so and offers Restart, fires a2c-error, and the other figure carries on', TIMEOUT, async () => {
  const { page } = await openPage(site.browser.context, `${site.server.url}embed.html?preset=fast&seed=1&controls=minimal&charts=reward`, { init: collectErrors });
  await loaded(page);
  await page.evaluate(() => {
    const other = document.createElement('a2c-playground');
    other.id = 'other';
    other.setAttribute('charts', 'reward');
    other.setAttribute('controls', 'minimal');
    document.body.prepend(other);
  });
  await loaded(page, '#other');
  const first = 'a2c-playground:not(#other)';
  await page.evaluate((sel) => { document.querySelector('#other').play(); document.querySelector(sel).play(); }, first);
  await until(page, (s) => s.metrics.global_step > 0, 20_000, 'expected the figure to train', first);
  await page.evaluate((sel) => document.querySelector(sel).debugCrashWorker(), first);
  await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 10_000 });
  const message = (await page.evaluate(() => window.a2cErrors))[0];
  assert.match(message, /training worker stopped.*crash a test asked for/);
  const crashed = await until(page, (s) => s.error !== null && !s.running, 5_000, 'expected the figure to show the failure', first);
  assert.equal(crashed.error, message);
  const box = page.locator(`${first} >> .error`);
  assert.match(await box.textContent(), /stopped/);
  // The other figure trains on.
  const before = (await stateOf(page, '#other')).metrics.global_step;
  await until(page, (s) => s.metrics.global_step > before + 5000 && s.error === null, 20_000, 'expected the other figure to carry on', '#other');
  await page.locator(`${first} >> button[data-ref="restart"]`).click();
  await until(page, (s) => s.loaded && s.error === null && s.config !== null, 20_000, 'expected a fresh worker and run', first);
  await page.evaluate((sel) => document.querySelector(sel).play(), first);
  await until(page, (s) => s.metrics.global_step > 0 && s.running, 20_000, 'expected the restarted figure to train', first);
  assert.equal(await box.isVisible(), false, 'the error is gone');
  await page.close();
});
