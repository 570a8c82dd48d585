import { test } from 'node:test';
import assert from 'node:assert/strict';
import { RunData, VIEWS } from '../src/run/run-data.js';
import { CHART_IDS } from '../src/charts/chart-specs.js';
import { TRACE, TRACE_WIDTH, SCATTER_WIDTH } from '../src/worker/protocol.js';

// One trace row of env 0: x, theta and episode set, the rest 0.
function traceRow(x, theta, episode) {
  const row = new Float32Array(TRACE_WIDTH);
  row[TRACE.x] = x;
  row[TRACE.theta] = theta;
  row[TRACE.episode] = episode;
  return row;
}

test('the views that take turns are the charts and the scatter', () => {
  assert.deepEqual(VIEWS, [...CHART_IDS, 'scatter']);
});

test('a batch replaces the series it brings and keeps the others', () => {
  const data = new RunData();
  const metrics = [Float64Array.of(1)];
  const episodes = [Float64Array.of(2)];
  data.take({ metrics, episodes, trace: new Float32Array(0), latest: [0], sps: 1234 });
  data.take({ metrics: null, episodes: [Float64Array.of(3)], trace: new Float32Array(0) });
  assert.equal(data.series.metrics, metrics);
  assert.deepEqual([...data.series.episodes[0]], [3]);
  assert.equal(data.sps, 1234);
  data.clear();
  assert.deepEqual(data.series, { metrics: null, episodes: null, compare: null });
  assert.ok(Number.isNaN(data.sps));
});

test('the compare chart takes the A3C side from whichever run is A3C', () => {
  const data = new RunData();
  const own = [Float64Array.of(1)];
  const beside = [Float64Array.of(2)];
  data.take({ episodes: own, compare: beside, trace: new Float32Array(0) });
  const config = { seed: 1 };
  assert.deepEqual(data.chartData({ config, compare: {} }).compare, { a2c: own, a3c: beside });
  assert.deepEqual(data.chartData({ config: { ...config, a3c_workers: 4 }, compare: {} }).compare, { a2c: beside, a3c: own });
  assert.equal(data.chartData(null).compare, null);
  assert.equal(data.chartData(null).config, null);
  assert.equal(data.compareEpisodes, 1);
});

test('the scatter table is the last points, oldest first, as episode, G_t, V(s_t)', () => {
  const data = new RunData();
  // Rows [G_t, V(s_t), completed, episode].
  const rows = Float32Array.from([10, 9, 0, 1, 20, 18, 1, 2, 30, 31, 1, 3]);
  data.take({ scatter: rows, trace: new Float32Array(0) });
  assert.equal(data.scatterPoints, rows.length / SCATTER_WIDTH);
  assert.equal(data.scatterCompleted, 2);
  assert.deepEqual(data.scatterTable(2), [[2, 20, 18], [3, 30, 31]]);
  assert.deepEqual(data.scatterTable(10).length, 3);
});

test('playback gives the row to draw and keeps env 0\'s state shown', () => {
  const data = new RunData();
  assert.deepEqual(data.advance(16), { row: null, ended: null });
  assert.equal(data.shownRow, null);
  data.take({ trace: Float32Array.from([...traceRow(0.5, 0.1, 1), ...traceRow(0.25, -0.05, 1)]) });
  const { row } = data.advance(16);
  assert.equal(row[TRACE.x], 0.25);
  assert.equal(data.shownRow.episode, 1);
  assert.ok(Math.abs(data.shownRow.theta + 0.05) < 1e-7);
  data.clear();
  assert.equal(data.shownRow, null);
});
