// The seeds' curves, bands and solve summary, on episodes made up to check them by hand.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SeedCurve, bands, quantile, solveSummary } from '../src/seeds/seed-stats.js';
import { parseSeedCount, parseSeedBudget } from '../src/seeds/seed-counts.js';

const SOLVE = { window: 2, reward: 475 };

// A seed whose episodes end at `steps` with `rewards`, trained to `trained`.
function curve(steps, rewards, trained) {
  const c = new SeedCurve(SOLVE);
  c.add(steps, rewards, trained);
  return c;
}

test('a curve holds the window mean from the window size on, added in parts alike', () => {
  const whole = curve([10, 20, 30, 40], [100, 300, 500, 450], 40);
  assert.deepEqual(whole.means, [[20, 200], [30, 400], [40, 475]]);
  const parts = new SeedCurve(SOLVE);
  parts.add([10], [100], 15);
  parts.add([20, 30], [300, 500], 30);
  parts.add([40], [450], 40);
  assert.deepEqual(parts.means, whole.means);
  assert.equal(whole.solvedAt(475), 40);
  assert.equal(whole.solvedAt(480), null);
  assert.equal(whole.at(25).value, 200);
  assert.equal(whole.at(15).value, null);
  assert.equal(whole.at(50).value, null, 'past where the seed has trained there is no value');
});

test('quantiles interpolate between neighbours', () => {
  assert.equal(quantile([1, 2, 3, 4], 0.5), 2.5);
  assert.equal(quantile([1, 2, 3, 4, 5], 0.25), 2);
  assert.equal(quantile([1, Infinity], 0), 1);
  assert.equal(quantile([1, 2, Infinity], 0.5), 2);
});

test('bands hold min, quartiles, median and max over the seeds that have a value', () => {
  const curves = [
    curve([10, 20], [100, 100], 100),
    curve([10, 20], [200, 200], 100),
    curve([10, 20], [300, 300], 100),
    curve([10, 20], [500, 500], 50),
  ];
  const rows = bands(curves, 100, 4);
  assert.deepEqual(rows[0], [25, 100, 175, 250, 350, 500]);
  // At 75 and 100 the fourth seed has not trained so far.
  assert.deepEqual(rows[2], [75, 100, 150, 200, 250, 300]);
  assert.equal(rows.length, 4);
  assert.deepEqual(bands([curve([], [], 0)], 100, 4), []);
});

test('the summary counts unsolved seeds as later than any solved one', () => {
  const solvedAt = (step) => curve([step, step], [480, 480], 1000);
  const never = () => curve([10, 20], [10, 10], 1000);
  assert.deepEqual(solveSummary([solvedAt(300), solvedAt(100), never()], 475), { seeds: 3, solved: 2, median: 300, min: 100, max: 300 });
  assert.deepEqual(solveSummary([solvedAt(300), never(), never()], 475), { seeds: 3, solved: 1, median: null, min: 300, max: 300 });
  assert.equal(solveSummary([solvedAt(100), solvedAt(300)], 475).median, 200);
});

test('the seeds count and budget are checked, naming what is accepted', () => {
  assert.deepEqual(parseSeedCount('3'), { value: 3 });
  assert.deepEqual(parseSeedCount(' 16 '), { value: 16 });
  for (const bad of ['0', '17', '2.5', 'three', '', '-1']) {
    assert.equal(parseSeedCount(bad).error, `seeds: expected how many seeds to run, a whole number from 1 to 16, got "${bad}"`);
  }
  assert.deepEqual(parseSeedBudget('50,000'), { value: 50000 });
  assert.match(parseSeedBudget('10').error, /^env steps per seed: expected how many each seed trains, a whole number from 1,000 to 10,000,000, got "10"$/);
});
