// Embedding, sharing and saving, in headless Chromium against the built
// site (www/dist): the lesson page, the strict CSP, links that replay a run,
// attribute errors, export and import.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { serve } from './serve.mjs';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { exact } from './site.mjs';

const TIMEOUT = { timeout: 90_000 };
const STRICT_CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";
const LESSON = 'examples/lesson.html';
// The lesson's runs (<a2c-run id>), in page order: the tutorial's, the failure, the remedy.
const RUNS = ['tutorial', 'collapse', 'remedy'];
// A run's state, as its first figure's debugState has it: what the figure
// shows of the run (running, suspended, the run's metrics).
const shownBy = (run) => `a2c-figure[run="${run}"]`;

// The validator itself, in Node: the messages the page must pass on unchanged.
const pkg = await import('../../pkg/a2c_playground.js');
pkg.initSync({ module: readFileSync(new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url)) });
function validatorMessage(config) {
  try {
    pkg.validateConfig(config);
  } catch (error) {
    return error.message;
  }
  assert.fail(`expected ${JSON.stringify(config)} to be rejected`);
}

let server;
let browser;
let tall;

before(async () => {
  server = await serve();
  browser = await launch();
  // Tall enough for the lesson's three figures to be on screen at once.
  tall = await launch({ width: 1280, height: 6000 });
});

after(async () => {
  await tall?.close();
  await browser?.close();
  await server?.close();
});

// a2c-error details are collected in window.a2cErrors,
// Content-Security-Policy violations in window.violations.
function collectProblems() {
  window.a2cErrors = [];
  window.violations = [];
  document.addEventListener('a2c-error', (e) => window.a2cErrors.push(e.detail));
  document.addEventListener('securitypolicyviolation', (e) => window.violations.push(`${e.violatedDirective} ${e.blockedURI}`));
}

// The page's playground, once it has loaded and made its first run.
async function open(url, context = browser.context) {
  const opened = await openPage(context, url, { init: collectProblems });
  await opened.page.waitForFunction(() => {
    const el = document.querySelector('a2c-playground');
    return el?.debugState.loaded && el.debugState.config;
  }, null, { timeout: 60_000 });
  return opened;
}

// The lesson, once each of its runs has its first run in place. The
// timeout is a generous bound on a condition, not a wait: three runs
// loading their wasm at once on a loaded machine can take a while.
async function openLesson(url, context) {
  const opened = await openPage(context, url, { init: collectProblems });
  await opened.page.waitForFunction((ids) => ids.every((id) => document.getElementById(id)?.config), RUNS, { timeout: 60_000 });
  return opened;
}

const steps = (state) => state.metrics.global_step;

// Waits until figure `selector` has trained `more` env steps beyond where it
// is now: time measured in another figure's progress, so that a batch still
// on its way to a paused figure has landed, however busy the machine.
async function trainOn(page, selector, more) {
  const from = steps(await stateOf(page, selector));
  return until(page, (s) => steps(s) >= from + more, 30_000, `expected ${selector} to train ${more} more env steps`, selector);
}

// Runs n updates through the element's own Step and waits for them.
async function stepN(page, n, selector = 'a2c-playground') {
  const start = (await stateOf(page, selector)).metrics.updates;
  await page.evaluate(([sel, k]) => { for (let i = 0; i < k; i++) document.querySelector(sel).step(); }, [selector, n]);
  return until(page, (s) => s.metrics.updates === start + n, 20_000, `expected ${n} more updates`, selector);
}

