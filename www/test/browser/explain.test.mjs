// The page explains itself, in headless Chromium against the built site
// (www/dist): every "What am I seeing?" disclosure and every setting's doc
// opens by keyboard, the lesson's captions quote their runs' presets, a
// misspelled preset says so once, and the A3C comparison with Reset and the
// remedy behave on every preset.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { siteAndBrowser, collectErrors } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 120_000 };

// The trainer itself, in Node: the presets the captions and runs must match.
const pkg = await import('../../pkg/a2c_playground.js');
pkg.initSync({ module: readFileSync(new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url)) });

const site = siteAndBrowser({ width: 1280, height: 1000 });

async function open(url = site.server.url, context = site.browser.context) {
  const opened = await openPage(context, url, { init: collectErrors });
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.loaded, null, { timeout: 20_000 });
  return opened;
}

const shadow = (page, selector) => page.locator(`a2c-playground ${selector}`);
// The text the element shows (its shadow root's, as rendered).
const shownText = (page) => page.evaluate(() => [...document.querySelector('a2c-playground').shadowRoot.children].map((c) => c.innerText ?? '').join('\n'));

test('every "What am I seeing?" disclosure, every panel and every setting\'s doc opens by keyboard', TIMEOUT, async () => {
  const { page, problems } = await open();
  const panels = ['cartpole', 'reward', 'seeds', 'losses', 'entropy', 'grad_norm', 'sps', 'compare', 'scatter', 'diagnostics', 'maps', 'update'];
  // The collapsible panels first, so the disclosures inside them can be reached.
  for (const selector of ['details[data-panel="update"]', 'details.settings', 'details.differences']) {
    const details = shadow(page, selector);
    const wasOpen = await details.evaluate((d) => d.open);
    await details.locator(':scope > summary').focus();
    await page.keyboard.press('Enter');
    assert.equal(await details.evaluate((d) => d.open), !wasOpen, `Enter toggles ${selector}`);
    if (wasOpen) await page.keyboard.press('Enter');
  }
  const explained = await shadow(page, 'details.explain').evaluateAll((all) => all.map((d) => d.dataset.explain));
  assert.deepEqual([...explained].sort(), [...panels].sort(), 'one disclosure per panel');
  for (const id of explained) {
    const details = shadow(page, `details.explain[data-explain="${id}"]`);
    await details.locator('summary').focus();
    await page.keyboard.press('Enter');
    assert.ok(await details.evaluate((d) => d.open), `${id}: Enter opens it`);
    const text = await details.locator('p').innerText();
    const sentences = text.split(/[.;](\s|$)/).filter((s) => s.trim().length > 10).length;
    assert.ok(sentences >= 2 && text.length < 900, `${id}: ${sentences} sentences, ${text.length} characters`);
  }
  // The settings' docs: "?" by keyboard shows the doc, and again hides it.
  const toggles = shadow(page, '.fields button.doc-toggle');
  const count = await toggles.count();
  assert.ok(count > 20, `${count} settings have a doc button`);
  for (let i = 0; i < count; i++) {
    const toggle = toggles.nth(i);
    const doc = shadow(page, `#${await toggle.getAttribute('aria-controls')}`);
    await toggle.focus();
    await page.keyboard.press(i % 2 ? 'Space' : 'Enter');
    assert.ok(await doc.isVisible(), `${await toggle.getAttribute('aria-label')} shows its doc`);
    assert.equal(await toggle.getAttribute('aria-expanded'), 'true');
  }
  assert.match(await shadow(page, '#field-gae_lambda-doc').innerText(), /\S{3,}/);
  await toggles.first().focus();
  await page.keyboard.press('Enter');
  assert.ok(!(await shadow(page, `#${await toggles.first().getAttribute('aria-controls')}`).isVisible()), 'pressed again, the doc hides');
  await mkdir(RESULTS, { recursive: true });
  await page.screenshot({ path: `${RESULTS}explained.png`, fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the playground page starts at ×5, with max one click away; the element alone starts at max', TIMEOUT, async () => {
  const { page } = await open();
  assert.equal(await shadow(page, 'select[data-ref="speed"]').inputValue(), '5');
  await shadow(page, 'button[data-ref="speedMax"]').click();
  assert.equal(await shadow(page, 'select[data-ref="speed"]').inputValue(), 'max');
  assert.ok(await shadow(page, 'button[data-ref="speedMax"]').isHidden(), 'at max, the button goes');
  await page.close();
  const embedded = await open(`${site.server.url}embed.html`);
  assert.equal(await shadow(embedded.page, 'select[data-ref="speed"]').inputValue(), 'max');
  await embedded.page.close();
});

// A caption's quoted setting, read back: "200,000" → 200000, "tanh" → "tanh".
function readBack(text, like) {
  return typeof like === 'number' ? Number(text.replace(/,/g, '')) : text;
}

test("the lesson's captions quote their runs' presets", TIMEOUT, async () => {
  const tall = await launch({ width: 1280, height: 6000 });
  try {
    const { page, problems } = await openPage(tall.context, `${site.server.url}examples/lesson.html`);
    await page.waitForFunction(() => [...document.querySelectorAll('a2c-run')].every((el) => el.config), null, { timeout: 30_000 });
    // Each run, and what the captions of the figures showing it quote: a
    // figure shows the run it holds, or the one its <a2c-figure>s name.
    const runs = await page.evaluate(() => [...document.querySelectorAll('a2c-run')].map((run) => ({
      preset: run.getAttribute('preset'),
      config: run.config,
      quoted: [...document.querySelectorAll('figure')]
        .filter((f) => f.querySelector(`#${run.id}, a2c-figure[run="${run.id}"]`))
        .flatMap((f) => [...f.querySelectorAll('figcaption [data-field]')].map((s) => [s.dataset.field, s.textContent])),
    })));
    const quoting = await page.evaluate(() => [...document.querySelectorAll('figure')].filter((f) => f.querySelector('figcaption [data-field]'))
      .map((f) => new Set([...f.querySelectorAll('a2c-run, a2c-figure[run]')].map((el) => el.id || el.getAttribute('run'))).size));
    assert.deepEqual(quoting, [1, 1, 1], 'three captions quote settings, each of one run');
    assert.equal(runs.length, 3);
    for (const [i, run] of runs.entries()) {
      const preset = pkg.presetConfig(run.preset);
      assert.deepEqual({ ...run.config, seed: preset.seed }, preset, `run ${i + 1} trains its preset ${run.preset}`);
      assert.ok(run.quoted.length >= 4, `run ${i + 1}'s captions quote its settings`);
      for (const [field, text] of run.quoted) {
        assert.ok(field in preset, `run ${i + 1}: ${field} is a setting`);
        assert.equal(readBack(text, preset[field]), preset[field], `run ${i + 1} (${run.preset}): a caption says ${field} = ${text}`);
      }
    }
    // The remedy is "the agent of figure 3" with an entropy schedule: nothing else differs.
    const [, collapse, remedy] = runs.map((r) => pkg.presetConfig(r.preset));
    const differing = Object.keys(remedy).filter((k) => JSON.stringify(remedy[k]) !== JSON.stringify(collapse[k]));
    assert.ok(differing.every((k) => k.startsWith('entropy_')), `the remedy differs from the failure in ${differing}`);
    assert.deepEqual(problems, []);
    await page.close();
  } finally {
    await tall.close();
  }
});

test('a misspelled preset says so once, where the author looks, and keeps the form', TIMEOUT, async () => {
  const cases = [
    { url: `${site.server.url}embed.html?preset=entropy_collapse&seed=1`, name: 'entropy_collapse' },
    { url: `${site.server.url}embed.html?preset=nosuch`, name: 'nosuch' },
    { url: `${site.server.url}#preset=nosuch`, name: 'nosuch' },
  ];
  for (const { url, name } of cases) {
    const { page, problems } = await open(url);
    const expected = (() => {
      try {
        pkg.validateConfig({ preset: name });
      } catch (error) {
        return error.message;
      }
      return assert.fail(`preset ${name} was accepted`);
    })();
    await page.waitForFunction((m) => document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="status"]').textContent === m, expected, { timeout: 10_000 });
    const state = await stateOf(page);
    assert.equal(state.config, null, `${url}: nothing runs`);
    assert.deepEqual(Object.keys(state.formErrors), ['preset'], `${url}: only the preset is wrong`);
    assert.equal(state.note, null, `${url}: no other preset's note`);
    const visible = await shownText(page);
    assert.equal(visible.split(expected).length - 1, 1, `${url}: the message is shown once`);
    for (const field of ['n_envs', 'lr', 'gamma']) {
      assert.notEqual(await shadow(page, `input[name="${field}"]`).inputValue(), '', `${url}: ${field} keeps a value`);
    }
    assert.ok(await shadow(page, 'button[data-ref="train"]').isDisabled(), `${url}: Train waits for a real preset`);
    assert.deepEqual(await page.evaluate(() => [...new Set(window.a2cErrors)]), [expected], `${url}: a2c-error carries the message`);
    assert.deepEqual(problems, []);
    if (name === 'nosuch' && url.includes('#')) {
      // Choosing a real preset from the menu clears it.
      await shadow(page, 'select[data-ref="preset"]').selectOption('seed');
      await until(page, (s) => Object.keys(s.formErrors).length === 0, 5_000, 'expected the form to be valid with preset seed');
    }
    await page.close();
  }
});

test('the A3C comparison with Reset and the remedy, on every preset', TIMEOUT, async () => {
  const { page, problems } = await open();
  await shadow(page, 'select[data-ref="compareChoice"]').selectOption('a3c');
  await until(page, (s) => s.compare !== null && s.config !== null, 10_000, 'expected a compared run');
  const presets = (await stateOf(page)).presets;
  for (const name of presets) {
    const preset = pkg.presetConfig(name);
    const comparable = preset.critic_updates === 1;
    // Compare on, pick the preset, press Reset.
    if ((await shadow(page, 'select[data-ref="compareChoice"]').inputValue()) !== 'a3c') {
      await shadow(page, 'select[data-ref="preset"]').selectOption('fast');
      await shadow(page, 'button[data-ref="reset"]').click();
      await until(page, (s) => s.config?.critic_updates === 1 && s.changed.length === 0, 10_000, 'expected fast');
      await shadow(page, 'select[data-ref="compareChoice"]').selectOption('a3c');
      await until(page, (s) => s.compare !== null, 10_000, 'expected a compared fast run');
    }
    await shadow(page, 'select[data-ref="preset"]').selectOption(name);
    if (!comparable) {
      await page.waitForFunction(() => document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="compareBlocked"]').textContent !== '', null, { timeout: 5_000 });
    }
    await shadow(page, 'button[data-ref="reset"]').click();
    const state = await until(page, (s) => s.config && s.config.critic_updates === preset.critic_updates && s.config.lr === preset.lr && s.changed.length === 0,
      10_000, `expected ${name} running after Reset`);
    assert.equal(await shadow(page, 'select[data-ref="preset"]').inputValue(), name, `${name}: the menu shows the preset that runs`);
    const k = preset.critic_updates;
    // REINFORCE trains no critic, whatever critic_updates says.
    const steps = preset.advantage === 'mc' ? /then one gradient step on L_π − c2·H \(the critic is not trained\)$/
      : k > 1 ? new RegExp(`then ${k + 1} gradient steps \\(${k} on the critic`) : /then one gradient step on L$/;
    assert.match(await shadow(page, 'button[data-ref="step"]').getAttribute('title'), steps, `${name}: Step says what it does`);
    assert.match(decodeURIComponent(await page.evaluate(() => location.hash)), new RegExp(`preset=${name}(&|$)`), `${name}: the address names it`);
    if (comparable) {
      assert.equal(state.compare, 4, `${name}: compared`);
    } else {
      assert.equal(state.compare, null, `${name}: runs alone`);
      assert.match(await shadow(page, '[data-ref="status"]').textContent(), new RegExp(`^${name} runs without the A3C comparison: critic_updates`));
      // The menu says why it is off.
      assert.ok(await shadow(page, 'select[data-ref="compareChoice"] option[value="a3c"]').isDisabled(), `${name}: the A3C choice is disabled`);
      assert.match(await shadow(page, '[data-ref="compareBlocked"]').textContent(), /^Not for these settings "A2C against A3C": critic_updates/);
    }
  }
  // The remedy of a failure that can be compared, to one that cannot: said beside the button.
  await shadow(page, 'select[data-ref="preset"]').selectOption('fast');
  await shadow(page, 'button[data-ref="reset"]').click();
  await until(page, (s) => s.config?.critic_updates === 1 && s.changed.length === 0, 10_000, 'expected fast');
  await shadow(page, 'select[data-ref="compareChoice"]').selectOption('a3c');
  await shadow(page, 'select[data-ref="preset"]').selectOption('coupling-instability');
  await shadow(page, 'button[data-ref="reset"]').click();
  await until(page, (s) => s.compare !== null && s.config?.max_grad_norm > 1000 && s.changed.length === 0, 10_000, 'expected coupling-instability compared');
  await shadow(page, 'button[data-ref="applyRemedy"]').click();
  const remedy = pkg.presetConfig('coupling-instability-fixed');
  const state = await until(page, (s) => s.running && s.config.critic_updates === remedy.critic_updates && s.config.max_grad_norm === remedy.max_grad_norm,
    10_000, 'expected the remedy to train');
  assert.equal(state.compare, null);
  assert.match(await shadow(page, '[data-ref="remedyNote"]').textContent(), /^coupling-instability-fixed runs without the A3C comparison/);
  assert.equal(await shadow(page, 'select[data-ref="preset"]').inputValue(), 'coupling-instability-fixed');
  // The legends show the latest values without a cursor on the charts.
  await until(page, (s) => s.metrics.episodes > 3, 10_000, 'expected episodes');
  await page.waitForTimeout(500);
  const legend = await shadow(page, '.chart[data-panel="entropy"] .u-legend .u-value').allTextContents();
  assert.ok(legend.length >= 2 && legend.every((v) => v !== '—' && v !== ''), `the entropy legend shows values: ${legend}`);
  await shadow(page, 'button[data-ref="train"]').click();
  assert.deepEqual(problems, []);
  await page.close();
});
