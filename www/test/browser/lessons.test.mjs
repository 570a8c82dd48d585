// The tutorial's diagnostics, failure modes and A3C comparison on the page,
// and playing with the policy, in headless Chromium against the built site
// (www/dist).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { siteAndBrowser, stepN, collectErrors } from './site.mjs';

const TIMEOUT = { timeout: 90_000 };

const site = siteAndBrowser({ width: 1280, height: 2400 });

async function open() {
  const opened = await openPage(site.browser.context, site.server.url);
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 20_000 });
  return opened;
}

const shadowText = (page, ref) => page.locator(`a2c-playground [data-ref="${ref}"]`).textContent();
const button = (page, ref) => page.locator(`a2c-playground button[data-ref="${ref}"]`);

// A preset through the element's attribute, then a fresh run of it.
async function runPreset(page, preset) {
  await page.evaluate((p) => document.querySelector('a2c-playground').setAttribute('preset', p), preset);
  await until(page, (s) => s.changed.length > 0 || s.formErrors.preset, 5_000, `expected preset ${preset} in the form`);
  await button(page, 'reset').click();
  return until(page, (s) => s.metrics.updates === 0 && s.changed.length === 0, 10_000, `expected a fresh ${preset} run`);
}

test('diagnostics: explained variance, grad_cosine, per-layer gradient norms and the entropy schedule', TIMEOUT, async () => {
  const { page, problems } = await open();
  await runPreset(page, 'seed');
  const state = await stepN(page, 12);
  assert.equal(state.config.architecture, 'shared');
  assert.match(await shadowText(page, 'diagEv'), /^-?\d+\.\d\d$/);
  assert.match(await shadowText(page, 'diagCosine'), /^-?\d\.\d\d$/, 'a shared trunk has a gradient cosine');
  const layers = await page.locator('a2c-playground .layers .label').allTextContents();
  assert.deepEqual(layers, state.layers);
  assert.ok(layers.length >= 3, `layers: ${layers}`);
  assert.match(await shadowText(page, 'schedule'), /^No schedule: entropy_coef stays at 0\.01/);
  await until(page, (s) => s.chartPoints.ev_cosine >= 12 && s.chartPoints.entropy_coef >= 12, 5_000, 'expected the diagnostics charts drawn');
  // A schedule is described; separate networks have nothing shared to compare.
  await runPreset(page, 'entropy-collapse-fixed');
  const { config: c } = await stepN(page, 2);
  assert.ok(c.entropy_coef_final !== null, 'the remedy schedules the entropy bonus');
  const schedule = `from ${c.entropy_coef} to ${c.entropy_coef_final} over ${c.entropy_decay_steps / 1000}k env steps`;
  assert.ok((await shadowText(page, 'schedule')).includes(schedule), `expected «${schedule}»`);
  assert.equal(await shadowText(page, 'diagCosine'), 'none (nothing shared)');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a failure-mode preset explains itself, and "apply the remedy" trains the remedy', TIMEOUT, async () => {
  const { page } = await open();
  let state = await stateOf(page);
  assert.ok(state.notes.includes('entropy-collapse'), `notes: ${state.notes}`);
  await page.locator('a2c-playground select[data-ref="preset"]').selectOption('entropy-collapse');
  state = await until(page, (s) => s.note !== null, 5_000, 'expected the preset note');
  for (const ref of ['noteSymptom', 'noteCause', 'noteRemedy']) assert.ok((await shadowText(page, ref)).length > 20, ref);
  await button(page, 'applyRemedy').click();
  state = await until(page, (s) => s.running && s.config.entropy_coef_final !== null, 10_000, 'expected the remedy run to train');
  assert.equal(await page.locator('a2c-playground select[data-ref="preset"]').inputValue(), 'entropy-collapse-fixed');
  await page.close();
});