test('the lesson page: three runs train independently, and nothing leaves the origin', TIMEOUT, async () => {
  const { page, problems } = await openLesson(server.url + LESSON, tall.context);
  assert.deepEqual(await page.evaluate(() => [...document.querySelectorAll('a2c-run')].map((run) => run.id)), RUNS);
  await Promise.all(RUNS.map((id) => until(page, (s) => s.running && steps(s) > 0, 20_000, `expected ${id} to train by itself`, shownBy(id))));
  // Each run trains its own settings: the tutorial's, the failure, the remedy.
  const configs = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).config), RUNS);
  assert.deepEqual(configs.map((c) => c.seed), [3, 1, 1]);
  assert.equal(configs[0].architecture, 'shared');
  assert.notDeepEqual(configs[1], configs[2]);
  // Every figure shows its own run's metrics, and the three runs' differ.
  const followed = await page.evaluate((ids) => ids.map((id) => {
    const run = document.getElementById(id);
    const figures = [...document.querySelectorAll(`a2c-figure[run="${id}"]`)];
    return figures.length > 0 && figures.every((fig) => fig.metrics === run.metrics);
  }), RUNS);
  assert.deepEqual(followed, [true, true, true]);
  const metrics = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).metrics), RUNS);
  assert.equal(new Set(metrics.map((m) => JSON.stringify(exact(m)))).size, 3, 'three runs, three sets of metrics');
  // Pausing one leaves the other two training.
  await page.evaluate(() => document.getElementById('tutorial').pause());
  await until(page, (s) => !s.running, 5_000, 'expected the tutorial\'s run to pause', shownBy('tutorial'));
  await trainOn(page, shownBy('collapse'), 2000);
  const paused = await Promise.all(RUNS.map((id) => stateOf(page, shownBy(id))));
  await trainOn(page, shownBy('collapse'), 2000);
  await trainOn(page, shownBy('remedy'), 2000);
  const later = await Promise.all(RUNS.map((id) => stateOf(page, shownBy(id))));
  assert.equal(steps(later[0]), steps(paused[0]), 'the paused run stays put');
  assert.ok(steps(later[1]) > steps(paused[1]) && steps(later[2]) > steps(paused[2]), 'the others go on');
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a run whose figures are all scrolled out of view pauses, and resumes when one is seen again', TIMEOUT, async () => {
  const { page } = await openLesson(server.url + LESSON, browser.context);
  const tutorial = shownBy('tutorial');
  await until(page, (s) => steps(s) > 0 && !s.suspended, 20_000, 'expected the tutorial\'s run to train', tutorial);
  // The remedy's last figure, at the foot of the page: none of the tutorial's is in view.
  await page.evaluate(() => [...document.querySelectorAll('a2c-figure[run="remedy"]')].pop().scrollIntoView());
  await until(page, (s) => s.suspended, 5_000, 'expected the tutorial\'s run to be suspended off screen', tutorial);
  await until(page, (s) => steps(s) > 0, 20_000, 'expected the run scrolled to to train', shownBy('remedy'));
  await trainOn(page, shownBy('remedy'), 2000);
  const hidden = steps(await stateOf(page, tutorial));
  await trainOn(page, shownBy('remedy'), 4000);
  const off = await stateOf(page, tutorial);
  assert.equal(steps(off), hidden, 'no training off screen');
  assert.equal(off.running, true, 'the run still means to train');
  await page.evaluate((sel) => document.querySelector(sel).scrollIntoView(), tutorial);
  await until(page, (s) => !s.suspended && steps(s) > hidden, 10_000, 'expected the tutorial\'s run to resume', tutorial);
  await page.close();
});

test('under the strict CSP, with the wasm sent as application/octet-stream, the lesson still trains', TIMEOUT, async () => {
  const strict = await serve(undefined, { headers: { 'content-security-policy': STRICT_CSP }, types: { '.wasm': 'application/octet-stream' } });
  try {
    const { page, problems } = await openLesson(strict.url + LESSON, tall.context);
    for (const id of RUNS) await until(page, (s) => steps(s) > 0, 60_000, `expected ${id} to train under the CSP`, shownBy(id));
    assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
    assert.deepEqual(await page.evaluate(() => window.violations), []);
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await strict.close();
  }
});

test('where WebAssembly may not run, the figure says so in words', TIMEOUT, async () => {
  const noWasm = await serve(undefined, { headers: { 'content-security-policy': "default-src 'self'; script-src 'self'; style-src 'self'" } });
  try {
    const page = await browser.context.newPage();
    await page.addInitScript(collectProblems);
    await page.goto(noWasm.url);
    await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 20_000 });
    const shown = await page.locator('a2c-playground .error').textContent();
    assert.match(shown, /WebAssembly/);
    assert.match(shown, /wasm-unsafe-eval/);
    await page.close();
  } finally {
    await noWasm.close();
  }
});

