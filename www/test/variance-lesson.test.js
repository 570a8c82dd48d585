import { test } from 'node:test';
import assert from 'node:assert/strict';
import { varianceLesson } from '../src/seeds/variance-lesson.js';
import { StepCurve } from '../src/seeds/seed-stats.js';

// A setting of `advantage` whose seeds read these pg_variance values.
function set(label, advantage, ...seeds) {
  const runs = seeds.map((values) => {
    const variance = new StepCurve();
    variance.add(values.map((_, i) => 100 * (i + 1)), values, 100 * values.length);
    return { variance };
  });
  return { label, settings: { advantage }, runs };
}

test("the lesson holds when every other advantage's median pg_variance is below REINFORCE's", () => {
  const lesson = varianceLesson([set('REINFORCE', 'mc', [40, 60, 50], [70]), set('with baseline', 'mc_baseline', [10, 30], [20]), set('A2C', 'gae', [1, 2, 3], [5])]);
  assert.deepEqual(lesson.medians, [60, 20, 3.5]);
  assert.equal(lesson.holds, true);
  assert.match(lesson.text, /REINFORCE 60, with baseline 20, A2C 3\.5\. Each is below REINFORCE's/);
});

test('the lesson says which settings do not bear it out', () => {
  const lesson = varianceLesson([set('REINFORCE', 'mc', [10]), set('with baseline', 'mc_baseline', [30]), set('A2C', 'gae', [5])]);
  assert.equal(lesson.holds, false);
  assert.match(lesson.text, /Here with baseline is not below REINFORCE's: these seeds and settings do not bear the tutorial's argument out\.$/);
  assert.equal(varianceLesson([set('REINFORCE', 'mc', [1]), set('with baseline', 'mc_baseline', [1])]).holds, false, 'equal is not below');
});

test('no lesson without REINFORCE beside another advantage, or before every seed has a reading', () => {
  assert.equal(varianceLesson([set('A2C', 'gae', [1]), set('with baseline', 'mc_baseline', [2])]), null);
  assert.equal(varianceLesson([set('REINFORCE', 'mc', [1])]), null);
  assert.equal(varianceLesson([set('REINFORCE', 'mc', [1], []), set('A2C', 'gae', [0.5], [0.4])]), null);
  assert.equal(varianceLesson([set('REINFORCE', 'mc', [1]), { label: 'A2C', settings: {}, runs: set('x', 'gae', [0.5]).runs }]).holds, true, 'advantage gae by default');
});