test('A2C and A3C side by side at equal env steps: two learning curves', TIMEOUT, async () => {
  const { page, problems } = await open();
  await page.locator('a2c-playground input[data-ref="compareWorkers"]').fill('4');
  await page.locator('a2c-playground select[data-ref="compareChoice"]').selectOption('a3c');
  await until(page, (s) => s.compare === 4 && s.metrics.updates === 0, 10_000, 'expected a fresh pair of runs');
  await button(page, 'train').click();
  const state = await until(page, (s) => s.compareEpisodes > 10 && s.episodes > 10 && s.chartPoints.compare > 0, 20_000, 'expected both runs to finish episodes');
  assert.equal(state.config.a3c_workers, 0, 'the main run is A2C');
  const batch = state.config.n_envs * state.config.n_steps;
  const gap = state.compareMetrics.global_step - state.metrics.global_step;
  assert.ok(gap >= 0 && gap < batch * 4, `the A3C run is at ${state.compareMetrics.global_step} env steps, the A2C run at ${state.metrics.global_step}`);
  assert.match(await shadowText(page, 'compareNow'), /A2C .* after .* A3C .* after/);
  await button(page, 'train').click();
  // Nothing to compare: one run again, afresh.
  await page.locator('a2c-playground select[data-ref="compareChoice"]').selectOption('none');
  await until(page, (s) => s.compare === null && s.metrics.updates === 0, 10_000, 'expected a single fresh run');
  // fast has no remedy preset: the menu says so beside it, as a hint, not a warning.
  const blocked = page.locator('a2c-playground [data-ref="compareBlocked"]');
  await page.waitForFunction(() => /^Not for these settings "this preset against its remedy"/.test(document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="compareBlocked"]').textContent), null, { timeout: 5_000 });
  assert.equal(await blocked.evaluate((el) => el.classList.contains('notice')), false, 'with nothing chosen, nothing is a warning');
  assert.deepEqual(problems, []);
  await page.close();
});

test('watch the policy, poke the pole, play yourself against the agent: no learning meanwhile', TIMEOUT, async () => {
  const { page, problems } = await open();
  const trained = await stepN(page, 3);
  await button(page, 'watch').click();
  await until(page, (s) => s.policy === 'watch' && s.envRow !== null, 5_000, 'expected the policy to be watched');
  const first = (await stateOf(page)).envRow;
  await until(page, (s) => s.envRow.theta !== first.theta, 5_000, 'expected the pole to move in real time');
  // A click beside the pole pushes it away from the click.
  await page.evaluate(() => {
    const el = document.querySelector('a2c-playground');
    const send = el.worker.postMessage.bind(el.worker);
    window.sent = [];
    el.worker.postMessage = (m, t) => { window.sent.push(m); send(m, t); };
  });
  const canvas = await page.locator('a2c-playground canvas.cartpole').boundingBox();
  const { axle, tip } = (await stateOf(page)).cartpole;
  const midY = canvas.y + (axle.y + tip.y) / 2;
  await page.mouse.click(canvas.x + (axle.x + tip.x) / 2 + 40, midY);
  await page.mouse.click(canvas.x + (axle.x + tip.x) / 2 - 40, midY);
  const pokes = await page.evaluate(() => window.sent.filter((m) => m.type === 'poke').map((m) => m.direction));
  assert.deepEqual(pokes, [-1, 1]);
  // Playing: holding → pushes right every step, so the pole soon falls.
  await button(page, 'playYourself').click();
  await until(page, (s) => s.policy === 'play', 5_000, 'expected play mode');
  await page.keyboard.down('ArrowRight');
  const played = await until(page, (s) => /^You: \d+/.test(s.score), 10_000, 'expected the episode to end');
  await page.keyboard.up('ArrowRight');
  assert.match(played.score, /^You: \d+ \(the pole fell\)\. The agent from the same start: \d+\.$/);
  assert.equal(played.metrics.global_step, trained.metrics.global_step, 'watching and playing learn nothing');
  assert.equal(played.metrics.updates, trained.metrics.updates);
  await button(page, 'stopPolicy').click();
  await until(page, (s) => s.policy === null, 5_000, 'expected training mode back');
  await button(page, 'train').click();
  await until(page, (s) => s.running && s.metrics.updates > trained.metrics.updates, 10_000, 'expected training to go on');
  assert.deepEqual(problems, []);
  await page.close();
});

// Env 0's steps per second as drawn, over `ms`: the steps its return gained
// between polls that saw the same episode, over the time they spanned.
async function drawnRate(page, ms) {
  let steps = 0;
  let time = 0;
  let last = null;
  const end = Date.now() + ms;
  while (Date.now() < end) {
    const row = (await stateOf(page)).envRow;
    const now = performance.now();
    if (last && row && row.episode === last.row.episode && row.ret > last.row.ret) {
      steps += row.ret - last.row.ret;
      time += now - last.now;
    }
    last = { row, now };
    await page.waitForTimeout(100);
  }
  return (steps / time) * 1000;
}

test('play yourself goes at half speed, or real time when chosen; a wrong pace is refused and changes nothing', TIMEOUT, async () => {
  const { page, problems } = await open();
  await page.evaluate(collectErrors);
  await stepN(page, 1);
  await button(page, 'playYourself').click();
  await until(page, (s) => s.policy === 'play' && s.envRow !== null, 5_000, 'expected play mode');
  assert.equal(await page.locator('a2c-playground [data-ref="playPace"]').inputValue(), '0.5');
  assert.match(await shadowText(page, 'cartTitle'), /^You are playing: ← → push the cart$/);
  const half = await drawnRate(page, 3000);
  // Half of CartPole's real time, 50 steps/s; the margin is for a busy machine.
  assert.ok(half > 17 && half < 33, `play ran ${half.toFixed(1)} steps/s at half speed`);
  await page.locator('a2c-playground [data-ref="playPace"]').selectOption('1');
  const real = await drawnRate(page, 3000);
  assert.ok(real > 35 && real < 65, `play ran ${real.toFixed(1)} steps/s in real time`);
  await page.evaluate(() => document.querySelector('a2c-playground').playYourself({ pace: 2 }));
  await page.waitForFunction(() => window.a2cErrors.length > 0, null, { timeout: 5_000 });
  assert.deepEqual(await page.evaluate(() => window.a2cErrors), ['pace must be one of 0.5, 1 (times real time), got 2']);
  assert.equal(await page.locator('a2c-playground [data-ref="playPace"]').inputValue(), '1', 'the pace stays');
  assert.deepEqual(problems, []);
  await page.close();
});

test('on a touch screen the play text names the push buttons, not the arrow keys', TIMEOUT, async () => {
  const phone = await launch({ width: 390, height: 1600, hasTouch: true, isMobile: true });
  try {
    const { page, problems } = await openPage(phone.context, site.server.url);
    await page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 20_000 });
    await stepN(page, 1);
    await button(page, 'playYourself').tap();
    await until(page, (s) => s.policy === 'play', 5_000, 'expected play mode');
    assert.equal(await shadowText(page, 'cartTitle'), 'You are playing: hold ◀ ▶ below to push the cart');
    assert.match(await shadowText(page, 'policyHint'), /tap beside the pole.*hold the push buttons/);
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await phone.close();
  }
});
