import { test } from 'node:test';
import assert from 'node:assert/strict';
import { TracePlayer } from '../src/run/playback.js';

// Rows of width 2: [step number, flag].
function rows(from, to, endAt = -1) {
  const out = [];
  for (let i = from; i < to; i++) out.push(i, i === endAt ? 1 : 0);
  return Float32Array.from(out);
}

test('plays rows at the given rate', () => {
  const p = new TracePlayer(2, 1);
  p.setRate(50);
  p.push(rows(0, 10));
  assert.equal(p.advance(0).row[0], 0);
  assert.equal(p.advance(20).row[0], 1);
  assert.equal(p.advance(100).row[0], 6);
  // It waits at the newest row rather than running past it.
  assert.equal(p.advance(1000).row[0], 9);
  p.push(rows(10, 12));
  assert.equal(p.advance(20).row[0], 10);
});

test('reports the episode end it passed, even between frames', () => {
  const p = new TracePlayer(2, 1);
  p.setRate(50);
  p.push(rows(0, 10, 3));
  assert.equal(p.advance(0).ended, null);
  const { row, ended } = p.advance(100);
  assert.equal(row[0], 5);
  assert.equal(ended[0], 3);
  assert.equal(p.advance(20).ended, null);
});

test('never lags more than maxLag behind the newest row', () => {
  const p = new TracePlayer(2, 1, 4096);
  p.setRate(100);
  p.push(rows(0, 1000));
  assert.equal(p.advance(0, 0.5).row[0], 949);
  assert.equal(p.advance(10, 0.5).row[0], 950);
});

test('at max speed it shows the newest row', () => {
  const p = new TracePlayer(2, 1);
  p.setRate(Infinity);
  p.push(rows(0, 50, 20));
  const { row, ended } = p.advance(16);
  assert.equal(row[0], 49);
  assert.equal(ended[0], 20);
});

test('nothing to show before any row, and after clear', () => {
  const p = new TracePlayer(2, 1);
  assert.equal(p.advance(16).row, null);
  p.push(rows(0, 3));
  p.clear();
  assert.equal(p.advance(16).row, null);
});
