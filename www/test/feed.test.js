import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Feed } from '../src/ui/feed.js';

// A worker that answers when told to, as the panels' requests meet it.
function worker() {
  const asked = [];
  const fetch = () => new Promise((resolve, reject) => asked.push({ resolve, reject }));
  return { asked, fetch };
}
const tick = () => new Promise((r) => setTimeout(r, 0));

test('a feed asks only while its panel is open, one request at a time, when its key changes', async () => {
  const w = worker();
  const shown = [];
  const feed = new Feed(500);
  const poll = (now, key, extra = {}) => feed.poll({ now, key, running: false, open: true, ...extra }, w.fetch, (v) => shown.push(v), () => {});
  assert.equal(poll(0, '1', { open: false }), false, 'closed: nothing asked');
  assert.equal(poll(0, '1'), true);
  assert.equal(poll(1, '2'), false, 'one request at a time');
  w.asked[0].resolve('update 1');
  await tick();
  assert.deepEqual(shown, ['update 1']);
  assert.equal(poll(2, '1'), false, 'the same key is not asked again');
  assert.equal(poll(3, '2'), true, 'Step: the next update is asked at once when paused');
  w.asked[1].resolve('update 2');
  await tick();
  assert.deepEqual(shown, ['update 1', 'update 2']);
});

test('while training a feed waits its interval; an answer for a forgotten key is dropped', async () => {
  const w = worker();
  const shown = [];
  const failed = [];
  const feed = new Feed(500);
  const poll = (now, key) => feed.poll({ now, key, running: true, open: true }, w.fetch, (v) => shown.push(v), (e) => failed.push(e.message));
  assert.equal(poll(1000, 'a'), true);
  w.asked[0].resolve('a');
  await tick();
  assert.equal(poll(1200, 'b'), false, 'too soon while training');
  assert.equal(poll(1500, 'b'), true);
  feed.forget();
  w.asked[1].resolve('b');
  await tick();
  assert.deepEqual(shown, ['a'], 'a new run drops the old answer');
  assert.equal(poll(2000, 'c'), true, 'and asks afresh');
  w.asked[2].reject(new Error('stateMap: there is no run yet'));
  await tick();
  assert.deepEqual(failed, ['stateMap: there is no run yet']);
});
