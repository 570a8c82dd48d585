import { test, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { FrameLoop } from '../src/run/frames.js';

// A hand-cranked requestAnimationFrame: frame(now) runs the callback queued.
let queued = null;
globalThis.requestAnimationFrame = (callback) => { queued = callback; return 1; };
globalThis.cancelAnimationFrame = () => { queued = null; };
const frame = (now) => queued(now);

function loop(views, extra = {}) {
  const log = { pulls: 0, drawn: [], frames: [] };
  const hooks = {
    drawView: (id) => log.drawn.push(id),
    everyFrame: (now, dt) => log.frames.push(dt),
    pull: () => { log.pulls += 1; },
    canPull: () => true,
    suspended: () => false,
    ...extra,
  };
  const l = new FrameLoop(views, hooks);
  l.start();
  return { l, log };
}

beforeEach(() => { queued = null; });

test('one pull until its batch arrives, however many frames pass', () => {
  const { l, log } = loop(['a']);
  frame(0);
  frame(16);
  frame(32);
  assert.equal(log.pulls, 1);
  l.arrived();
  frame(48);
  assert.equal(log.pulls, 2);
  assert.deepEqual(log.frames, [0, 16, 16, 16]);
});

test('at most one view per frame, in turn, and only those with new data', () => {
  const { l, log } = loop(['a', 'b', 'c']);
  for (let t = 0; t < 5; t++) frame(t * 16);
  assert.deepEqual(log.drawn, ['a', 'b', 'c']);
  l.invalidate();
  l.setHidden(new Set(['b']));
  for (let t = 5; t < 9; t++) frame(t * 16);
  assert.deepEqual(log.drawn, ['a', 'b', 'c', 'a', 'c']);
  // Shown again, a hidden view is drawn afresh.
  l.setHidden(new Set());
  frame(200);
  assert.deepEqual(log.drawn.at(-1), 'b');
});

test('suspended: nothing is asked for or drawn', () => {
  const { log } = loop(['a'], { suspended: () => true });
  frame(0);
  frame(16);
  assert.equal(log.pulls, 0);
  assert.deepEqual(log.drawn, []);
});

test('a view whose drawing throws is reported once and drawn no more; the others go on', () => {
  const failed = [];
  const drawn = [];
  const { l, log } = loop(['a', 'b'], {
    drawView: (id) => {
      if (id === 'a') throw new Error('no 2d context');
      drawn.push(id);
    },
    viewFailed: (id, error) => failed.push([id, error.message]),
  });
  for (let t = 0; t < 6; t++) {
    l.invalidate();
    frame(t * 16);
  }
  assert.deepEqual(failed, [['a', 'no 2d context']]);
  assert.ok(drawn.length >= 3 && drawn.every((id) => id === 'b'), JSON.stringify(drawn));
  assert.equal(log.frames.length, 6, 'every frame still runs');
});

test('each view redraws at most once per redrawEveryMs, however often its data changes', () => {
  const log = { drawn: [] };
  const l = new FrameLoop(['a', 'b'], {
    drawView: (id) => log.drawn.push(id),
    everyFrame: () => {},
    pull: () => {},
    canPull: () => true,
    suspended: () => false,
  }, { redrawEveryMs: 100 });
  l.start();
  for (let t = 0; t <= 200; t += 10) {
    l.invalidate();
    frame(t);
  }
  // Frames at 0..200 ms: each view at 0 (or 10), 100 (or 110) and 200 at the most.
  assert.equal(log.drawn.filter((id) => id === 'a').length, 3);
  assert.equal(log.drawn.filter((id) => id === 'b').length, 2);
});