test('a copied link reproduces the same metrics after 50 updates', TIMEOUT, async () => {
  const { page, problems } = await open(server.url);
  await page.locator('a2c-playground input[data-ref="seed"]').fill('5');
  await page.locator('a2c-playground details.settings summary').click();
  await page.locator('a2c-playground input[name="n_envs"]').fill('4');
  // A double whose shortest text is long: the link must carry every digit.
  await page.locator('a2c-playground input[name="lr"]').fill(String(1e-3 / 3));
  await until(page, (s) => s.changed.includes('n_envs') && s.changed.includes('lr'), 5_000, 'expected the edits to count as changed');
  await page.locator('a2c-playground button[data-ref="reset"]').click();
  await until(page, (s) => s.config.seed === 5 && s.config.n_envs === 4, 10_000, 'expected Reset to apply the edits');
  const first = await stepN(page, 50);
  await page.locator('a2c-playground details.share summary').click();
  await page.locator('a2c-playground button[data-ref="copyLink"]').click();
  const link = await page.locator('a2c-playground input[data-ref="link"]').inputValue();
  assert.match(link, /#preset=fast&seed=5&/);
  assert.equal(link, await page.evaluate(() => location.href), 'the address bar holds the same run');
  const other = await browser.context.newPage();
  await other.goto(link);
  await other.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 20_000 });
  const replayed = await stepN(other, 50);
  assert.deepEqual(replayed.config, first.config);
  assert.equal(replayed.config.lr, 1e-3 / 3);
  assert.deepEqual(exact(replayed.metrics), exact(first.metrics));
  assert.deepEqual(problems, []);
  await other.close();
  await page.close();
});

// The playground's status line.
const statusLine = (page) => page.locator('a2c-playground [data-ref="status"]').textContent();

test('a link from before links named every field still replays, and the address bar then names every field', TIMEOUT, async () => {
  const { page, problems } = await open(`${server.url}#preset=fast&seed=5&n_envs=4`);
  const state = await stateOf(page);
  const fast = pkg.presetConfig('fast');
  assert.deepEqual(state.config, pkg.validateConfig({ ...fast, seed: 5, n_envs: 4 }));
  const named = new Set(new URLSearchParams((await page.evaluate(() => location.hash)).slice(1)).keys());
  for (const field of pkg.configFields()) assert.ok(named.has(field.name), `the hash names ${field.name}`);
  assert.match(await statusLine(page), /^This link names 2 of the \d+ settings; the other \d+ are today's "fast" preset \(presets version \d+\)\.$/);
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a hand-written link on a retuned preset starts today\'s preset and says so; a key that is no setting is named and starts nothing', TIMEOUT, async () => {
  const { page, problems } = await open(`${server.url}#preset=entropy-collapse&seed=1`);
  const state = await stateOf(page);
  assert.deepEqual(state.config, pkg.validateConfig({ ...pkg.presetConfig('entropy-collapse'), seed: 1 }));
  assert.match(await statusLine(page), /today's "entropy-collapse" preset .*retuned since version 1, so a run this link gave then may differ\.$/);
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), []);
  await page.close();

  const bogus = await openPage(browser.context, `${server.url}#preset=seed&seed=2&bogus=1`, { init: collectProblems });
  await bogus.page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 30_000 });
  const [message] = await bogus.page.evaluate(() => window.a2cErrors);
  assert.match(message, /^This link's "bogus" is not a setting: a link takes preset, seed, compare, seeds and the config fields \(n_envs, .*\)\. Nothing was started\.$/);
  assert.equal(await statusLine(bogus.page), message, 'the status line says it too');
  assert.equal((await stateOf(bogus.page)).config, null, 'no run starts');
  assert.deepEqual([...problems, ...bogus.problems], []);
  await bogus.page.close();
});

