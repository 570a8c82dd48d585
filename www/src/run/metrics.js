// A metrics object, in the learner's names, from the Float64Array the worker
// sends per update: the same object the trainer's update() returns, so the
// element's `metrics` and its a2c-update events keep their shape.

// The per-layer entries: `<key>.<layer>` columns become {layer: norm} under `key`.
const PER_LAYER = ['layer_grad_norms', 'value_layer_grad_norms'];

// names: the trainer's metricNames() (scalars, then layer_grad_norms.<layer>,
// then value_layer_grad_norms.<layer>); values: its metricsArray(), where NaN
// stands for no value yet: null for a scalar, and no entry for a layer
// (before the first update update() has no layer norms at all, and with one
// gradient step per update no value step's).
export function metricsObject(names, values) {
  const metrics = {};
  const layers = Object.fromEntries(PER_LAYER.map((key) => [key, {}]));
  for (let i = 0; i < names.length; i++) {
    const value = Number.isNaN(values[i]) ? null : values[i];
    const dot = names[i].indexOf('.');
    const key = dot < 0 ? null : names[i].slice(0, dot);
    if (!PER_LAYER.includes(key)) metrics[names[i]] = value;
    else if (value !== null) layers[key][names[i].slice(dot + 1)] = value;
  }
  return Object.assign(metrics, layers);
}
