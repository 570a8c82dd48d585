import { test } from 'node:test';
import assert from 'node:assert/strict';
import { metricsObject } from '../src/run/metrics.js';

test('a metrics array becomes the object update() returns, NaN as null', () => {
  const names = ['global_step', 'updates', 'mean_reward', 'entropy', 'layer_grad_norms.shared.0', 'layer_grad_norms.actor_head', 'value_layer_grad_norms.shared.0', 'value_layer_grad_norms.actor_head'];
  const metrics = metricsObject(names, Float64Array.from([40, 1, NaN, 0.5, 1.5, 0.25, 3, 0]));
  assert.deepEqual(metrics, {
    global_step: 40, updates: 1, mean_reward: null, entropy: 0.5,
    layer_grad_norms: { 'shared.0': 1.5, actor_head: 0.25 },
    value_layer_grad_norms: { 'shared.0': 3, actor_head: 0 },
  });
});

test('before the first update there are no layer norms, but the nested objects are there', () => {
  const names = ['updates', 'layer_grad_norms.actor.0', 'value_layer_grad_norms.actor.0'];
  assert.deepEqual(metricsObject(names, [0, NaN, NaN]), { updates: 0, layer_grad_norms: {}, value_layer_grad_norms: {} });
});

test('with one gradient step per update the value step has no norms', () => {
  const names = ['updates', 'layer_grad_norms.actor.0', 'value_layer_grad_norms.actor.0'];
  assert.deepEqual(metricsObject(names, [3, 0.5, NaN]), { updates: 3, layer_grad_norms: { 'actor.0': 0.5 }, value_layer_grad_norms: {} });
});
