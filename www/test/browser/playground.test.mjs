// The playground in headless Chromium, against the built site (www/dist).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { serve } from './serve.mjs';
import { launch, openPage, stateOf, until, afterFrames } from './browser.mjs';
import { siteAndBrowser } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 90_000 };

const site = siteAndBrowser();

async function open(url = site.server.url, context = site.browser.context) {
  const opened = await openPage(context, url);
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.loaded, null, { timeout: 20_000 });
  return opened;
}

const button = (page, ref) => page.locator(`a2c-playground button[data-ref="${ref}"]`);

test('loads with no console errors and no request leaving the origin', TIMEOUT, async () => {
  const { page, problems } = await open();
  // The first run is in place and the page has drawn for a while.
  await until(page, (s) => s.metrics !== null && s.cartpole !== null, 10_000, 'expected the first run to be shown');
  await afterFrames(page, 30);
  const state = await stateOf(page);
  assert.equal(state.error, null);
  assert.equal(state.metrics.global_step, 0);
  assert.deepEqual(problems, []);
  await page.close();
});

test('works from a sub-path of any static server', TIMEOUT, async () => {
  const nested = await serve(undefined, { prefix: '/course/a2c/' });
  try {
    const { page, problems } = await open(nested.url);
    await button(page, 'step').click();
    await until(page, (s) => s.metrics.updates === 1, 10_000, 'expected one update from the sub-path site');
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await nested.close();
  }
});

