import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Pacer } from '../src/worker/pace.js';

test('real time: one 5-step update every 100 ms at 50 steps/s', () => {
  const p = new Pacer(50);
  p.restart(1000);
  let updates = 0;
  for (let now = 1000; now < 2000; now += 1) {
    const due = p.due(now, 5);
    for (let k = 0; k < due; k++) { p.consume(5); updates += 1; }
  }
  assert.equal(updates, 10);
});

test('wait says when the next update is due', () => {
  const p = new Pacer(50);
  p.restart(0);
  assert.equal(p.due(0, 5), 1);
  p.consume(5);
  assert.equal(p.due(40, 5), 0);
  assert.equal(p.wait(40), 60);
});

test('after a stall it does not burst more than the lag allowance', () => {
  const p = new Pacer(500, 0.25);
  p.restart(0);
  // 10 s with nothing run: only 0.25 s worth (125 steps) may run at once.
  const due = p.due(10000, 5);
  assert.equal(due, 26);
  for (let k = 0; k < due; k++) p.consume(5);
  assert.equal(p.due(10000, 5), 0);
  // And the schedule continues at the right rate from there.
  assert.equal(p.due(10010, 5), 1);
});

test('max speed is always due and never waits', () => {
  const p = new Pacer(Infinity);
  assert.equal(p.due(0, 5), Infinity);
  assert.equal(p.wait(0), 0);
});
