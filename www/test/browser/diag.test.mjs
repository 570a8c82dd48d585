// Clipping made visible (the max_grad_norm line and grad_clip_fraction), the
// coupling lesson's grad_cosine beside its rewards, and both gradient steps'
// per-layer norms, in headless Chromium against the built site (www/dist).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { openPage, until, launch, afterFrames } from './browser.mjs';
import { siteAndBrowser, stepN } from './site.mjs';

const TIMEOUT = { timeout: 120_000 };
const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));

const site = siteAndBrowser({ width: 1280, height: 2400 });

async function open(context = site.browser.context) {
  const opened = await openPage(context, site.server.url);
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 20_000 });
  return opened;
}

const shadowText = (page, ref) => page.locator(`a2c-playground [data-ref="${ref}"]`).textContent();
const watchShown = (page) => page.locator('a2c-playground [data-ref="noteWatch"]').isVisible();

async function runPreset(page, preset) {
  await page.locator('a2c-playground select[data-ref="preset"]').selectOption(preset);
  await until(page, (s) => s.changed.length > 0 || s.formErrors.preset, 5_000, `expected preset ${preset} in the form`);
  await page.locator('a2c-playground button[data-ref="reset"]').click();
  return until(page, (s) => s.metrics.updates === 0 && s.changed.length === 0, 10_000, `expected a fresh ${preset} run`);
}

