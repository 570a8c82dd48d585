import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseFieldValue, changedFields, formatFieldValue } from '../src/settings/fields.js';

test('parses each field type and names the field on bad input', () => {
  assert.deepEqual(parseFieldValue({ name: 'n_envs', type: 'int' }, ' 8 '), { value: 8 });
  assert.match(parseFieldValue({ name: 'n_envs', type: 'int' }, '2.5').error, /^n_envs must be a whole number/);
  assert.deepEqual(parseFieldValue({ name: 'lr', type: 'float' }, '7e-4'), { value: 7e-4 });
  assert.match(parseFieldValue({ name: 'lr', type: 'float' }, '').error, /^lr must be a number/);
  assert.match(parseFieldValue({ name: 'lr', type: 'float' }, 'abc').error, /got "abc"/);
  assert.deepEqual(parseFieldValue({ name: 'normalize_advantage', type: 'bool' }, false), { value: false });
  const choice = { name: 'optimizer', type: 'choice', choices: ['adam', 'rmsprop'] };
  assert.deepEqual(parseFieldValue(choice, 'rmsprop'), { value: 'rmsprop' });
  assert.match(parseFieldValue(choice, 'sgd').error, /optimizer must be one of "adam", "rmsprop"/);
});

test('lists changed fields; floats are doubles, compared exactly', () => {
  const fields = [{ name: 'a', type: 'int' }, { name: 'lr', type: 'float' }, { name: 'c', type: 'choice' }];
  assert.deepEqual(changedFields({ a: 1, lr: 0.0007, c: 'x' }, { a: 1, lr: 0.0007, c: 'x' }, fields), []);
  assert.deepEqual(changedFields({ a: 1, lr: 0.0007, c: 'x' }, { a: 2, lr: 0.000699999975040555, c: 'x' }, fields), ['a', 'lr']);
});

test('a float shown in the form reads back as the same double', () => {
  const field = { name: 'lr', type: 'float' };
  for (const v of [0.0007, 0.99, 0.1 + 0.2, 1 / 3, 1e-8, 0.000699999975040555]) {
    assert.equal(parseFieldValue(field, formatFieldValue(field, v)).value, v);
  }
  assert.equal(formatFieldValue(field, 0.99), '0.99');
  assert.equal(formatFieldValue({ type: 'int' }, 8), '8');
});

test('a nullable field is off (null) when empty, and null is not 0', () => {
  const field = { name: 'actor_lr', type: 'float', nullable: true };
  assert.deepEqual(parseFieldValue(field, ''), { value: null });
  assert.deepEqual(parseFieldValue(field, ' off '), { value: null });
  assert.deepEqual(parseFieldValue(field, '0.001'), { value: 0.001 });
  assert.match(parseFieldValue({ name: 'lr', type: 'float' }, '').error, /^lr must be a number/);
  assert.equal(formatFieldValue(field, null), '');
  assert.deepEqual(changedFields({ actor_lr: null }, { actor_lr: 0 }, [field]), ['actor_lr']);
  assert.deepEqual(changedFields({ actor_lr: null }, { actor_lr: null }, [field]), []);
});
