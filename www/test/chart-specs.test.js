import { test } from 'node:test';
import assert from 'node:assert/strict';
import { LOG_FLOOR, logRange } from '../src/charts/chart-specs.js';

const decades = ([lo, hi]) => [Math.log10(lo), Math.log10(hi)];

test('a log range is whole decades around the data', () => {
  const [lo, hi] = decades(logRange(null, 0.0032, 17));
  assert.ok(Math.abs(lo - -3) < 1e-12 && Math.abs(hi - 2) < 1e-12, `${lo} ${hi}`);
  const [l1, h1] = decades(logRange(null, 0.5, 0.5));
  assert.ok(h1 - l1 >= 1 - 1e-12, 'one value still spans a decade');
});

test('a log range stays inside what the chart library can step through', () => {
  // A nearly certain policy's pg_variance, a subnormal, zero, and no data.
  for (const [min, max] of [[1e-41, 1e-38], [5e-324, 0.2], [0, 0], [0, 3], [Infinity, -Infinity], [1e-20, 1e40]]) {
    const [lo, hi] = decades(logRange(null, min, max));
    const floor = Math.log10(LOG_FLOOR);
    assert.ok(lo >= floor - 1 - 1e-9 && hi <= -floor + 1e-9 && lo < hi, `${min}…${max} gave 1e${lo}…1e${hi}`);
  }
});
