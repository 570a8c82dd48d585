import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatNumber, fixed, andList } from '../src/ui/format.js';

test('numbers are short enough for an axis', () => {
  assert.equal(formatNumber(0), '0');
  assert.equal(formatNumber(475), '475');
  assert.equal(formatNumber(12345), '12.3k');
  assert.equal(formatNumber(2500000), '2.5M');
  assert.equal(formatNumber(-0.693147), '-0.693');
  assert.equal(formatNumber(0.000123), '1.23e-4');
  assert.equal(formatNumber(1e-12), '1e-12');
  assert.equal(formatNumber(-1.5e-7), '-1.5e-7');
});

test('fixed decimals never print a signed zero', () => {
  assert.equal(fixed(-0.001, 2), '0.00');
  assert.equal(fixed(-0, 1), '0.0');
  assert.equal(fixed(-0.005, 2), '-0.01');
  assert.equal(fixed(0.938, 2), '0.94');
  assert.equal(fixed(null, 2), '—');
  assert.equal(fixed(NaN, 2), '—');
});

test('andList says names as a sentence does', () => {
  assert.equal(andList([]), '');
  assert.equal(andList(['A2C']), 'A2C');
  assert.equal(andList(['A2C', 'A3C']), 'A2C and A3C');
  assert.equal(andList(['REINFORCE', 'REINFORCE with baseline', 'A2C']), 'REINFORCE, REINFORCE with baseline and A2C');
});
