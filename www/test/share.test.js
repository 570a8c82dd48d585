import { test } from 'node:test';
import assert from 'node:assert/strict';
import { encodeRun, decodePairs, partialLinkNote, unknownLinkKeys, unknownLinkKeysMessage, DIFF_LINKS_PRESETS_VERSION } from '../src/share/link-hash.js';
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

test('a link with every field replays whatever the presets are now, and says nothing of its preset', () => {
  const pairs = decodePairs(encodeRun(PRESET, 'seed', FIELDS));
  assert.equal(partialLinkNote(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION), null);
  assert.equal(partialLinkNote(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION + 1), null);
});

test('a link naming only some fields starts them on today\'s preset, and says so in one line', () => {
  const pairs = decodePairs('#preset=seed&seed=3&lr=0.001');
  assert.deepEqual(configFromPairs(pairs, FIELDS), { preset: 'seed', seed: 3, lr: 0.001 });
  const note = partialLinkNote(pairs, FIELDS, 4);
  assert.equal(note, 'This link names 2 of the 6 settings; the other 4 are today\'s "seed" preset (presets version 4).');
  assert.doesNotMatch(note, /\n/);
  assert.match(partialLinkNote(decodePairs('#seed=1'), FIELDS, 4), /the other 5 are today's "fast" preset/, 'no preset: fast');
});

test('a partial link on a preset retuned since links named only what differed says its run may differ', () => {
  for (const preset of ['critic-too-slow', 'entropy-collapse', 'entropy-collapse-fixed', 'coupling-instability', 'coupling-instability-fixed']) {
    const pairs = decodePairs(`#preset=${preset}&seed=1`);
    assert.match(partialLinkNote(pairs, FIELDS, 3), /retuned since version 1, so a run this link gave then may differ\.$/, preset);
    assert.doesNotMatch(partialLinkNote(pairs, FIELDS, DIFF_LINKS_PRESETS_VERSION), /retuned/, `${preset} in version 1`);
  }
  assert.doesNotMatch(partialLinkNote(decodePairs('#preset=critic-too-slow-fixed&seed=3'), FIELDS, 3), /retuned/, 'its values never changed');
});

test('a link key that is no setting is named, with what a link takes', () => {
  const pairs = decodePairs('#preset=seed&bogus=1&seeds=2&compare=a3c&lr=0.1&Bogus=2&bogus=3&lr_x=1');
  // "lr_x" goes to the validator as a config field, which names it.
  assert.deepEqual(unknownLinkKeys(pairs, FIELDS), ['bogus', 'Bogus']);
  assert.equal(unknownLinkKeys(decodePairs(encodeRun(PRESET, 'seed', FIELDS, { compare: 4, seeds: 3 })), FIELDS).length, 0);
  assert.equal(unknownLinkKeysMessage(['bogus'], FIELDS),
    'This link\'s "bogus" is not a setting: a link takes preset, seed, compare, seeds and the config fields (gamma, lr, actor_lr, normalize_advantage, optimizer, seed). Nothing was started.');
  assert.match(unknownLinkKeysMessage(['a', 'b'], FIELDS), /^This link's "a", "b" are not settings:/);
});
