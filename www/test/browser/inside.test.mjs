// Looking inside the networks, in headless Chromium against the built site
// (www/dist): the "Inside one update" table shows the trainer's own
// lastUpdate(), the value and policy maps redraw while training, and a
// solved agent's scatter has completed returns.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { launch, openPage, stateOf, until } from './browser.mjs';
import { lossNumber } from '../../src/inside/update-table.js';
import { siteAndBrowser } from './site.mjs';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 120_000 };
// The table prints 3 decimals (inside/update-table.js DIGITS).
const PRINTED = 0.0005 + 1e-6;

const site = siteAndBrowser({ width: 1280, height: 1400 });

async function open(url = site.server.url, context = site.browser.context) {
  const opened = await openPage(context, url);
  await opened.page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 20_000 });
  return opened;
}

const shadow = (page, selector) => page.locator(`a2c-playground ${selector}`);
// The text the element shows (its shadow root's, as rendered).
const shownText = (page) => page.evaluate(() => [...document.querySelector('a2c-playground').shadowRoot.children].map((c) => c.innerText ?? '').join('\n'));

async function openUpdatePanel(page) {
  await shadow(page, 'details[data-panel="update"] > summary').click();
}

// The table's rows beside lastUpdate()'s arrays, read in the page once both
// show the same update.
function tableAndBatch(page) {
  return page.evaluate(async () => {
    const el = document.querySelector('a2c-playground');
    const batch = await el.lastUpdate();
    const rows = [...el.shadowRoot.querySelectorAll('table.update tbody tr')].map((tr) => ({
      index: Number(tr.dataset.index),
      cls: tr.className,
      cells: [...tr.cells].map((td) => td.textContent),
    }));
    const arrays = {};
    for (const k of ['actions', 'rewards', 'values', 'deltas', 'advantages', 'normalized_advantages', 'returns', 'log_probs', 'terminated', 'truncated', 'next_values']) arrays[k] = Array.from(batch[k]);
    return { batch: { n_envs: batch.n_envs, n_steps: batch.n_steps, losses: batch.losses, ...arrays }, rows, loss: el.shadowRoot.querySelector('[data-ref="updateLoss"]').textContent, updates: el.debugState.metrics.updates };
  });
}

// Columns of the table (inside/update-table.js COLUMNS) and the arrays they print.
const NUMERIC = { 4: 'rewards', 5: 'values', 6: 'deltas', 7: 'advantages', 8: 'normalized_advantages', 9: 'returns', 10: 'log_probs' };

function checkTable({ batch, rows }, envShown) {
  const expected = envShown === 'all' ? batch.n_envs * batch.n_steps : batch.n_steps;
  assert.equal(rows.length, expected, 'one row per step of the env(s) shown');
  for (const row of rows) {
    const i = row.index;
    assert.equal(Number(row.cells[0]), i % batch.n_envs, 'env column');
    assert.equal(Number(row.cells[1]), Math.floor(i / batch.n_envs), 't column');
    assert.equal(row.cells[3].includes('right'), batch.actions[i] === 1, `row ${i}: the action`);
    for (const [col, key] of Object.entries(NUMERIC)) {
      const shown = Number(row.cells[col]);
      assert.ok(Math.abs(shown - batch[key][i]) <= PRINTED, `row ${i}, ${key}: the table shows ${row.cells[col]}, lastUpdate() has ${batch[key][i]}`);
    }
    if (batch.terminated[i]) {
      assert.ok(row.cls.includes('fell'));
      assert.match(row.cells[11], /^pole fell: no bootstrap/);
    } else if (batch.truncated[i]) {
      assert.ok(row.cls.includes('time'));
      assert.match(row.cells[11], /^time limit: bootstrapped from V\(final obs\) = /);
      assert.ok(Math.abs(Number(row.cells[11].split('= ')[1]) - batch.next_values[i]) <= PRINTED);
    }
  }
}

test("the update table shows lastUpdate()'s numbers, and Step shows exactly one more update", TIMEOUT, async () => {
  const { page, problems } = await open();
  await openUpdatePanel(page);
  assert.match(await shadow(page, '[data-ref="updateSummary"]').textContent(), /No update yet/);
  let seen = null;
  let fell = false;
  for (let k = 1; k <= 12 && !(fell && k > 2); k++) {
    await shadow(page, 'button[data-ref="step"]').click();
    await until(page, (s) => s.metrics.updates === k, 10_000, `expected update ${k}`);
    await page.waitForFunction((n) => {
      const root = document.querySelector('a2c-playground').shadowRoot;
      return root.querySelectorAll('table.update tbody tr').length > 0 && root.querySelector('[data-ref="updateLoss"]').textContent !== '' && document.querySelector('a2c-playground').debugState.metrics.updates === n;
    }, k, { timeout: 10_000 });
    await page.waitForTimeout(100);
    seen = await tableAndBatch(page);
    assert.equal(seen.updates, k, 'Step made exactly one update');
    checkTable(seen, 'all');
    fell ||= seen.batch.terminated.some((t) => t === 1);
    const l = seen.batch.losses;
    const formula = seen.loss.split('\n')[0];
    assert.ok(formula.endsWith(`= ${lossNumber(l.total_loss)}`) && formula.includes(lossNumber(l.policy_loss)) && formula.includes(lossNumber(l.value_term)),
      `the loss line puts in this update's numbers: ${formula}`);
  }
  assert.ok(fell, 'a pole fell in one of the updates, and its row was marked');
  // One env at a time.
  await shadow(page, 'select[data-ref="updateEnv"]').selectOption('1');
  await page.waitForFunction(() => document.querySelector('a2c-playground').shadowRoot.querySelectorAll('table.update tbody tr').length > 0);
  const one = await tableAndBatch(page);
  checkTable(one, 1);
  assert.ok(one.rows.every((r) => r.cells[0] === '1'));
  assert.deepEqual(problems, []);
  await page.close();
});

