import { test } from 'node:test';
import assert from 'node:assert/strict';
import { askOnce } from '../src/run/ask-once.js';

test('the same argument is asked once, another one again', async () => {
  const asked = [];
  const check = askOnce(async (config) => {
    asked.push(config);
    return { errors: {} };
  });
  const first = check({ lr: 0.001 });
  assert.equal(check({ lr: 0.001 }), first);
  await check({ lr: 0.01 });
  assert.deepEqual(asked, [{ lr: 0.001 }, { lr: 0.01 }]);
});

test('a failed request is asked again; the oldest answer goes first', async () => {
  let n = 0;
  const check = askOnce(async () => {
    n += 1;
    if (n === 1) throw new Error('the worker is gone');
    return n;
  }, 2);
  await assert.rejects(check('a'), /gone/);
  assert.equal(await check('a'), 2);
  await check('b');
  await check('c');
  assert.equal(await check('a'), 5, 'a was the oldest of three, so it was asked afresh');
  assert.equal(await check('c'), 4);
});
