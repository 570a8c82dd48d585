import { test } from 'node:test';
import assert from 'node:assert/strict';
import { discountedReturns, scatterRows, episodeRewards, SCATTER_WIDTH } from '../src/lib/returns.js';

test('discounted returns follow G_t = r_t + gamma G_{t+1}', () => {
  const g = discountedReturns([1, 1, 1], 0.5);
  assert.deepEqual([...g], [1.75, 1.5, 1]);
});

test('gamma 1 gives reward-to-go, gamma 0 gives the reward itself', () => {
  assert.deepEqual([...discountedReturns([1, 2, 3], 1)], [6, 5, 3]);
  assert.deepEqual([...discountedReturns([1, 2, 3], 0)], [1, 2, 3]);
  assert.equal(discountedReturns([], 0.9).length, 0);
});

test('scatter rows split concatenated episodes by their lengths', () => {
  const episodes = {
    values: Float32Array.from([10, 11, 20, 21, 22]),
    rewards: Float32Array.from([1, 1, 1, 1, 1]),
    lengths: Uint32Array.from([2, 3]),
    truncated: Uint8Array.from([0, 1]),
  };
  const rows = scatterRows(episodes, 0.5, 7);
  assert.equal(rows.length, 5 * SCATTER_WIDTH);
  const row = (i) => [...rows.subarray(i * SCATTER_WIDTH, (i + 1) * SCATTER_WIDTH)];
  // Episode 7: G = [1.5, 1]; episode 8 (truncated): G = [1.75, 1.5, 1].
  assert.deepEqual(row(0), [1.5, 10, 0, 7]);
  assert.deepEqual(row(1), [1, 11, 0, 7]);
  assert.deepEqual(row(2), [1.75, 20, 1, 8]);
  assert.deepEqual(row(4), [1, 22, 1, 8]);
});

test('long episodes are thinned evenly, keeping their last step', () => {
  const len = 500;
  const episodes = {
    values: Float32Array.from({ length: len }, (_, t) => t),
    rewards: new Float32Array(len).fill(1),
    lengths: Uint32Array.from([len]),
    truncated: Uint8Array.from([1]),
  };
  const rows = scatterRows(episodes, 0.99, 1, 100);
  const steps = [];
  for (let i = 0; i < rows.length; i += SCATTER_WIDTH) steps.push(rows[i + 1]);
  assert.equal(steps.length, 100);
  assert.equal(steps[steps.length - 1], 499);
  assert.equal(steps[0], 4);
  assert.ok(steps.every((t, i) => i === 0 || t - steps[i - 1] === 5));
  // The kept step's G is still the return from that step, not from the thinned list.
  assert.equal(rows[rows.length - SCATTER_WIDTH], 1);
});

test('inconsistent takeEpisodes arrays are reported, not misread', () => {
  const bad = { values: new Float32Array(4), rewards: new Float32Array(4), lengths: Uint32Array.from([3]), truncated: new Uint8Array(1) };
  assert.throws(() => scatterRows(bad, 0.9, 0), /lengths add up to 3/);
});

test('episode rewards are the undiscounted sums', () => {
  const episodes = { rewards: Float32Array.from([1, 1, 1, 1, 1, 1]), lengths: Uint32Array.from([1, 5]) };
  assert.deepEqual([...episodeRewards(episodes)], [1, 5]);
});
