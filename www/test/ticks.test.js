import { test } from 'node:test';
import assert from 'node:assert/strict';
import { niceTicks } from '../src/ui/ticks.js';

test('ticks are round and inside the range', () => {
  assert.deepEqual(niceTicks(0, 100, 5), [0, 20, 40, 60, 80, 100]);
  assert.deepEqual(niceTicks(-0.3, 0.3, 3), [-0.2, 0, 0.2]);
  assert.deepEqual(niceTicks(0.1, 0.7, 6), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
});

test('an empty range gives one tick', () => {
  assert.deepEqual(niceTicks(3, 3), [3]);
});
