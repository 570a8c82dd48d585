import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CartPoleView } from '../src/cartpole/cartpole.js';

// A 2D context that counts the pictures drawn on it: each starts with the
// track layer copied in (drawImage).
function fakeContext() {
  const ctx = { pictures: 0 };
  return new Proxy(ctx, {
    get(target, name) {
      if (name in target) return target[name];
      if (name === 'drawImage') return () => { target.pictures++; };
      return () => {};
    },
    set(target, name, value) {
      target[name] = value;
      return true;
    },
  });
}

function fakeCanvas(width = 400, height = 200) {
  const ctx = fakeContext();
  return { ctx, clientWidth: width, clientHeight: height, width: 0, height: 0, getContext: () => ctx };
}

globalThis.OffscreenCanvas = class {
  getContext() { return fakeContext(); }
};

const COLORS = { fg: '#000', pole: '#a50', accent: '#05a', muted: '#777' };

test('the cart is drawn again only when its state, colours or size change', () => {
  const canvas = fakeCanvas();
  const view = new CartPoleView(canvas);
  const first = view.draw(0.1, 0.02, COLORS);
  assert.deepEqual(view.draw(0.1, 0.02, COLORS), first, 'the same geometry for the same state');
  assert.equal(canvas.ctx.pictures, 1, 'the same state is not drawn twice');
  view.draw(0.1, 0.03, COLORS);
  assert.equal(canvas.ctx.pictures, 2, 'a new angle is drawn');
  view.draw(0.2, 0.03, COLORS);
  assert.equal(canvas.ctx.pictures, 3, 'a new position is drawn');
  view.draw(0.2, 0.03, { ...COLORS, pole: '#f00' });
  assert.equal(canvas.ctx.pictures, 4, 'new colours (the scheme changed) are drawn');
});

test('a canvas of another size is drawn afresh', () => {
  const canvas = fakeCanvas();
  const view = new CartPoleView(canvas);
  view.draw(0, 0, COLORS);
  const ratio = globalThis.devicePixelRatio;
  globalThis.devicePixelRatio = 2;
  try {
    view.draw(0, 0, COLORS);
  } finally {
    globalThis.devicePixelRatio = ratio;
  }
  assert.equal(canvas.ctx.pictures, 2);
  assert.equal(canvas.width, 800, 'the backing store follows the pixel ratio');
});
