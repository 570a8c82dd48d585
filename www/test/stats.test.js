import { test } from 'node:test';
import assert from 'node:assert/strict';
import { explainedVariance } from '../src/lib/stats.js';

test('explained variance: 1 for a perfect critic, 0 for the mean, negative for worse', () => {
  const g = [1, 2, 3, 4];
  assert.equal(explainedVariance(g, g), 1);
  assert.equal(explainedVariance(g, [2.5, 2.5, 2.5, 2.5]), 0);
  assert.ok(explainedVariance(g, [4, 3, 2, 1]) < 0);
  // A constant offset is invisible to it, as in the tutorial's diagnostic.
  assert.equal(explainedVariance(g, g.map((v) => v + 10)), 1);
});

test('explained variance is NaN without variance', () => {
  assert.ok(Number.isNaN(explainedVariance([3, 3, 3], [1, 2, 3])));
  assert.ok(Number.isNaN(explainedVariance([1], [1])));
});
