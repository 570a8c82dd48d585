import { test } from 'node:test';
import assert from 'node:assert/strict';
import { encodeRun, decodePairs, staleLink, DIFF_LINKS_PRESETS_VERSION } from '../src/share/link-hash.js';
import { configFromPairs } from '../src/settings/pairs.js';

const FIELDS = [
  { name: 'gamma', type: 'float' },
  { name: 'lr', type: 'float' },
  { name: 'actor_lr', type: 'float', nullable: true },
  { name: 'normalize_advantage', type: 'bool' },
  { name: 'optimizer', type: 'choice', choices: ['adam', 'rmsprop'] },
  { name: 'seed', type: 'int' },
];
const PRESET = { gamma: 0.99, lr: 0.0007, actor_lr: null, normalize_advantage: true, optimizer: 'adam', seed: 42 };

test('a link names the preset, the seed and every other field', () => {
  const text = encodeRun({ ...PRESET, seed: 3, lr: 0.001 }, 'seed', FIELDS);
  assert.equal(text, 'preset=seed&seed=3&gamma=0.99&lr=0.001&actor_lr=off&normalize_advantage=true&optimizer=adam');
  assert.equal(encodeRun({ ...PRESET, actor_lr: 0.01 }, 'fast', FIELDS, { compare: 4, none: null }),
    'preset=fast&seed=42&gamma=0.99&lr=0.0007&actor_lr=0.01&normalize_advantage=true&optimizer=adam&compare=4');
});

test('decoding a link gives back the exact doubles, nulls and booleans', () => {
  const config = { ...PRESET, gamma: 0.1 + 0.2, lr: 1 / 3, normalize_advantage: false, optimizer: 'rmsprop', seed: 2 ** 53 - 1 };
  const pairs = decodePairs(`#${encodeRun(config, 'seed', FIELDS)}`);
  const back = configFromPairs(pairs, FIELDS);
  assert.deepEqual(back, { preset: 'seed', ...config });
  assert.deepEqual(decodePairs('?a=1&b=x%20y'), [['a', '1'], ['b', 'x y']]);
});

test('a link with every field replays whatever the presets are now', () => {
  const pairs = decodePairs(encodeRun(PRESET, 'seed', FIELDS));
  assert.equal(staleLink(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION), null);
  assert.equal(staleLink(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION + 1), null);
});

test('an older link with only the changed fields replays only on the presets it was made with', () => {
  const pairs = decodePairs('#preset=seed&seed=3&lr=0.001');
  assert.equal(staleLink(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION), null);
  assert.deepEqual(configFromPairs(pairs, FIELDS), { preset: 'seed', seed: 3, lr: 0.001 });
  assert.equal(staleLink(pairs, FIELDS, 2), null, 'seed has kept its version-1 values');
  const changed = decodePairs('#preset=critic-too-slow&seed=3');
  assert.equal(staleLink(changed, FIELDS, DIFF_LINKS_PRESETS_VERSION), null);
  assert.match(staleLink(changed, FIELDS, 2), /made when the presets had other values \(version 1; now 2\).*cannot replay its run exactly/);
});

test('an older link on a preset retuned in version 3, or on a remedy built on it, no longer replays', () => {
  for (const preset of ['entropy-collapse', 'entropy-collapse-fixed', 'coupling-instability', 'coupling-instability-fixed']) {
    const pairs = decodePairs(`#preset=${preset}&seed=3&lr=0.001`);
    assert.equal(staleLink(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION), null, preset);
    assert.match(staleLink(pairs, FIELDS, 3), /\(version 1; now 3\)/, preset);
  }
  assert.equal(staleLink(decodePairs('#preset=critic-too-slow-fixed&seed=3'), FIELDS, 3), null, 'its values never changed');
});
