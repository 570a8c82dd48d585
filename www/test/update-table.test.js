import { test } from 'node:test';
import assert from 'node:assert/strict';
import { lossText, lossNumber } from '../src/inside/update-table.js';
import { rampAt } from '../src/maps/maps.js';

// The losses as the trainer's lastUpdate() reports them (a made-up update).
const losses = { policy_loss: -0.0123, value_loss: 2.5, entropy: 0.69, total_loss: 1.2315, value_term: 1.25, entropy_term: -0.0069, grad_norm: 0.8, clip_coef: 0.625 };

test("the update's loss is the tutorial's formula with its numbers put in", () => {
  const [formula, clip] = lossText({ losses, value_step_losses: [] }, { value_coef: 0.5, max_grad_norm: 0.5 }).split('\n');
  assert.equal(formula, 'L = L_π + c1·L_V − c2·H = -0.0123 + 0.5 × 2.5000 − 0.01 × 0.6900 = -0.0123 + 1.2500 − 0.0069 = 1.2315');
  assert.equal(clip, '‖∇L‖ = 0.8000 before clipping at max_grad_norm = 0.5: the step was scaled by 0.6250.');
});

test('loss terms too small for 4 decimals keep 3 significant digits', () => {
  assert.equal(lossNumber(8.53e-6), '8.53e-6');
  assert.equal(lossNumber(-0.00004), '-4.00e-5');
  assert.equal(lossNumber(0), '0.0000');
  assert.equal(lossNumber(-0.00001 * 0), '0.0000');
});

test('several critic steps are listed, and no clipping is said so', () => {
  const text = lossText({ losses: { ...losses, clip_coef: 1 }, value_step_losses: [3, 2.5] }, { value_coef: 0.5, max_grad_norm: 0.5 });
  assert.match(text, /no clipping needed\./);
  assert.match(text, /critic_updates = 2: 2 steps on c1·L_V first \(their L_V: 3\.0000, 2\.5000\), then one step on L_π − c2·H\./);
});

test('colour ramps interpolate between their stops and clamp', () => {
  const ramp = [[0, 0, 0, 0], [0.5, 100, 100, 100], [1, 200, 0, 100]];
  assert.deepEqual(rampAt(ramp, 0.25), [50, 50, 50]);
  assert.deepEqual(rampAt(ramp, 0.75), [150, 50, 100]);
  assert.deepEqual(rampAt(ramp, -1), [0, 0, 0]);
  assert.deepEqual(rampAt(ramp, 2), [200, 0, 100]);
  assert.deepEqual(rampAt(ramp, NaN), [0, 0, 0]);
});
