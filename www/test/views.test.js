import { test } from 'node:test';
import assert from 'node:assert/strict';
import { VIEW_NAMES, viewMarkup, unknownView } from '../src/figure/views.js';
import { TEMPLATE } from '../src/elements/template.js';
import { CHART_IDS, PLAIN_CHARTS } from '../src/charts/chart-specs.js';

const ids = (markup) => [...markup.matchAll(/\sid="([^"]+)"/g)].map((m) => m[1]);

test('a figure shows the views the task names, a view per chart only metric rows name, and no other', () => {
  const named = ['cartpole', 'reward', 'losses', 'entropy', 'entropy-coef', 'value', 'grad-norms', 'pg-variance', 'speed', 'scatter', 'inside', 'maps', 'seeds', 'note', 'settings', 'controls'];
  const plain = PLAIN_CHARTS.map((c) => c.id.replaceAll('_', '-'));
  assert.deepEqual(VIEW_NAMES, [...named.slice(0, 8), ...plain, ...named.slice(8)]);
  assert.ok(VIEW_NAMES.includes('approx-kl'));
  assert.equal(viewMarkup('compare'), null);
  assert.equal(viewMarkup(null), null);
  assert.equal(viewMarkup('__proto__'), null);
  assert.match(unknownView('rewards'), /^show must be one of cartpole, reward, .*controls, got "rewards"$/);
});

test('every view has the error box, unique ids, and labels that point at them', () => {
  for (const name of VIEW_NAMES) {
    const markup = viewMarkup(name);
    assert.match(markup, /data-ref="error"/, name);
    const own = ids(markup);
    assert.equal(new Set(own).size, own.length, `${name}: an id twice`);
    for (const [, target] of markup.matchAll(/\sfor="([^"]+)"/g)) assert.ok(own.includes(target), `${name}: label for "${target}"`);
  }
});

test('every view of the run\'s data says what it shows ("What am I seeing?")', () => {
  for (const name of VIEW_NAMES.filter((n) => !['note', 'settings', 'controls'].includes(n))) {
    assert.match(viewMarkup(name), /data-explain="/, name);
  }
});

test('the chart views hold their charts, and the playground holds every chart', () => {
  const charts = { reward: ['reward'], losses: ['losses'], entropy: ['entropy'], 'entropy-coef': ['entropy_coef'], value: ['ev_cosine'], 'grad-norms': ['grad_norm'], 'pg-variance': ['pg_variance'], speed: ['sps'], 'approx-kl': ['approx_kl'] };
  for (const [name, slots] of Object.entries(charts)) {
    assert.deepEqual([...viewMarkup(name).matchAll(/data-chart="([^"]+)"/g)].map((m) => m[1]), slots, name);
  }
  const all = [...TEMPLATE.matchAll(/data-chart="([^"]+)"/g)].map((m) => m[1]).sort();
  assert.deepEqual(all, [...CHART_IDS].sort());
  assert.deepEqual(all, ['approx_kl', 'compare', 'coupling', 'entropy', 'entropy_coef', 'ev_cosine', 'grad_norm', 'losses', 'pg_variance', 'reward', 'sps']);
});

test('the settings and the playground mark where the run\'s form goes', () => {
  for (const markup of [viewMarkup('settings'), TEMPLATE]) {
    assert.deepEqual([...markup.matchAll(/data-mount="([^"]+)"/g)].map((m) => m[1]).sort(), ['preset', 'seed', 'seedErr', 'settings']);
  }
});