test('the gradient-norm chart draws max_grad_norm where it clips, and the clipped fraction', TIMEOUT, async () => {
  const { page, problems } = await open();
  await runPreset(page, 'seed');
  let state = await stepN(page, 15);
  assert.equal(state.config.max_grad_norm, 0.5);
  const fraction = state.metrics.grad_clip_fraction;
  assert.ok(fraction >= 0 && fraction <= 1, `grad_clip_fraction ${fraction}`);
  state = await until(page, (s) => s.chartPoints.grad_norm >= 15 && s.chartRefs.grad_norm.length > 0, 5_000, 'expected the max_grad_norm line');
  assert.deepEqual(state.chartRefs.grad_norm, ['max_grad_norm 0.5']);
  assert.match(await shadowText(page, 'clipHint'), /^max_grad_norm 0\.5: .*grad_clip_fraction \(right axis\): \d+% of the last 100/);
  await mkdir(RESULTS, { recursive: true });
  await page.locator('a2c-playground [data-panel="grad_norm"]').screenshot({ path: `${RESULTS}diag-grad-norm-clipped.png` });
  // The coupling preset's 1e6 clips nothing: no line, and a fraction of 0.
  await runPreset(page, 'coupling-instability');
  state = await stepN(page, 10);
  assert.equal(state.config.max_grad_norm, 1e6);
  assert.equal(state.metrics.grad_clip_fraction, 0);
  // Exactly the new run's 10 points: until the chart is redrawn it shows the last run's 15.
  state = await until(page, (s) => s.chartPoints.grad_norm === 10, 5_000, 'expected the chart redrawn');
  assert.deepEqual(state.chartRefs.grad_norm, []);
  assert.match(await shadowText(page, 'clipHint'), /^max_grad_norm 1000000: .* 0% of the last 100/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the coupling lesson plots grad_cosine beside the rewards; its remedy says why there is none', TIMEOUT, async () => {
  const { page, problems } = await open();
  await runPreset(page, 'seed');
  assert.equal(await watchShown(page), false, 'no lesson, no grad_cosine panel');
  await runPreset(page, 'coupling-instability');
  assert.equal(await watchShown(page), true);
  await page.locator('a2c-playground select[data-ref="speed"]').selectOption('max');
  await page.locator('a2c-playground button[data-ref="train"]').click();
  let state = await until(page, (s) => s.metrics.global_step >= 60_000 && s.chartPoints.coupling > 50, 90_000, 'expected the run to train and the panel to draw');
  await page.locator('a2c-playground button[data-ref="train"]').click();
  state = await until(page, (s) => !s.running, 5_000, 'expected the run paused');
  assert.equal(typeof state.metrics.grad_cosine, 'number');
  assert.match(await shadowText(page, 'noteWatchHint'), /measured every 10 updates on the shared trunk/);
  await mkdir(RESULTS, { recursive: true });
  await page.locator('a2c-playground section.note').screenshot({ path: `${RESULTS}diag-coupling-note.png` });
  await page.screenshot({ path: `${RESULTS}diag-coupling-page.png` });
  // The remedy shares nothing: the panel stays, and says so.
  await page.locator('a2c-playground button[data-ref="applyRemedy"]').click();
  state = await until(page, (s) => s.config.architecture === 'separate' && s.metrics.updates > 0, 10_000, 'expected the remedy to train');
  assert.equal(await watchShown(page), true);
  assert.match(await shadowText(page, 'noteWatchHint'), /separate networks: no parameter receives both gradients/);
  assert.equal(state.metrics.grad_cosine, null);
  // Another lesson, on separate networks, has no grad_cosine panel.
  await page.locator('a2c-playground select[data-ref="preset"]').selectOption('entropy-collapse');
  await until(page, (s) => s.note !== null, 5_000, 'expected the entropy note');
  assert.equal(await watchShown(page), false);
  assert.deepEqual(problems, []);
  await page.close();
});

test('with several critic steps the per-layer panel shows the policy step and the value step', TIMEOUT, async () => {
  const { page, problems } = await open();
  await runPreset(page, 'critic-too-slow-fixed');
  const state = await stepN(page, 3);
  assert.equal(state.config.critic_updates, 5);
  const layers = Object.keys(state.metrics.layer_grad_norms);
  assert.deepEqual(Object.keys(state.metrics.value_layer_grad_norms), layers);
  await afterFrames(page, 3);
  const labels = await page.locator('a2c-playground .layers .label').allTextContents();
  assert.deepEqual(labels, layers.flatMap((l) => [`${l} · policy step`, `${l} · value step`]));
  const values = await page.locator('a2c-playground .layers b').allTextContents();
  // The policy step leaves the critic's layers at 0, the value step the actor's.
  layers.forEach((l, i) => {
    const [policy, value] = [values[2 * i], values[2 * i + 1]];
    assert.equal(policy === '0', l.startsWith('critic'), `${l} policy step: ${policy}`);
    assert.equal(value === '0', l.startsWith('actor'), `${l} value step: ${value}`);
  });
  assert.match(await shadowText(page, 'layersTitle'), /the policy step and, below it, the last value step/);
  await mkdir(RESULTS, { recursive: true });
  await page.locator('a2c-playground [data-ref="layers"]').screenshot({ path: `${RESULTS}diag-layers.png` });
  // One step per update: one bar per layer, named by the layer alone.
  await runPreset(page, 'seed');
  const one = await stepN(page, 2);
  await afterFrames(page, 3);
  assert.deepEqual(await page.locator('a2c-playground .layers .label').allTextContents(), Object.keys(one.metrics.layer_grad_norms));
  assert.deepEqual(one.metrics.value_layer_grad_norms, {});
  assert.deepEqual(problems, []);
  await page.close();
});

test('the coupling panel on a phone, dark', TIMEOUT, async () => {
  const browser = await launch({ width: 390, height: 2400, colorScheme: 'dark' });
  try {
    const { page, problems } = await open(browser.context);
    await runPreset(page, 'coupling-instability');
    await page.locator('a2c-playground select[data-ref="speed"]').selectOption('max');
    await page.locator('a2c-playground button[data-ref="train"]').click();
    await until(page, (s) => s.metrics.global_step >= 20_000 && s.chartPoints.coupling > 20, 60_000, 'expected the panel drawn');
    await page.locator('a2c-playground button[data-ref="train"]').click();
    await until(page, (s) => !s.running, 5_000, 'expected the run paused');
    await mkdir(RESULTS, { recursive: true });
    await page.locator('a2c-playground section.note').screenshot({ path: `${RESULTS}diag-coupling-phone-dark.png` });
    await page.locator('a2c-playground [data-panel="grad_norm"]').screenshot({ path: `${RESULTS}diag-grad-norm-phone-dark.png` });
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});
