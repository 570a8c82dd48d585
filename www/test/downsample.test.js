import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MinMaxSeries } from '../src/lib/downsample.js';

function fill(series, n, f) {
  for (let i = 0; i < n; i++) series.push(i, [f(i)]);
}

test('below capacity every point is kept exactly', () => {
  const s = new MinMaxSeries(1, 16);
  fill(s, 11, (i) => i * i);
  const [x, y] = s.columnsCopy();
  assert.deepEqual([...x], [...Array(11).keys()]);
  assert.deepEqual([...y], [...Array(11).keys()].map((i) => i * i));
});

test('memory stays bounded for any number of points', () => {
  const s = new MinMaxSeries(2, 64);
  for (let i = 0; i < 100000; i++) {
    s.push(i, [Math.sin(i), i]);
    assert.ok(s.length <= 64, `length ${s.length} at point ${i}`);
  }
  assert.ok(s.length >= 32);
  assert.equal(s.total, 100000);
});

test('every spike survives downsampling, with its sign and order', () => {
  const s = new MinMaxSeries(1, 32);
  const n = 5000;
  // Flat line with one spike up and one dip down later.
  fill(s, n, (i) => (i === 1234 ? 100 : i === 3210 ? -50 : 0));
  const [x, y] = s.columnsCopy();
  const ys = [...y];
  assert.equal(Math.max(...ys), 100);
  assert.equal(Math.min(...ys), -50);
  assert.ok(ys.indexOf(100) < ys.indexOf(-50), 'spike comes before the dip');
  // The spike is drawn near where it happened (within one bucket).
  const spikeX = x[ys.indexOf(100)];
  assert.ok(Math.abs(spikeX - 1234) <= (2 * n) / 32, `spike at x=${spikeX}`);
});

test('x stays non-decreasing and spans first to last point', () => {
  const s = new MinMaxSeries(3, 16);
  for (let i = 0; i < 999; i++) s.push(i * 3, [i, -i, i % 7]);
  const [x] = s.columnsCopy();
  for (let i = 1; i < x.length; i++) assert.ok(x[i] >= x[i - 1], `x[${i}]=${x[i]} < x[${i - 1}]=${x[i - 1]}`);
  assert.equal(x[0], 0);
  assert.equal(x[x.length - 1], 998 * 3);
});

test('each column keeps its own extremes', () => {
  const s = new MinMaxSeries(2, 8);
  for (let i = 0; i < 400; i++) s.push(i, [i, 400 - i]);
  const [, a, b] = s.columnsCopy();
  assert.equal(Math.min(...a), 0);
  assert.equal(Math.max(...a), 399);
  assert.equal(Math.min(...b), 1);
  assert.equal(Math.max(...b), 400);
});

test('a NaN inside a bucket does not hide its numbers', () => {
  const s = new MinMaxSeries(1, 8);
  for (let i = 0; i < 64; i++) s.push(i, [i === 0 ? NaN : 1]);
  const [, y] = s.columnsCopy();
  assert.ok([...y].every((v) => v === 1), `got ${[...y]}`);
});

test('columnsCopy returns fresh arrays and clear empties the series', () => {
  const s = new MinMaxSeries(1, 8);
  fill(s, 5, (i) => i);
  const [x] = s.columnsCopy();
  x[0] = 42;
  assert.equal(s.columnsCopy()[0][0], 0);
  s.clear();
  assert.equal(s.length, 0);
  assert.equal(s.columnsCopy()[0].length, 0);
});

test('bad sizes are rejected with the argument named', () => {
  assert.throws(() => new MinMaxSeries(0), /columns/);
  assert.throws(() => new MinMaxSeries(1, 10), /capacity/);
});
