import { test } from 'node:test';
import assert from 'node:assert/strict';
import { summaryOf, lastRows, TABLE_ROWS } from '../src/charts/chart-text.js';

test('a chart summary names its latest values and how many points it has', () => {
  const columns = ['env steps', 'episode', '100-episode mean'];
  assert.equal(summaryOf('Episode reward', columns, []), 'Episode reward: no data yet.');
  const rows = [[12_345, 45, 38.25], [12_400, null, 38.3]];
  assert.equal(summaryOf('Episode reward', columns, rows, 120), 'Episode reward at 12.4k env steps: episode —, 100-episode mean 38.3 (120 points).');
});

test('the table takes the last rows of the chart\'s columns, oldest first', () => {
  const xs = Array.from({ length: 25 }, (_, i) => i * 10);
  const ys = xs.map((x) => x / 10);
  const rows = lastRows([xs, ys]);
  assert.equal(rows.length, TABLE_ROWS);
  assert.deepEqual(rows[0], [150, 15]);
  assert.deepEqual(rows.at(-1), [240, 24]);
  assert.deepEqual(lastRows([[1], [2]]), [[1, 2]]);
  assert.deepEqual(lastRows([[], []]), []);
});
