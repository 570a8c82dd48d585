import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Batcher } from '../src/lib/batch.js';
import { METRIC_COLUMNS, TRACE_WIDTH, SCATTER_WIDTH } from '../src/lib/protocol.js';

// A chart row in METRIC_COLUMNS order.
function row(step) {
  const values = { policy_loss: -step, value_loss: 2 * step, entropy: 0.69, grad_norm: 1, total_loss: step, sps: 0, explained_variance: NaN, grad_cosine: NaN, entropy_coef: 0.01 };
  return Float64Array.from(METRIC_COLUMNS, (name) => values[name]);
}

// takeFinished()'s shape.
function finished(step, rewards, means, scatterRows = 0) {
  return { global_step: step, first_episode: 1, rewards: Float64Array.from(rewards), mean100: Float64Array.from(means), scatter: new Float32Array(scatterRows * SCATTER_WIDTH) };
}

test('nothing to send before an update', () => {
  const b = new Batcher();
  assert.equal(b.hasData(), false);
});

test('one message carries every update since the last, as transferable arrays', () => {
  const b = new Batcher();
  for (let u = 1; u <= 3; u++) b.addMetrics(40 * u, row(40 * u), Float64Array.of(40 * u), 1000 * u);
  b.addEpisodes(finished(80, [12], [12], 5));
  b.addEpisodes(finished(120, [30], [21]));
  b.addCompare(finished(120, [9], [9]), Float64Array.of(120, 9));
  b.addTrace(new Float32Array(2 * TRACE_WIDTH));
  const { message, transfer } = b.take();
  assert.equal(message.type, 'batch');
  const [x, ...cols] = message.metrics;
  assert.deepEqual([...x], [40, 80, 120]);
  assert.deepEqual([...cols[METRIC_COLUMNS.indexOf('value_loss')]], [80, 160, 240]);
  assert.equal(message.sps, 3000);
  assert.deepEqual(message.episodes.map((a) => [...a]), [[80, 120], [12, 30], [12, 21]]);
  assert.deepEqual(message.compare.map((a) => [...a]), [[120], [9], [9]]);
  assert.deepEqual([...message.compareLatest], [120, 9]);
  assert.equal(message.scatter.length, 5 * SCATTER_WIDTH);
  assert.equal(message.trace.length, 2 * TRACE_WIDTH);
  assert.deepEqual([...message.latest], [120]);
  // Every typed array travels by transfer, none by copy.
  const arrays = [...message.metrics, ...message.episodes, ...message.compare, message.scatter, message.trace, message.latest, message.compareLatest];
  assert.equal(transfer.length, arrays.length);
  for (const a of arrays) assert.ok(transfer.includes(a.buffer));
  // The transfer really works (structuredClone detaches transferred buffers).
  structuredClone(message, { transfer });
  assert.equal(message.scatter.byteLength, 0);
});

test('the series cover the whole run; a part that did not change is left out', () => {
  const b = new Batcher();
  b.addMetrics(40, row(40), Float64Array.of(40), 1);
  b.addEpisodes(finished(40, [9], [9], 1));
  b.take();
  assert.equal(b.hasData(), false);
  b.addMetrics(80, row(80), Float64Array.of(80), 1);
  const { message } = b.take();
  assert.deepEqual([...message.metrics[0]], [40, 80]);
  assert.equal(message.episodes, null);
  assert.equal(message.compare, null);
  assert.equal(message.scatter, null);
  assert.deepEqual([...message.latest], [80]);
  // A new run starts from nothing.
  b.clear();
  b.addMetrics(40, row(40), Float64Array.of(40), 1);
  assert.deepEqual([...b.take().message.metrics[0]], [40]);
});

test('stays bounded when nobody asks for a long time', () => {
  const b = new Batcher({ seriesCapacity: 64, scatterCapacity: 100, traceCapacity: 50 });
  for (let u = 1; u <= 20000; u++) {
    b.addMetrics(40 * u, row(40 * u), Float64Array.of(40 * u), 1);
    b.addTrace(new Float32Array(5 * TRACE_WIDTH));
    b.addEpisodes(finished(40 * u, [1], [1], 3));
  }
  const { message } = b.take();
  assert.ok(message.metrics[0].length <= 64);
  assert.equal(message.metrics[0][message.metrics[0].length - 1], 800000);
  assert.ok(message.episodes[0].length <= 64);
  assert.equal(message.scatter.length, 100 * SCATTER_WIDTH);
  assert.equal(message.trace.length, 50 * TRACE_WIDTH);
});

test('a metric with no value yet (NaN) stays NaN, not zero', () => {
  const b = new Batcher();
  b.addMetrics(40, row(40), Float64Array.of(40), NaN);
  const { message } = b.take();
  assert.ok(Number.isNaN(message.metrics[1 + METRIC_COLUMNS.indexOf('grad_cosine')][0]));
  assert.ok(Number.isNaN(message.sps));
});

test('trace rows alone (watching the policy) make a batch without metrics', () => {
  const b = new Batcher();
  b.addTrace(new Float32Array(TRACE_WIDTH));
  assert.equal(b.hasData(), true);
  const { message } = b.take();
  assert.equal(message.latest, null);
  assert.equal(message.trace.length, TRACE_WIDTH);
  assert.equal(message.metrics, null);
});