test('an attribute the element does not take is named in an a2c-error, and nothing else comes of it', TIMEOUT, async () => {
  // embed.html hands its URL parameters to the element as attributes.
  const { page, problems } = await open(`${server.url}embed.html?preset=seed&seed=4&bogus=1`);
  assert.deepEqual((await stateOf(page)).config, pkg.validateConfig({ ...pkg.presetConfig('seed'), seed: 4 }));
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), [
    '<a2c-playground> takes no attribute "bogus": it takes preset, seed, speed, autoplay, controls, charts, hide, compare, seeds, sync-hash, each config field by its name (e.g. n_envs, lr) and HTML\'s own (id, class, style, data-*, aria-*, …). It is ignored.',
  ]);
  assert.match(await statusLine(page), /^<a2c-playground> takes no attribute "bogus":/, 'the status line says it too');
  // Set later, it is named too; removed, the status line lets it go.
  await page.evaluate(() => document.querySelector('a2c-playground').setAttribute('colour', 'red'));
  await page.waitForFunction(() => window.a2cErrors.length === 2, null, { timeout: 10_000 });
  assert.match((await page.evaluate(() => window.a2cErrors))[1], /^<a2c-playground> takes no attribute "colour":/);
  assert.match(await statusLine(page), /^<a2c-playground> takes no attribute "bogus", "colour":/);
  await page.evaluate(() => ['bogus', 'colour'].forEach((name) => document.querySelector('a2c-playground').removeAttribute(name)));
  await page.waitForFunction(() => !document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="status"]')?.textContent.includes('takes no attribute'), null, { timeout: 10_000 });
  assert.equal((await page.evaluate(() => window.a2cErrors)).length, 2, 'removing them reports nothing');
  assert.deepEqual(problems, []);
  await page.close();
});

test('attribute errors surface as a2c-error with the validator\'s message', TIMEOUT, async () => {
  // embed.html hands its URL parameters to the element as attributes.
  const page = await browser.context.newPage();
  await page.addInitScript(collectProblems);
  await page.goto(`${server.url}embed.html?preset=seed&entropy_coef=-1&n_envs=eight&entropy_cof=0.1`);
  const expected = [
    validatorMessage({ preset: 'seed', entropy_coef: -1 }),
    validatorMessage({ preset: 'seed', n_envs: 'eight' }),
    validatorMessage({ preset: 'seed', entropy_cof: '0.1' }),
  ];
  await page.waitForFunction((n) => window.a2cErrors.length >= n, expected.length, { timeout: 20_000 });
  assert.deepEqual((await page.evaluate(() => window.a2cErrors)).sort(), [...expected].sort());
  let state = await stateOf(page);
  assert.equal(state.config, null, 'no run starts from invalid attributes');
  assert.ok('entropy_coef' in state.formErrors && 'n_envs' in state.formErrors);
  // Fixing the attributes lets the form start; a later bad change is reported too.
  await page.evaluate(() => {
    const el = document.querySelector('a2c-playground');
    el.setAttribute('entropy_coef', '0.05');
    el.setAttribute('n_envs', '4');
    el.removeAttribute('entropy_cof');
  });
  await until(page, (s) => Object.keys(s.formErrors).length === 0, 5_000, 'expected the fixed attributes to clear the form errors');
  await page.evaluate(() => { window.a2cErrors = []; document.querySelector('a2c-playground').setAttribute('gamma', '2'); });
  await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 5_000 });
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), [validatorMessage({ preset: 'seed', gamma: 2 })]);
  await page.evaluate(() => { window.a2cErrors = []; document.querySelector('a2c-playground').setAttribute('hide', 'stats,nothing'); });
  await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 5_000 });
  assert.match((await page.evaluate(() => window.a2cErrors))[0], /^hide .*"nothing" is not one of/);
  await page.evaluate(() => document.querySelector('a2c-playground').removeAttribute('gamma'));
  await page.locator('a2c-playground button[data-ref="train"]').click();
  state = await until(page, (s) => s.config !== null && steps(s) > 0, 10_000, 'expected a run with the fixed settings');
  assert.equal(state.config.entropy_coef, 0.05);
  assert.equal(state.config.n_envs, 4);
  await page.close();
});

