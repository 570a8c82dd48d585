import { test } from 'node:test';
import assert from 'node:assert/strict';
import { configFromPairs, isConfigName } from '../src/settings/pairs.js';
import { parseList, layoutFrom, CHARTS } from '../src/elements/layout.js';

const FIELDS = [
  { name: 'n_envs', type: 'int' },
  { name: 'entropy_coef', type: 'float' },
  { name: 'actor_lr', type: 'float', nullable: true },
  { name: 'normalize_advantage', type: 'bool' },
  { name: 'optimizer', type: 'choice', choices: ['adam', 'rmsprop'] },
  { name: 'seed', type: 'int' },
];

test('attribute text becomes config values of each field type', () => {
  const config = configFromPairs([
    ['preset', 'seed'], ['seed', '3'], ['entropy_coef', '0.05'], ['actor_lr', 'off'],
    ['normalize_advantage', 'false'], ['optimizer', 'rmsprop'], ['class', 'wide'], ['id', 'a'],
  ], FIELDS);
  assert.deepEqual(config, { preset: 'seed', seed: 3, entropy_coef: 0.05, actor_lr: null, normalize_advantage: false, optimizer: 'rmsprop' });
});

test('text that does not parse, and a misspelt field, stay text for the validator to reject', () => {
  const config = configFromPairs([['n_envs', 'eight'], ['normalize_advantage', 'yes'], ['entropy_cof', '0.1'], ['n_envs_x', '2']], FIELDS);
  assert.deepEqual(config, { n_envs: 'eight', normalize_advantage: 'yes', entropy_cof: '0.1', n_envs_x: '2' });
});

test('a prototype key is a key like any other, for the validator to reject', () => {
  const config = configFromPairs([['__proto__', '1'], ['n_envs', '2']], FIELDS);
  assert.deepEqual(Object.keys(config), ['__proto__', 'n_envs']);
  assert.equal(Object.getPrototypeOf(config), Object.prototype);
  assert.equal(JSON.stringify(config), '{"__proto__":"1","n_envs":2}');
  assert.equal({}.n_envs, undefined);
});

test('only field names and names with an underscore count as config', () => {
  const names = FIELDS.map((f) => f.name);
  assert.ok(isConfigName('n_envs', names));
  assert.ok(isConfigName('gama_x', names));
  assert.ok(!isConfigName('style', names));
  assert.ok(!isConfigName('data-x', names));
});

test('comma lists accept known names and name the unknown ones', () => {
  assert.deepEqual([...parseList(' reward, scatter ,', CHARTS, 'charts').names], ['reward', 'scatter']);
  assert.match(parseList('reward,rewards,x', CHARTS, 'charts').error, /^charts: "rewards", "x" are not one of cartpole, reward/);
});

test('controls, charts and hide choose what is hidden', () => {
  const names = FIELDS.map((f) => f.name);
  const none = layoutFrom({ controls: 'none', charts: 'reward,cartpole', hide: 'stats,n_envs' }, names);
  assert.deepEqual(none.errors, []);
  for (const p of ['controls', 'settings', 'share', 'policy', 'losses', 'scatter', 'diagnostics', 'stats']) assert.ok(none.panels.has(p), p);
  assert.ok(!none.panels.has('reward') && !none.panels.has('cartpole'));
  assert.deepEqual([...none.fields], ['n_envs']);
  const full = layoutFrom({ controls: null, charts: null, hide: null }, names);
  assert.equal(full.panels.size + full.fields.size, 0);
  const bad = layoutFrom({ controls: 'some', charts: 'pie', hide: 'nothing' }, names);
  assert.equal(bad.errors.length, 3);
  assert.match(bad.errors[0], /^controls must be one of "full", "minimal", "none", got "some"/);
  assert.match(bad.errors[2], /^hide \(config fields or panels\): "nothing" is not one of/);
});

test('an attribute no element takes is named, with what the element takes; HTML\'s own and the config fields pass', async () => {
  const { unknownAttributes, unknownAttributesMessage } = await import('../src/settings/pairs.js');
  const { ELEMENT_ATTRIBUTES, RUN_ATTRIBUTES } = await import('../src/elements/element-attributes.js');
  const names = FIELDS.map((f) => f.name);
  const given = ['preset', 'seed', 'speed', 'sync-hash', 'optimizer', 'id', 'class', 'style', 'data-x', 'aria-label', 'onclick', 'bogus', 'entropy_cof', 'speeds', 'charts'];
  assert.deepEqual(unknownAttributes(given, ELEMENT_ATTRIBUTES, names), ['bogus', 'speeds']);
  // <a2c-run> draws no charts.
  assert.deepEqual(unknownAttributes(given, RUN_ATTRIBUTES, names), ['bogus', 'speeds', 'charts']);
  assert.match(unknownAttributesMessage('a2c-playground', ['bogus'], ELEMENT_ATTRIBUTES),
    /^<a2c-playground> takes no attribute "bogus": it takes preset, seed, speed, .*sync-hash, each config field by its name \(e\.g\. n_envs, lr\) and HTML's own \(id, class, style, data-\*, aria-\*, …\)\. It is ignored\.$/);
  assert.match(unknownAttributesMessage('a2c-run', ['a', 'b'], RUN_ATTRIBUTES), /^<a2c-run> takes no attribute "a", "b": .* They are ignored\.$/);
});
