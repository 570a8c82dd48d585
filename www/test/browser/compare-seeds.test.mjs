// Two settings side by side over seeds in headless Chromium against the built
// site (www/dist): the compare attribute's values and its hash key, a band set
// and a summary line per setting, and each setting's seeds the same runs as
// the element trains of that setting alone.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { siteAndBrowser, collectErrors, exact } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 120_000 };
// Small, so four runs train in a few seconds on a busy machine.
const BUDGET = 3000;

const site = siteAndBrowser();

async function open(url, context = site.browser.context) {
  const opened = await openPage(context, url, { init: collectErrors });
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.metrics, null, { timeout: 20_000 });
  return opened;
}

function shadow(page, selector) {
  return page.locator(`a2c-playground ${selector}`);
}

// The element's own run of `settings` from a fresh start, one update at a time to `updates`.
async function aloneTo(page, settings, updates) {
  await page.evaluate((s) => {
    const el = document.querySelector('a2c-playground');
    el.setAttribute('preset', s.preset);
    el.setAttribute('seed', String(s.seed));
  }, settings);
  await page.evaluate(() => document.querySelector('a2c-playground').reset());
  const { config } = await until(page, (s) => s.changed.length === 0 && s.config.seed === settings.seed && s.metrics.updates === 0
    && s.note !== null && s.config.lr === settings.lr, 10_000, `expected a fresh ${settings.preset} run`);
  for (const [key, value] of Object.entries(settings)) if (key !== 'preset') assert.deepEqual(config[key], value, `the single run's ${key} is the compared setting's`);
  await page.evaluate((n) => {
    const el = document.querySelector('a2c-playground');
    for (let i = 0; i < n; i++) el.step();
  }, updates);
  return (await until(page, (s) => s.metrics.updates === updates, 30_000, `expected ${updates} single updates`)).metrics;
}