test('with several critic steps, the loss line lists each one and Step says how many gradient steps it takes', TIMEOUT, async () => {
  const { page, problems } = await open(`${site.server.url}#preset=critic-too-slow-fixed`);
  await until(page, (s) => s.config.critic_updates > 1, 10_000, 'expected critic-too-slow-fixed');
  await openUpdatePanel(page);
  await shadow(page, 'button[data-ref="step"]').click();
  await page.waitForFunction(() => /critic_updates/.test(document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="updateLoss"]').textContent), null, { timeout: 10_000 });
  const { batch, loss } = await tableAndBatch(page);
  const k = (await stateOf(page)).config.critic_updates;
  const steps = await page.evaluate(() => document.querySelector('a2c-playground').lastUpdate().then((u) => u.value_step_losses));
  assert.equal(steps.length, k, 'one value loss per critic step');
  assert.ok(loss.includes(`critic_updates = ${k}: ${k} steps on c1·L_V first (their L_V: ${steps.map(lossNumber).join(', ')})`), loss);
  assert.equal(batch.n_envs * batch.n_steps, (await stateOf(page)).metrics.global_step);
  assert.match(await shadow(page, 'button[data-ref="step"]').getAttribute('title'), new RegExp(`${k + 1} gradient steps`));
  assert.deepEqual(problems, []);
  await page.close();
});

test('with whole episodes the table shows each env\'s episode from t = 0, and the form greys out n_steps', TIMEOUT, async () => {
  const { page, problems } = await open(`${site.server.url}#preset=reinforce-baseline`);
  await until(page, (s) => s.config.advantage === 'mc_baseline', 10_000, 'expected reinforce-baseline');
  await openUpdatePanel(page);
  await shadow(page, 'button[data-ref="step"]').click();
  await page.waitForFunction(() => /whole episode/.test(document.querySelector('a2c-playground').shadowRoot.querySelector('[data-ref="updateSummary"]').textContent), null, { timeout: 20_000 });
  const seen = await page.evaluate(async () => {
    const el = document.querySelector('a2c-playground');
    const batch = await el.lastUpdate();
    const rows = [...el.shadowRoot.querySelectorAll('table.update tbody tr')].map((tr) => ({ index: Number(tr.dataset.index), cells: [...tr.cells].map((td) => td.textContent) }));
    return { n_steps: batch.n_steps, lengths: Array.from(batch.episode_lengths), returns: Array.from(batch.returns), rows };
  });
  assert.equal(seen.n_steps, null);
  const total = seen.lengths.reduce((s, n) => s + n, 0);
  assert.equal(seen.rows.length, total, 'one row per step of every episode');
  let i = 0;
  seen.lengths.forEach((len, e) => {
    for (let t = 0; t < len; t++, i++) {
      const row = seen.rows[i];
      assert.deepEqual([row.index, row.cells[0], row.cells[1]], [i, String(e), String(t)], `env ${e}, step ${t}`);
      assert.ok(Math.abs(Number(row.cells[9]) - seen.returns[i]) <= PRINTED, `row ${i}: R_t = G_t`);
    }
    assert.match(seen.rows[i - 1].cells[11], /the episode ends, G_t = r_t/);
  });
  await shadow(page, 'details[data-panel="settings"] > summary').click();
  const nSteps = shadow(page, 'input[name="n_steps"]');
  assert.equal(await nSteps.isDisabled(), true, 'n_steps is greyed out');
  assert.match(await shadow(page, '#field-n_steps-doc').textContent(), /Greyed out: advantage "mc_baseline" learns from one whole episode per env/);
  await page.screenshot({ path: `${RESULTS}inside-whole-episodes.png`, fullPage: true });
  await shadow(page, 'select[name="advantage"]').selectOption('gae');
  await page.waitForFunction(() => !document.querySelector('a2c-playground').shadowRoot.querySelector('input[name="n_steps"]').disabled, null, { timeout: 5_000 });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the value and policy maps redraw while training, with env 0 marked', TIMEOUT, async () => {
  const { page, problems } = await open();
  await shadow(page, 'button[data-ref="train"]').click();
  const first = await until(page, (s) => s.mapDraws >= 1 && s.metrics.updates > 0, 10_000, 'expected a first map');
  const later = await until(page, (s) => s.mapDraws >= first.mapDraws + 3, 6_000, 'expected the maps to redraw at least once a second');
  assert.ok(later.running);
  const look = await page.evaluate(() => {
    const root = document.querySelector('a2c-playground').shadowRoot;
    const canvas = root.querySelector('canvas[data-ref="mapPolicy"]');
    const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4 * 97) colours.add(`${data[i]},${data[i + 1]},${data[i + 2]}`);
    return { colours: colours.size, marker: !root.querySelector('[data-ref="mapPolicyMarker"]').hidden, lo: root.querySelector('[data-ref="mapValueLo"]').textContent };
  });
  assert.ok(look.colours > 5, `the policy map has ${look.colours} colours`);
  assert.ok(look.marker, "env 0's state is marked");
  assert.match(look.lo, /^-?\d+\.\d\d$/);
  // The other slice, and a slider, draw afresh.
  await shadow(page, 'select[data-ref="mapPlane"]').selectOption('x');
  const drawn = (await stateOf(page)).mapDraws;
  await until(page, (s) => s.mapDraws > drawn, 5_000, 'expected the x × ẋ slice drawn');
  assert.match(await shadow(page, '[data-ref="mapFixedALabel"]').textContent(), /^θ = /);
  await shadow(page, 'button[data-ref="train"]').click();
  assert.deepEqual(problems, []);
  await page.close();
});

