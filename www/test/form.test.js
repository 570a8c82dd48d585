import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FormState } from '../src/settings/form-state.js';

const FIELDS = [{ name: 'seed', type: 'int' }, { name: 'n_envs', type: 'int' }, { name: 'lr', type: 'float' }];
const RUN = { seed: 1, n_envs: 8, lr: 0.001 };

// A validator that answers when told to: check.answer(i, result).
function manualCheck() {
  const asked = [];
  const check = (config) => new Promise((resolve) => asked.push({ config, resolve }));
  check.asked = asked;
  return check;
}

// A validator that finds n_envs < 1 wrong and answers at once.
function rangeCheck(config) {
  if (config.n_envs < 1) return Promise.resolve({ config: null, errors: { n_envs: 'n_envs must be ≥ 1' } });
  return Promise.resolve({ config: { ...RUN, ...config, preset: undefined }, errors: {} });
}

test('a valid edit is checked, and its differences from the run are listed seed last', async () => {
  const form = new FormState(rangeCheck, FIELDS);
  form.runChanged(RUN);
  assert.equal(await form.edit({ preset: 'fast', seed: 2, n_envs: 4, lr: 0.001 }, {}), true);
  assert.deepEqual(form.errors, {});
  assert.deepEqual(form.changed, ['n_envs', 'seed']);
  assert.equal(form.status({ fresh: false }), 'Changed settings (n_envs, seed) apply when you press Reset.');
  assert.equal(form.status({ fresh: true }), 'Changed settings (n_envs, seed) apply when you press Train or Reset.');
  assert.equal(form.hint(), '(2 changed: press Reset to apply)');
  // The run now has the form's settings: nothing is pending.
  form.runChanged({ ...RUN, seed: 2, n_envs: 4 });
  assert.deepEqual(form.changed, []);
  assert.equal(form.status({ fresh: true }), '');
});

test('syntax errors and the validator\'s errors show together; what parses is checked', async () => {
  const check = manualCheck();
  const form = new FormState(check, FIELDS);
  const done = form.edit({ preset: 'fast', seed: undefined, n_envs: 0, lr: 0.001 }, { seed: 'seed must be a whole number, got "x"' });
  await Promise.resolve();
  assert.deepEqual(check.asked[0].config, { preset: 'fast', n_envs: 0, lr: 0.001 });
  check.asked[0].resolve({ config: null, errors: { n_envs: 'n_envs must be ≥ 1' } });
  assert.equal(await done, true);
  assert.deepEqual(Object.keys(form.errors).sort(), ['n_envs', 'seed']);
  assert.equal(form.invalid, true);
  assert.equal(form.config, null);
  assert.equal(form.status(null), 'Fix the highlighted settings to train.');
});

test('a later edit supersedes an earlier check, and settled() waits for the latest', async () => {
  const check = manualCheck();
  const form = new FormState(check, FIELDS);
  const first = form.edit({ n_envs: 0 }, {});
  const settled = form.settled();
  await Promise.resolve();
  const second = form.edit({ n_envs: 4 }, {});
  await Promise.resolve();
  let outcome = null;
  settled.then((o) => { outcome = o; });
  check.asked[0].resolve({ config: null, errors: { n_envs: 'bad' } });
  assert.equal(await first, false);
  assert.equal(outcome, null, 'settled() still waits for the second check');
  check.asked[1].resolve({ config: { ...RUN, n_envs: 4 }, errors: {} });
  assert.equal(await second, true);
  assert.deepEqual(await settled, { settings: { n_envs: 4 }, errors: {} });
});

test('a validator that fails counts as an error about no single field', async () => {
  const form = new FormState(() => Promise.reject(new Error('the trainer is not running')), FIELDS);
  await form.edit({ n_envs: 4 }, {});
  assert.deepEqual(form.errors, { '': 'the trainer is not running' });
});

test('which actions take the form\'s settings first', async () => {
  const form = new FormState(rangeCheck, FIELDS);
  assert.equal(form.takesForm('step', null), true, 'no run yet');
  form.runChanged(RUN);
  await form.edit({ ...RUN }, {});
  assert.equal(form.takesForm('reset', { fresh: false }), true);
  assert.equal(form.takesForm('restart', { fresh: false }), true);
  assert.equal(form.takesForm('play', { fresh: true }), false, 'nothing changed');
  await form.edit({ ...RUN, n_envs: 4 }, {});
  assert.equal(form.takesForm('play', { fresh: true }), true, 'an untrained run takes the edits');
  assert.equal(form.takesForm('step', { fresh: false }), false, 'a trained run waits for Reset');
});

test('a preset that does not exist is the status line, whatever else is wrong', async () => {
  const message = 'preset must be one of "fast", "seed", got "fsat" (did you mean "fast"?)';
  const form = new FormState(() => Promise.resolve({ config: null, errors: { preset: message, n_envs: 'n_envs must be ≥ 1' } }), FIELDS);
  await form.edit({ preset: 'fsat', seed: 1, n_envs: 0, lr: 0.001 }, {});
  assert.equal(form.invalid, true);
  assert.equal(form.status(null), message);
});
