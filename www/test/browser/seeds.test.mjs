// "Run N seeds" in headless Chromium against the built site (www/dist): the
// seeds attribute and its hash key, one worker per seed, the bands and the
// summary, and each seed's run the same as the element's own run of it.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { siteAndBrowser, collectErrors, exact } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 60_000 };
// Small, so three seeds train in a few seconds on a busy machine, but each
// seed finishes the 100 episodes its window mean needs.
const BUDGET = 16000;

const site = siteAndBrowser();

async function open(url, context = site.browser.context) {
  const opened = await openPage(context, url, { init: collectErrors });
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.metrics, null, { timeout: 20_000 });
  return opened;
}

test('seeds="3" trains three seeds, draws their bands and summary, each the same run as the element trains alone', TIMEOUT, async () => {
  const { page, problems } = await open(site.server.url);
  await page.evaluate(() => document.querySelector('a2c-playground').setAttribute('seeds', '3'));
  await until(page, (s) => s.seeds.count === 3, 5_000, 'expected the seeds attribute to be taken');
  assert.match(await page.evaluate(() => location.hash), /(^#|&)seeds=3(&|$)/, 'the hash keeps the seeds');
  assert.equal(await page.locator('a2c-playground button[data-ref="seedsRun"]').textContent(), 'Run 3 seeds');

  const seed = await page.evaluate(() => document.querySelector('a2c-playground').config.seed);
  const runs = await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
  assert.deepEqual(runs.map((r) => r.seed), [seed, seed + 1, seed + 2], 'one entry per seed, in seed order');
  for (const r of runs) assert.ok(r.metrics.global_step >= BUDGET && r.metrics.global_step < BUDGET + 1000, `seed ${r.seed} trained its budget (${r.metrics.global_step})`);
  assert.notDeepEqual(exact(runs[0].metrics), exact(runs[1].metrics), 'different seeds are different runs');

  const state = await until(page, (s) => s.seeds.done && s.seeds.bandPoints > 0, 5_000, 'expected the bands drawn');
  assert.equal(await page.locator('a2c-playground [data-ref="seedsBudget"]').inputValue(), String(BUDGET), 'the budget shown is the one run');
  assert.equal(state.seeds.seedLines, 3, 'a thin line per seed');
  assert.match(state.seeds.summary, /(No seed of 3 reached|\d of 3 seeds reached) a 100-episode mean of 475/);
  assert.equal(state.metrics.global_step, 0, 'the element\'s own run did not move');

  // The element's own run at the first seed, one update at a time, to the same step.
  const updates = runs[0].metrics.updates;
  await page.evaluate((n) => {
    const el = document.querySelector('a2c-playground');
    for (let i = 0; i < n; i++) el.step();
  }, updates);
  const alone = await until(page, (s) => s.metrics.updates === updates, 20_000, `expected ${updates} single updates`);
  assert.deepEqual(exact(alone.metrics), exact(runs[0].metrics), 'the same seed alone gives the same metrics, bit for bit');

  // A wrong count is refused, saying what is accepted, and the count stays.
  await page.evaluate(() => document.querySelector('a2c-playground').setAttribute('seeds', '17'));
  await page.waitForFunction(() => window.a2cErrors.length > 0);
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), ['seeds: expected how many seeds to run, a whole number from 1 to 16, got "17"']);
  assert.equal((await stateOf(page)).seeds.count, 3);

  // Typed into the panel's fields, a wrong count or budget is said beside them at once.
  const field = (ref) => page.locator(`a2c-playground [data-ref="${ref}"]`);
  for (const text of ['-1', 'abc', '1e12']) {
    await field('seedsBudget').fill(text);
    await field('seedsBudget').press('Enter');
    assert.equal(await field('seedsErr').textContent(), `env steps per seed: expected how many each seed trains, a whole number from 1,000 to 10,000,000, got "${text}"`);
  }
  await field('seedsBudget').fill(String(BUDGET));
  await field('seedsBudget').press('Enter');
  assert.equal(await field('seedsErr').textContent(), '');
  await field('seedsCount').fill('99');
  await field('seedsCount').press('Enter');
  assert.equal(await field('seedsErr').textContent(), 'seeds: expected how many seeds to run, a whole number from 1 to 16, got "99"');
  assert.equal((await stateOf(page)).seeds.count, 3, 'the count stays');

  await mkdir(RESULTS, { recursive: true });
  await page.locator('a2c-playground [data-panel="seeds"]').screenshot({ path: `${RESULTS}seeds-desktop.png` });
  await page.screenshot({ path: `${RESULTS}seeds-page.png`, fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('a link with seeds=2 sets the count; the panel on a phone in the dark', TIMEOUT, async () => {
  const phone = await launch({ width: 390, height: 844, colorScheme: 'dark' });
  try {
    const { page: first } = await open(site.server.url);
    await first.evaluate(() => document.querySelector('a2c-playground').setAttribute('seeds', '2'));
    await until(first, (s) => s.seeds.count === 2, 5_000, 'expected the seeds attribute to be taken');
    const link = await first.evaluate(() => document.querySelector('a2c-playground').shareLink);
    await first.close();
    const { page, problems } = await open(link, phone.context);
    assert.equal((await stateOf(page)).seeds.count, 2, 'the link brings the count');
    await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
    await until(page, (s) => s.seeds.done && s.seeds.bandPoints > 0, 5_000, 'expected the bands drawn');
    await mkdir(RESULTS, { recursive: true });
    await page.locator('a2c-playground [data-panel="seeds"]').screenshot({ path: `${RESULTS}seeds-phone-dark.png` });
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await phone.close();
  }
});