test("a solved agent's scatter has completed returns, marked apart; screenshots", TIMEOUT, async () => {
  const { page, problems } = await open();
  await page.evaluate(() => document.querySelector('a2c-playground').setAttribute('speed', 'max'));
  await openUpdatePanel(page);
  await shadow(page, 'button[data-ref="train"]').click();
  const solved = await until(page, (s) => s.metrics.mean_reward >= 475, 90_000, 'expected fast to solve');
  await until(page, (s) => s.scatterCompleted > 0, 10_000, 'expected completed returns in the scatter');
  // Where the 100-episode mean passed 475, the explained-variance chart has a mark.
  const marked = await until(page, (s) => s.chartRefs.ev_cosine.includes('solved'), 10_000, 'expected the solved step marked on the explained-variance chart');
  assert.ok(marked.metrics.solved_at > 0 && marked.metrics.solved_at <= solved.metrics.global_step, `solved_at ${marked.metrics.solved_at}`);
  assert.ok(solved.scatterPoints > 0);
  assert.match(await shadow(page, 'section[data-panel="scatter"] .legend').textContent(), /completed/);
  assert.match(await shadow(page, '[data-ref="ev"]').textContent(), /^-?\d+\.\d\d$/);
  assert.doesNotMatch(await shownText(page), /-0\.00\b|−0\.00\b/, 'no signed zero anywhere');
  const wide = await page.evaluate(() => {
    const root = document.querySelector('a2c-playground').shadowRoot;
    const box = root.querySelector('.table-scroll');
    return { cut: box.scrollWidth > box.clientWidth + 1, cue: !root.querySelector('[data-ref="updateScrollCue"]').hidden };
  });
  assert.equal(wide.cue, wide.cut, 'the scroll cue shows exactly when columns are cut off');
  await shadow(page, 'button[data-ref="train"]').click();
  await page.waitForTimeout(600);
  await mkdir(RESULTS, { recursive: true });
  await page.screenshot({ path: `${RESULTS}inside-desktop.png`, fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
  // A phone, in the dark: nothing wider than the screen; the table scrolls in its panel.
  const phone = await launch({ width: 390, height: 844, colorScheme: 'dark' });
  try {
    const { page: small } = await open(site.server.url, phone.context);
    await shadow(small, 'details[data-panel="update"] > summary').click();
    await shadow(small, 'button[data-ref="step"]').click();
    await small.waitForFunction(() => document.querySelector('a2c-playground').shadowRoot.querySelectorAll('table.update tbody tr').length > 0, null, { timeout: 10_000 });
    const layout = await small.evaluate(() => {
      const box = document.querySelector('a2c-playground').shadowRoot.querySelector('.table-scroll');
      return { page: document.documentElement.scrollWidth, width: innerWidth, inner: box.scrollWidth, outer: box.clientWidth };
    });
    assert.ok(layout.page <= layout.width, `the page is ${layout.page} px wide on a ${layout.width} px screen`);
    assert.ok(layout.inner > layout.outer, 'the table scrolls inside its panel');
    // …and says so above it, where the cut-off columns are named.
    const cue = shadow(small, '[data-ref="updateScrollCue"]');
    await cue.waitFor({ state: 'visible', timeout: 5_000 });
    assert.match(await cue.textContent(), /scroll it sideways for δ_t, Â_t, R_t and log π/);
    const cueBox = await cue.boundingBox();
    assert.ok(cueBox.x >= 0 && cueBox.x + cueBox.width <= layout.width, 'the cue itself is on the screen');
    await small.waitForTimeout(600);
    await small.screenshot({ path: `${RESULTS}inside-phone-dark.png`, fullPage: true });
    await small.close();
  } finally {
    await phone.close();
  }
});