test('compare="remedy": two band sets and two summary lines; each setting\'s seeds are its single runs, bit for bit', TIMEOUT, async () => {
  const { page, problems } = await open(`${site.server.url}#preset=reinforce&seed=5&seeds=2&compare=remedy`);
  let state = await stateOf(page);
  assert.equal(state.compareChoice, 'remedy', 'the hash brings the comparison');
  assert.equal(await shadow(page, 'select[data-ref="compareChoice"]').inputValue(), 'remedy');
  assert.equal(state.compare, null, 'nothing trains beside the run');
  // The page's address, rewritten from the run, and the element's link keep it.
  assert.match(await page.evaluate(() => location.hash), /(^#|&)compare=remedy(&|$)/);
  assert.match(await page.evaluate(() => document.querySelector('a2c-playground').shareLink), /#.*&compare=remedy(&|$)/);
  assert.match(await shadow(page, '[data-ref="compareBlocked"]').textContent(), /trains reinforce and reinforce-baseline on the same seeds/);
  // The Seeds panel says what its button trains.
  assert.equal(await shadow(page, 'button[data-ref="seedsRun"]').textContent(), 'Run 2 seeds of each');
  assert.match(await shadow(page, '[data-ref="seedsCompared"]').textContent(), /^Each seed trains reinforce and reinforce-baseline/);

  const runs = await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
  const sets = await page.evaluate(() => document.querySelector('a2c-playground').compareSeedRuns);
  assert.deepEqual(sets.map((s) => s.label), ['reinforce', 'reinforce-baseline']);
  assert.deepEqual(sets.map((s) => s.settings.preset), ['reinforce', 'reinforce-baseline']);
  for (const set of sets) {
    assert.deepEqual(set.runs.map((r) => r.seed), [5, 6], `${set.label}: the same seeds`);
    for (const r of set.runs) assert.ok(r.metrics.global_step >= BUDGET, `${set.label} seed ${r.seed} trained its budget (${r.metrics.global_step})`);
  }
  assert.deepEqual(runs, sets[0].runs, 'seedRuns is the first setting\'s');
  assert.notDeepEqual(exact(sets[0].runs[0].metrics), exact(sets[1].runs[0].metrics), 'the settings differ');

  state = await until(page, (s) => s.seeds.done && s.seeds.bandSets === 2, 5_000, 'expected two band sets drawn');
  assert.deepEqual(state.seeds.sets, ['reinforce', 'reinforce-baseline']);
  assert.equal(state.seeds.seedLines, 4, 'a thin line per seed of each setting');
  const lines = state.seeds.summary.split('\n');
  assert.equal(lines.length, 2, state.seeds.summary);
  assert.match(lines[0], /^reinforce: (No seed of 2 reached|\d of 2 seeds reached) a 100-episode mean of 475/);
  assert.match(lines[1], /^reinforce-baseline: (No seed of 2 reached|\d of 2 seeds reached) a 100-episode mean of 475/);
  await mkdir(RESULTS, { recursive: true });
  await shadow(page, '[data-panel="seeds"]').screenshot({ path: `${RESULTS}compare-seeds-desktop.png` });

  // The first setting's first seed, and the second's last, which (with fewer
  // cores than runs) trained in a worker that had trained another run before.
  for (const [set, run] of [[sets[0], sets[0].runs[0]], [sets[1], sets[1].runs[1]]]) {
    const alone = await aloneTo(page, { ...set.settings, seed: run.seed }, run.metrics.updates);
    assert.deepEqual(exact(alone), exact(run.metrics), `${set.label} seed ${run.seed}: the seed alone gives the same metrics, bit for bit`);
  }
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('compare="reinforce": REINFORCE, REINFORCE with baseline and A2C as three band sets at equal env steps', TIMEOUT, async () => {
  const { page, problems } = await open(`${site.server.url}#preset=reinforce&seed=2&compare=reinforce`);
  await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
  const sets = await page.evaluate(() => document.querySelector('a2c-playground').compareSeedRuns);
  assert.deepEqual(sets.map((s) => [s.label, s.settings.advantage]), [['REINFORCE', 'mc'], ['REINFORCE with baseline', 'mc_baseline'], ['A2C', 'gae']]);
  for (const set of sets) {
    assert.deepEqual(set.runs.map((r) => r.seed), [2], `${set.label}: the same seed`);
    assert.ok(set.runs[0].metrics.global_step >= BUDGET, `${set.label} trained its budget (${set.runs[0].metrics.global_step})`);
  }
  const state = await until(page, (s) => s.seeds.done && s.seeds.bandSets === 3, 5_000, 'expected three band sets drawn');
  assert.deepEqual(state.seeds.sets, ['REINFORCE', 'REINFORCE with baseline', 'A2C']);
  assert.equal(state.seeds.summary.split('\n').length, 3, state.seeds.summary);
  // pg_variance beside the rewards, and a verdict that follows from the numbers it names.
  const { variance } = state.seeds;
  assert.ok(variance && variance.bandPoints > 0, 'pg_variance drawn over seeds');
  const medians = [...variance.verdict.matchAll(/(REINFORCE|REINFORCE with baseline|A2C) ([\d.e+-]+k?)[,.]/g)].map((m) => [m[1], m[2]]);
  assert.deepEqual(medians.map(([label]) => label), ['REINFORCE', 'REINFORCE with baseline', 'A2C'], variance.verdict);
  assert.match(variance.verdict, variance.holds ? /Each is below REINFORCE's/ : /do not bear the tutorial's argument out/);
  assert.equal(variance.offered, false, 'on the reinforce preset itself, nothing to offer');
  assert.equal(await shadow(page, '[data-ref="seedsVariance"]').isVisible(), true);
  await mkdir(RESULTS, { recursive: true });
  await shadow(page, '[data-panel="seeds"]').screenshot({ path: `${RESULTS}compare-reinforce.png` });
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('compare values: a number and "a3c" train A3C beside, round-trip through the hash; a wrong one is refused and changes nothing', TIMEOUT, async () => {
  const { page, problems } = await open(site.server.url);
  const el = (fn, arg) => page.evaluate(fn, arg);
  // An attribute applies on Reset, as an edit in the form does.
  await el(() => {
    const fig = document.querySelector('a2c-playground');
    fig.setAttribute('compare', '3');
    fig.reset();
  });
  let state = await until(page, (s) => s.compare === 3 && s.metrics.updates === 0, 10_000, 'expected A3C with 3 workers beside');
  assert.equal(state.compareChoice, '3');
  assert.match(await el(() => location.hash), /(^#|&)compare=3(&|$)/, 'the hash keeps the workers, as links always have');
  assert.equal(await shadow(page, 'select[data-ref="compareChoice"]').inputValue(), 'a3c');
  assert.equal(await shadow(page, 'input[data-ref="compareWorkers"]').inputValue(), '3');

  await el(() => {
    const fig = document.querySelector('a2c-playground');
    fig.setAttribute('compare', 'a3c');
    fig.reset();
  });
  state = await until(page, (s) => s.compare === 4, 10_000, 'expected "a3c" to mean 4 workers');
  assert.match(await el(() => location.hash), /(^#|&)compare=4(&|$)/);

  // Refused: the message names the attribute and what it accepts, and the comparison stays.
  await el(() => document.querySelector('a2c-playground').setAttribute('compare', 'nosuch'));
  await page.waitForFunction(() => window.a2cErrors.length > 0);
  const [message] = await el(() => window.a2cErrors);
  assert.match(message, /^compare: expected one of "a3c", "remedy", "reinforce" .*A3C workers from 1 to \d+.*got "nosuch"$/);
  assert.match(await shadow(page, '[data-ref="compareErr"]').textContent(), /^compare: expected/);
  state = await stateOf(page);
  assert.equal(state.compare, 4);
  assert.equal(state.compareChoice, '4');
  assert.equal(await shadow(page, 'select[data-ref="compareChoice"]').inputValue(), 'a3c');

  // From the menu: the remedy is off limits for fast, which has none, and says why.
  assert.ok(await shadow(page, 'select[data-ref="compareChoice"] option[value="remedy"]').isDisabled(), 'no remedy for fast');
  assert.match(await shadow(page, '[data-ref="compareBlocked"]').textContent(), /"this preset against its remedy": fast has no remedy preset/);
  // Nothing: one run again, afresh, and the hash drops the key.
  await shadow(page, 'select[data-ref="compareChoice"]').selectOption('none');
  await until(page, (s) => s.compare === null && s.compareChoice === null && s.metrics.updates === 0, 10_000, 'expected a single run');
  assert.doesNotMatch(await el(() => location.hash), /compare=/);

  // The A3C comparison over seeds: A2C and A3C bands, the A2C seeds the element's own.
  await el(() => {
    const fig = document.querySelector('a2c-playground');
    fig.setAttribute('compare', '2');
    fig.setAttribute('seeds', '2');
    fig.reset();
  });
  await until(page, (s) => s.compare === 2 && s.seeds.count === 2, 10_000, 'expected A3C beside and two seeds');
  await el((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
  const sets = await el(() => document.querySelector('a2c-playground').compareSeedRuns);
  assert.deepEqual(sets.map((s) => [s.label, s.settings.a3c_workers, s.runs.length]), [['A2C', 0, 2], ['A3C, 2 workers', 2, 2]]);
  state = await until(page, (s) => s.seeds.done && s.seeds.bandSets === 2, 5_000, 'expected two band sets');
  assert.match(state.seeds.summary, /^A2C: .*\nA3C, 2 workers: /);
  assert.deepEqual(problems, []);
  await page.close();
});

test('two settings over seeds on a phone in the dark', TIMEOUT, async () => {
  const phone = await launch({ width: 390, height: 844, colorScheme: 'dark' });
  try {
    const { page, problems } = await open(`${site.server.url}#preset=reinforce&seed=1&seeds=3&compare=remedy`, phone.context);
    await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET * 2);
    await until(page, (s) => s.seeds.done && s.seeds.bandSets === 2, 5_000, 'expected two band sets');
    await mkdir(RESULTS, { recursive: true });
    await shadow(page, '[data-panel="seeds"]').screenshot({ path: `${RESULTS}compare-seeds-phone-dark.png` });
    await shadow(page, '[data-panel="compare"]').screenshot({ path: `${RESULTS}compare-menu-phone-dark.png` });
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await phone.close();
  }
});

test('compare="reinforce" on fast: when its seeds do not bear the argument out, the page says so and offers the reinforce preset', TIMEOUT, async () => {
  const { page, problems } = await open(`${site.server.url}#preset=fast&seed=1&compare=reinforce`);
  await page.evaluate((steps) => document.querySelector('a2c-playground').runSeeds({ steps }), BUDGET);
  const { seeds } = await until(page, (s) => s.seeds.done && s.seeds.variance !== null, 5_000, 'expected the verdict');
  const button = shadow(page, '[data-ref="seedsTryPreset"]');
  assert.equal(seeds.variance.offered, !seeds.variance.holds, seeds.variance.verdict);
  assert.equal(await button.isVisible(), seeds.variance.offered);
  if (seeds.variance.offered) {
    assert.match(seeds.variance.verdict, /do not bear the tutorial's argument out\. The reinforce preset's settings show it\.$/);
    await button.click();
    await until(page, (s) => s.config?.advantage === 'mc' && s.note === 'REINFORCE', 10_000, 'expected the reinforce preset in place');
    assert.equal(await page.evaluate(() => document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="preset"]').value), 'reinforce');
  } else {
    assert.match(seeds.variance.verdict, /Each is below REINFORCE's/);
  }
  assert.deepEqual(problems, []);
  await page.close();
});
