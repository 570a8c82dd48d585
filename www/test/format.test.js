import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatNumber } from '../src/lib/format.js';

test('numbers are short enough for an axis', () => {
  assert.equal(formatNumber(0), '0');
  assert.equal(formatNumber(475), '475');
  assert.equal(formatNumber(12345), '12.3k');
  assert.equal(formatNumber(2500000), '2.5M');
  assert.equal(formatNumber(-0.693147), '-0.693');
  assert.equal(formatNumber(0.000123), '1.23e-4');
});