test('embed.html takes its settings as URL parameters; controls, charts and hide choose what shows', TIMEOUT, async () => {
  const { page, problems } = await open(`${server.url}embed.html?preset=seed&seed=3&controls=none&charts=reward,cartpole&hide=stats`);
  let state = await stateOf(page);
  assert.equal(state.config.seed, 3);
  assert.equal(state.config.hidden_dim, 256, "the tutorial's network");
  for (const panel of ['controls', 'settings', 'share', 'policy', 'stats', 'losses', 'scatter', 'diagnostics']) assert.ok(state.hidden.includes(panel), `${panel} is hidden`);
  assert.ok(!state.hidden.includes('reward') && !state.hidden.includes('cartpole'));
  assert.equal(await page.locator('a2c-playground button[data-ref="train"]').isVisible(), false);
  // A later change takes effect like the form's.
  await page.evaluate(() => document.querySelector('a2c-playground').setAttribute('charts', 'losses'));
  state = await until(page, (s) => s.hidden.includes('reward') && !s.hidden.includes('losses'), 5_000, 'expected the charts attribute to apply');
  // The figure fills the frame's width, whatever it is.
  await page.setViewportSize({ width: 500, height: 700 });
  await page.waitForFunction(() => document.querySelector('a2c-playground').shadowRoot.querySelector('[data-chart="losses"] canvas').getBoundingClientRect().width <= 500);
  const widths = await page.evaluate(() => {
    const el = document.querySelector('a2c-playground');
    return { el: el.getBoundingClientRect().width, chart: el.shadowRoot.querySelector('[data-chart="losses"] canvas').getBoundingClientRect().width, page: document.documentElement.scrollWidth };
  });
  assert.ok(widths.page <= 500 && widths.el > 400 && widths.chart > 300, JSON.stringify(widths));
  assert.deepEqual(problems, []);
  await page.close();
});

test('export then import of weights gives the same forward outputs; a bad file changes nothing', TIMEOUT, async () => {
  const { page } = await open(server.url);
  await stepN(page, 5);
  await page.evaluate(() => {
    const b = document.createElement('a2c-playground');
    b.id = 'b';
    document.body.append(b);
  });
  await page.waitForFunction(() => document.querySelector('#b').debugState.config, null, { timeout: 20_000 });
  const result = await page.evaluate(async () => {
    const [a, b] = [document.querySelector('a2c-playground'), document.querySelector('#b')];
    const obs = [0.01, -0.2, 0.03, 0.4, -0.5, 0.1, -0.02, -0.3];
    const plain = (out) => ({ probs: [...out.probs], values: [...out.values] });
    const json = await a.exportWeights();
    const fromA = plain(await a.forward(obs));
    const before = plain(await b.forward(obs));
    await b.importWeights(json);
    const after = plain(await b.forward(obs));
    let message = null;
    try {
      await b.importWeights('{"actor.0.weight": [[1, 2]]}');
    } catch (error) {
      message = error.message;
    }
    const afterBad = plain(await b.forward(obs));
    return { fromA, before, after, afterBad, message, keys: Object.keys(JSON.parse(json)) };
  });
  assert.notDeepEqual(result.before, result.fromA, 'a fresh network answers differently');
  assert.deepEqual(result.after, result.fromA);
  assert.ok(result.message, 'the bad weights were rejected');
  assert.deepEqual(result.afterBad, result.fromA, 'a rejected file changes nothing');
  assert.ok(result.keys.length > 0);
  // Through the page's own button, a bad file is refused with a message.
  await page.locator('#b >> details.share summary').click();
  await page.locator('#b >> input[data-ref="weightsFile"]').setInputFiles({ name: 'notes.json', mimeType: 'application/json', buffer: Buffer.from('this is not json') });
  await page.waitForFunction(() => /Nothing was changed/.test(document.querySelector('#b').shadowRoot.querySelector('[data-ref="shareStatus"]').textContent));
  assert.match(await page.locator('#b >> [data-ref="shareStatus"]').textContent(), /^Could not load notes\.json: .+\. Nothing was changed\.$/);
  const look = await page.locator('#b >> [data-ref="shareStatus"]').evaluate((el) => ({ failed: el.classList.contains('failed'), color: getComputedStyle(el).color, error: getComputedStyle(el).getPropertyValue('--error').trim() }));
  const [r, g, b] = [1, 3, 5].map((i) => parseInt(look.error.slice(i, i + 2), 16));
  assert.ok(look.failed, 'the message is marked as an error');
  assert.equal(look.color, `rgb(${r}, ${g}, ${b})`, 'and drawn in the error colour');
  await page.close();
});

