import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Batcher } from '../src/lib/batch.js';
import { METRIC_COLUMNS, TRACE_WIDTH } from '../src/lib/protocol.js';
import { SCATTER_WIDTH } from '../src/lib/returns.js';

function metrics(step) {
  return { policy_loss: -step, value_loss: 2 * step, entropy: 0.69, grad_norm: 1, total_loss: step, global_step: step, updates: step / 40, episodes: 0, mean_reward: null, mean_length: null, fps: 0 };
}

test('nothing to send before an update', () => {
  const b = new Batcher();
  assert.equal(b.hasData(), false);
});

test('one message carries every update since the last, as transferable arrays', () => {
  const b = new Batcher();
  for (let u = 1; u <= 3; u++) b.addMetrics(metrics(40 * u), 1000 * u);
  b.addEpisode(80, 12, 12);
  b.addEpisode(120, 30, 21);
  b.addCompareEpisode(120, 9, 9);
  b.addCompareMetrics({ ...metrics(120), mean_reward: 9 });
  b.addScatter(new Float32Array(5 * SCATTER_WIDTH));
  b.addTrace(new Float32Array(2 * TRACE_WIDTH));
  const { message, transfer } = b.take();
  assert.equal(message.type, 'batch');
  const [x, ...cols] = message.metrics;
  assert.deepEqual([...x], [40, 80, 120]);
  assert.deepEqual([...cols[METRIC_COLUMNS.indexOf('value_loss')]], [80, 160, 240]);
  assert.deepEqual([...cols[METRIC_COLUMNS.indexOf('sps')]], [1000, 2000, 3000]);
  assert.deepEqual(message.episodes.map((a) => [...a]), [[80, 120], [12, 30], [12, 21]]);
  assert.deepEqual(message.compare.map((a) => [...a]), [[120], [9], [9]]);
  assert.equal(message.compareLatest.mean_reward, 9);
  assert.equal(message.scatter.length, 5 * SCATTER_WIDTH);
  assert.equal(message.trace.length, 2 * TRACE_WIDTH);
  assert.equal(message.latest.global_step, 120);
  // Every typed array travels by transfer, none by copy.
  const arrays = [...message.metrics, ...message.episodes, ...message.compare, message.scatter, message.trace];
  assert.equal(transfer.length, arrays.length);
  for (const a of arrays) assert.ok(transfer.includes(a.buffer));
  // The transfer really works (structuredClone detaches transferred buffers).
  structuredClone(message, { transfer });
  assert.equal(message.scatter.byteLength, 0);
});

test('after take the batcher is empty', () => {
  const b = new Batcher();
  b.addMetrics(metrics(40), 1);
  b.take();
  assert.equal(b.hasData(), false);
  b.addMetrics(metrics(80), 1);
  assert.deepEqual([...b.take().message.metrics[0]], [80]);
});

test('stays bounded when nobody asks for a long time', () => {
  const b = new Batcher({ seriesCapacity: 64, scatterCapacity: 100, traceCapacity: 50 });
  for (let u = 1; u <= 20000; u++) {
    b.addMetrics(metrics(40 * u), 1);
    b.addTrace(new Float32Array(5 * TRACE_WIDTH));
    b.addScatter(new Float32Array(3 * SCATTER_WIDTH));
  }
  const { message } = b.take();
  assert.ok(message.metrics[0].length <= 64);
  assert.equal(message.metrics[0][message.metrics[0].length - 1], 800000);
  assert.equal(message.scatter.length, 100 * SCATTER_WIDTH);
  assert.equal(message.trace.length, 50 * TRACE_WIDTH);
  assert.equal(message.traceSkipped, 100000 - 50);
});

test('null metrics (no episode yet) become NaN, not zero', () => {
  const b = new Batcher();
  b.addMetrics({ ...metrics(40), entropy: null }, 1);
  const col = b.take().message.metrics[1 + METRIC_COLUMNS.indexOf('entropy')];
  assert.ok(Number.isNaN(col[0]));
});

test('trace rows alone (watching the policy) make a batch without metrics', () => {
  const b = new Batcher();
  b.addTrace(new Float32Array(TRACE_WIDTH));
  assert.equal(b.hasData(), true);
  const { message } = b.take();
  assert.equal(message.latest, null);
  assert.equal(message.trace.length, TRACE_WIDTH);
  assert.equal(message.metrics[0].length, 0);
});
