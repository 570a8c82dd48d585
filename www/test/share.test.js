import { test } from 'node:test';
import assert from 'node:assert/strict';
import { encodeRun, decodePairs } from '../src/lib/share.js';
import { configFromPairs } from '../src/lib/attributes.js';

const FIELDS = [
  { name: 'gamma', type: 'float' },
  { name: 'lr', type: 'float' },
  { name: 'actor_lr', type: 'float', nullable: true },
  { name: 'normalize_advantage', type: 'bool' },
  { name: 'optimizer', type: 'choice', choices: ['adam', 'rmsprop'] },
  { name: 'seed', type: 'int' },
];
const PRESET = { gamma: 0.99, lr: 0.0007, actor_lr: null, normalize_advantage: true, optimizer: 'adam', seed: 42 };

test('a link names the preset, the seed and only what differs from the preset', () => {
  const text = encodeRun({ ...PRESET, seed: 3, lr: 0.001 }, 'seed', PRESET, FIELDS);
  assert.equal(text, 'preset=seed&seed=3&lr=0.001');
  assert.equal(encodeRun({ ...PRESET, actor_lr: 0.01 }, 'fast', { ...PRESET, actor_lr: 0.02 }, FIELDS, { compare: 4, none: null }),
    'preset=fast&seed=42&actor_lr=0.01&compare=4');
  assert.equal(encodeRun({ ...PRESET, actor_lr: null }, 'fast', { ...PRESET, actor_lr: 0.02 }, FIELDS), 'preset=fast&seed=42&actor_lr=off');
});

test('decoding a link gives back the exact doubles, nulls and booleans', () => {
  const config = { ...PRESET, gamma: 0.1 + 0.2, lr: 1 / 3, normalize_advantage: false, optimizer: 'rmsprop', seed: 2 ** 53 - 1 };
  const pairs = decodePairs(`#${encodeRun(config, 'seed', PRESET, FIELDS)}`);
  const back = configFromPairs(pairs, FIELDS);
  assert.deepEqual(back, { preset: 'seed', seed: 2 ** 53 - 1, gamma: 0.1 + 0.2, lr: 1 / 3, normalize_advantage: false, optimizer: 'rmsprop' });
  assert.deepEqual(decodePairs('?a=1&b=x%20y'), [['a', '1'], ['b', 'x y']]);
});