test('metrics CSV: a header of metric names and one row per update', TIMEOUT, async () => {
  const { page } = await open(server.url);
  const state = await stepN(page, 12);
  const csv = await page.evaluate(() => document.querySelector('a2c-playground').metricsCsv());
  const [header, ...rows] = csv.trim().split('\n');
  const names = header.split(',');
  for (const name of ['updates', 'global_step', 'policy_loss', 'value_loss', 'entropy', 'grad_norm', 'total_loss', 'explained_variance']) assert.ok(names.includes(name), name);
  assert.ok(names.some((n) => n.startsWith('layer_grad_norms.')));
  assert.equal(rows.length, 12);
  const last = Object.fromEntries(rows[rows.length - 1].split(',').map((v, i) => [names[i], v]));
  assert.equal(Number(last.global_step), state.metrics.global_step);
  assert.equal(Number(last.policy_loss), state.metrics.policy_loss);
  await page.close();
});

test('a saved run resumes exactly where it was saved, and looks as it did', TIMEOUT, async () => {
  const { page } = await open(server.url);
  await stepN(page, 20);
  const saved = await page.evaluate(() => document.querySelector('a2c-playground').exportRun());
  // Every chart of the updates drawn to the last (the views redraw in turns).
  const drawn = (s) => s.chartPoints.reward > 0 && s.scatterPoints > 0 && Object.entries(s.chartPoints).every(([id, n]) => ['reward', 'coupling', 'compare'].includes(id) || n === 20);
  const atSave = await until(page, drawn, 10_000, 'expected every chart drawn');
  const straight = await stepN(page, 10);
  const note = await page.evaluate((json) => document.querySelector('a2c-playground').importRun(json), saved);
  assert.equal(note, null, 'a run of this version is restored whole');
  const loaded = await until(
    page,
    (s) => s.metrics.updates === 20 && JSON.stringify(s.chartPoints) === JSON.stringify(atSave.chartPoints) && s.scatterPoints === atSave.scatterPoints,
    10_000,
    `expected the saved run back at 20 updates, every chart and the scatter as they were when saved (${JSON.stringify(atSave.chartPoints)}, ${atSave.scatterPoints} points)`,
  );
  assert.ok(loaded.envRow && JSON.stringify(loaded.envRow) !== JSON.stringify(straight.envRow), "the cart shows env 0 from the loaded run at once, not the last run's");
  const resumed = await stepN(page, 10);
  assert.deepEqual(exact(resumed.metrics), exact(straight.metrics));
  const rejected = await page.evaluate(() => document.querySelector('a2c-playground').importRun('{"not": "a run"}').then(() => null, (e) => e.message));
  assert.ok(rejected, 'a bad run file is rejected');
  assert.equal((await stateOf(page)).metrics.updates, 30, 'and changes nothing');
  // Through the page's own button, a run saved by an older version resumes,
  // and the message says what of it starts afresh, in the learner's words.
  const v1 = readFileSync(new URL('../../../tests/fixtures/checkpoint_v1.json', import.meta.url));
  const old = pkg.Session.fromCheckpoint(v1.toString());
  const v1Note = old.loadNote();
  old.free();
  assert.match(v1Note, /^This run was saved by an older version.* The file holds no charts/);
  await page.locator('a2c-playground >> details.share summary').click();
  await page.locator('a2c-playground >> input[data-ref="runFile"]').setInputFiles({ name: 'v1.json', mimeType: 'application/json', buffer: v1 });
  await page.waitForFunction(() => /^Resumed/.test(document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="shareStatus"]').textContent));
  assert.equal(await page.locator('a2c-playground >> [data-ref="shareStatus"]').textContent(), `Resumed the run from v1.json. ${v1Note}`);
  await page.close();
});
