import { test } from 'node:test';
import assert from 'node:assert/strict';
import { RowRing } from '../src/run/ring.js';

test('keeps the newest rows in order', () => {
  const r = new RowRing(2, 3);
  r.pushRows(Float32Array.from([1, 1, 2, 2]));
  r.pushRows(Float32Array.from([3, 3, 4, 4, 5, 5]));
  assert.deepEqual([...r.toArray()], [3, 3, 4, 4, 5, 5]);
  assert.equal(r.pushed, 5);
  assert.deepEqual([...r.row(0)], [3, 3]);
});

test('a push larger than the capacity keeps its tail', () => {
  const r = new RowRing(1, 2);
  r.pushRows(Float32Array.from([1, 2, 3, 4, 5]));
  assert.deepEqual([...r.toArray()], [4, 5]);
  assert.equal(r.pushed, 5);
});

test('toArray is a fresh copy; clear forgets everything', () => {
  const r = new RowRing(1, 4);
  r.pushRows(Float32Array.from([1, 2]));
  const a = r.toArray();
  a[0] = 9;
  assert.equal(r.row(0)[0], 1);
  r.clear();
  assert.equal(r.length, 0);
  assert.equal(r.toArray().length, 0);
});
