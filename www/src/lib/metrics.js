// A metrics object, in the learner's names, from the Float64Array the worker
// sends per update: the same object the trainer's update() returns, so the
// element's `metrics` and its a2c-update events keep their shape.

const LAYER = 'layer_grad_norms.';

// names: the trainer's metricNames() (scalars, then layer_grad_norms.<layer>);
// values: its metricsArray(), where NaN stands for no value yet: null for a
// scalar, and no entry for a layer (before the first update update() has no
// layer norms at all).
export function metricsObject(names, values) {
  const metrics = {};
  const layers = {};
  for (let i = 0; i < names.length; i++) {
    const value = Number.isNaN(values[i]) ? null : values[i];
    if (!names[i].startsWith(LAYER)) metrics[names[i]] = value;
    else if (value !== null) layers[names[i].slice(LAYER.length)] = value;
  }
  metrics.layer_grad_norms = layers;
  return metrics;
}