test('Train: 50 episodes plotted within 20 s, mean reward rising, scatter filled', TIMEOUT, async () => {
  const { page, problems } = await open();
  await button(page, 'train').click();
  let firstMean = null;
  const state = await until(page, (s) => {
    const mean = s.metrics.mean_reward;
    if (firstMean === null && mean != null && s.metrics.episodes >= 10) firstMean = mean;
    return s.episodesPlotted >= 50 && firstMean !== null && mean > firstMean * 1.5 && mean > firstMean + 10;
  }, 20_000, 'expected ≥ 50 episodes plotted and the 100-episode mean reward rising by half');
  assert.ok(state.scatterPoints > 0, 'the value-vs-return scatter has points');
  // The charts take turns to redraw: wait until each has drawn before the
  // picture (but the comparison, off here, and the coupling lesson's, drawn
  // only in that lesson's note).
  await until(page, (s) => Object.entries(s.chartPoints).every(([id, n]) => id === 'compare' || id === 'coupling' || n > 0), 10_000, 'expected every chart to have drawn');
  await mkdir(RESULTS, { recursive: true });
  await page.screenshot({ path: `${RESULTS}playground.png`, fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('Pause stops global_step', TIMEOUT, async () => {
  const { page } = await open();
  await button(page, 'train').click();
  await until(page, (s) => s.metrics.global_step > 0 && s.running, 10_000, 'expected training to start');
  await button(page, 'train').click();
  await until(page, (s) => !s.running, 5_000, 'expected the run to pause');
  // A batch already on its way may still land; after that nothing moves.
  await afterFrames(page, 20);
  const paused = (await stateOf(page)).metrics.global_step;
  await afterFrames(page, 60);
  assert.equal((await stateOf(page)).metrics.global_step, paused);
  assert.equal(await button(page, 'train').textContent(), 'Train');
  await page.close();
});

test('an invalid field shows its error and does not start a run', TIMEOUT, async () => {
  const { page } = await open();
  await page.locator('a2c-playground details.settings summary').click();
  const input = page.locator('a2c-playground input[name="n_envs"]');
  await input.fill('0');
  const err = page.locator('a2c-playground #field-n_envs-err');
  await page.waitForFunction(() => document.querySelector('a2c-playground').shadowRoot.querySelector('#field-n_envs-err').textContent !== '');
  assert.match(await err.textContent(), /n_envs/);
  assert.ok(await button(page, 'train').isDisabled(), 'Train is disabled');
  assert.ok(await button(page, 'reset').isDisabled(), 'Reset is disabled');
  // The methods refuse too.
  await page.evaluate(() => document.querySelector('a2c-playground').play());
  await afterFrames(page, 60);
  const state = await stateOf(page);
  assert.equal(state.running, false);
  assert.equal(state.metrics.global_step, 0);
  assert.ok('n_envs' in state.formErrors);
  // Text that is not a number is caught before it reaches the validator.
  await input.fill('eight');
  await page.waitForFunction(() => /whole number/.test(document.querySelector('a2c-playground').shadowRoot.querySelector('#field-n_envs-err').textContent));
  // Fixing it lets the run start.
  await input.fill('4');
  await page.waitForFunction(() => !document.querySelector('a2c-playground').shadowRoot.querySelector('button[data-ref="train"]').disabled);
  assert.equal(await err.textContent(), '');
  await page.close();
});

test('real time steps env 0 at about 50 steps per second', TIMEOUT, async () => {
  const { page } = await open();
  await page.locator('a2c-playground select[data-ref="speed"]').selectOption('1');
  await button(page, 'train').click();
  const start = await until(page, (s) => s.metrics.updates > 0, 10_000, 'expected training to start');
  const startedAt = Date.now();
  // About 4 s of real time at 50 env steps per second.
  const end = await until(page, (s) => (s.metrics.updates - start.metrics.updates) * s.config.n_steps >= 200, 20_000, 'expected 200 env steps at real time');
  const seconds = (Date.now() - startedAt) / 1000;
  const rate = ((end.metrics.updates - start.metrics.updates) * end.config.n_steps) / seconds;
  // CartPole's tau = 0.02 s makes real time 50 steps/s; the margin is for a busy machine.
  assert.ok(rate > 35 && rate < 65, `env 0 ran ${rate.toFixed(1)} steps/s at real time`);
  await page.close();
});

test('Step runs one update; changed settings wait for Reset, and the page says so', TIMEOUT, async () => {
  const { page } = await open();
  await button(page, 'step').click();
  let state = await until(page, (s) => s.metrics.updates === 1, 10_000, 'expected one update after Step');
  assert.equal(state.metrics.global_step, state.config.n_envs * state.config.n_steps);
  assert.equal(state.running, false);
  await page.locator('a2c-playground details.settings summary').click();
  await page.locator('a2c-playground input[name="n_envs"]').fill('4');
  state = await until(page, (s) => s.changed.includes('n_envs'), 5_000, 'expected n_envs to count as changed');
  assert.notEqual(state.config.n_envs, 4, 'the running config is untouched before Reset');
  assert.match(await page.locator('a2c-playground [data-ref="status"]').textContent(), /n_envs.*Reset/);
  await button(page, 'reset').click();
  state = await until(page, (s) => s.config.n_envs === 4, 10_000, 'expected Reset to apply n_envs = 4');
  assert.deepEqual(state.changed, []);
  assert.equal(state.metrics.global_step, 0);
  assert.equal(await page.locator('a2c-playground [data-ref="status"]').textContent(), '');
  // The random seed button fills in a fresh seed, which is again a pending change.
  const before = await page.locator('a2c-playground input[data-ref="seed"]').inputValue();
  await button(page, 'random').click();
  state = await until(page, (s) => s.changed.includes('seed'), 5_000, 'expected a new random seed to count as changed');
  assert.notEqual(await page.locator('a2c-playground input[data-ref="seed"]').inputValue(), before);
  await page.close();
});

test("the pole's drawn lean has the sign of theta", TIMEOUT, async () => {
  const { page } = await open();
  await button(page, 'train').click();
  await until(page, (s) => s.metrics.episodes >= 5, 20_000, 'expected a few episodes');
  await button(page, 'train').click();
  // The live drawing: the tip is right of the axle exactly when theta > 0.
  const drawn = (await stateOf(page)).cartpole;
  assert.ok(drawn, 'a state was drawn');
  if (drawn.theta !== 0) assert.equal(Math.sign(drawn.tip.x - drawn.axle.x), Math.sign(drawn.theta), JSON.stringify(drawn));
  // The pixels: draw ±0.2 rad and find where the pole's colour is, above the axle.
  for (const theta of [0.2, -0.2]) {
    const lean = await page.evaluate((theta) => {
      const el = document.querySelector('a2c-playground');
      const g = el.debugDraw(0, theta);
      const canvas = el.shadowRoot.querySelector('canvas.cartpole');
      const dpr = canvas.width / canvas.clientWidth;
      const pole = getComputedStyle(el).getPropertyValue('--pole').trim();
      const [pr, pg, pb] = [1, 3, 5].map((i) => parseInt(pole.slice(i, i + 2), 16));
      const { data, width } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
      let sum = 0, count = 0;
      const top = Math.floor((g.axle.y - 0.3 * g.scale) * dpr);
      for (let y = 0; y < top; y++) {
        for (let x = 0; x < width; x++) {
          const i = (y * width + x) * 4;
          if (Math.abs(data[i] - pr) + Math.abs(data[i + 1] - pg) + Math.abs(data[i + 2] - pb) < 30 && data[i + 3] > 200) { sum += x; count++; }
        }
      }
      return { count, dx: sum / count / dpr - g.axle.x };
    }, theta);
    assert.ok(lean.count > 50, `pole pixels found for theta ${theta}: ${lean.count}`);
    assert.equal(Math.sign(lean.dx), Math.sign(theta), `theta ${theta}: pole pixels are ${lean.dx.toFixed(1)} px from the axle`);
  }
  await page.close();
});

test('a2c-update fires at most once per animation frame', TIMEOUT, async () => {
  const { page } = await open();
  const counts = await page.evaluate(async () => {
    const el = document.querySelector('a2c-playground');
    let updates = 0, frames = 0;
    el.addEventListener('a2c-update', () => updates++);
    let on = true;
    const tick = () => { frames++; if (on) requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
    el.setAttribute('speed', 'max');
    el.play();
    await new Promise((resolve) => el.addEventListener('a2c-update', () => updates >= 60 && resolve()));
    on = false;
    el.pause();
    return { updates, frames };
  });
  assert.ok(counts.updates > 10, `updates arrived: ${JSON.stringify(counts)}`);
  assert.ok(counts.updates <= counts.frames + 1, `no more updates than frames: ${JSON.stringify(counts)}`);
  await page.close();
});

test('an element added with autoplay trains by itself, beside the first', TIMEOUT, async () => {
  const { page, problems } = await open();
  await page.evaluate(() => {
    const el = document.createElement('a2c-playground');
    el.id = 'second';
    el.setAttribute('autoplay', '');
    el.setAttribute('seed', '7');
    document.body.append(el);
    // Below the first element it would be off screen, and so paused.
    el.scrollIntoView();
  });
  await page.waitForFunction(() => document.querySelector('#second').debugState.metrics?.global_step > 0, null, { timeout: 20_000 });
  const [first, second] = await page.evaluate(() => [...document.querySelectorAll('a2c-playground')].map((el) => el.debugState));
  assert.equal(first.metrics.global_step, 0, 'the first element was not started');
  assert.equal(second.config.seed, 7);
  assert.deepEqual(problems, []);
  await page.close();
});

test('keyboard: Tab reaches Train and Space starts training', TIMEOUT, async () => {
  const { page } = await open();
  await page.keyboard.press('Tab');
  const focused = await page.evaluate(() => document.querySelector('a2c-playground').shadowRoot.activeElement?.dataset.ref);
  assert.equal(focused, 'train');
  await page.keyboard.press('Space');
  await until(page, (s) => s.running, 5_000, 'expected Space on Train to start the run');
  await page.close();
});

test('phone width: panels stack without sideways scrolling; dark scheme applies', TIMEOUT, async () => {
  const phone = await launch({ width: 390, height: 844, colorScheme: 'dark' });
  try {
    const { page, problems } = await open(site.server.url, phone.context);
    const layout = await page.evaluate(() => ({
      scroll: document.documentElement.scrollWidth,
      width: innerWidth,
      bg: getComputedStyle(document.querySelector('a2c-playground')).getPropertyValue('--bg').trim(),
    }));
    assert.ok(layout.scroll <= layout.width, `page is ${layout.scroll} px wide in a ${layout.width} px window`);
    assert.equal(layout.bg, '#12161d');
    await mkdir(RESULTS, { recursive: true });
    await page.screenshot({ path: `${RESULTS}playground-phone-dark.png`, fullPage: true });
    assert.deepEqual(problems, []);
  } finally {
    await phone.close();
  }
});

test('a wasm load failure is shown in words and fires a2c-error', TIMEOUT, async () => {
  const page = await site.browser.context.newPage();
  await page.route('**/*.wasm', (route) => route.fulfill({ status: 404, body: 'gone' }));
  await page.addInitScript(() => {
    window.a2cErrors = [];
    document.addEventListener('a2c-error', (e) => window.a2cErrors.push(e.detail));
  });
  await page.goto(site.server.url);
  await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 20_000 });
  const shown = await page.locator('a2c-playground .error').textContent();
  assert.match(shown, /could not be loaded/);
  assert.ok(await button(page, 'train').isDisabled());
  await page.close();
});
