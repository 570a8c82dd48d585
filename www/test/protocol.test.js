import { test } from 'node:test';
import assert from 'node:assert/strict';
import { checkFrameLayout, transferables, METRIC_COLUMNS, EPISODE_COLUMNS, TRACE_COLUMNS, TRACE_WIDTH, SCATTER_WIDTH } from '../src/worker/protocol.js';

// A frame as the session hands it over: series of columns, rows, numbers.
function frame() {
  const series = (columns, n) => Array.from({ length: columns + 1 }, () => new Float64Array(n));
  return {
    metrics: series(METRIC_COLUMNS.length, 3),
    episodes: series(EPISODE_COLUMNS.length, 2),
    compare: series(EPISODE_COLUMNS.length, 1),
    scatter: new Float32Array(5 * SCATTER_WIDTH),
    trace: new Float32Array(2 * TRACE_WIDTH),
    latest: Float64Array.of(120),
    compareLatest: Float64Array.of(120, 9),
    sps: 3000,
  };
}

test('every typed array of a frame travels by transfer, none by copy', () => {
  const f = frame();
  const message = { type: 'batch', ...f };
  const transfer = transferables(f);
  const arrays = [...f.metrics, ...f.episodes, ...f.compare, f.scatter, f.trace, f.latest, f.compareLatest];
  assert.equal(transfer.length, arrays.length);
  for (const a of arrays) assert.ok(transfer.includes(a.buffer));
  // The transfer really works (structuredClone detaches transferred buffers).
  structuredClone(message, { transfer });
  assert.equal(f.scatter.byteLength, 0);
});

test('a part left out (null) has nothing to transfer', () => {
  const f = { ...frame(), metrics: null, episodes: null, compare: null, scatter: null, latest: null, compareLatest: null };
  assert.deepEqual(transferables(f), [f.trace.buffer]);
});

test('the page draws only the columns it knows by name', () => {
  const layout = { metrics: [...METRIC_COLUMNS], episodes: [...EPISODE_COLUMNS], trace: [...TRACE_COLUMNS] };
  checkFrameLayout(layout);
  assert.throws(() => checkFrameLayout({ ...layout, metrics: METRIC_COLUMNS.slice(1) }), /the trainer's metrics columns \(value_loss,.*\) are not the page's \(policy_loss,/);
  assert.throws(() => checkFrameLayout({ ...layout, trace: [...TRACE_COLUMNS].reverse() }), /trace columns/);
});

test('play goes at half speed or real time; any other pace is refused, naming those it takes', async () => {
  const { playPace, PLAY_PACES } = await import('../src/worker/protocol.js');
  assert.deepEqual(PLAY_PACES.map(playPace), [0.5, 1]);
  for (const bad of [2, '0.5', 0, NaN, null]) assert.throws(() => playPace(bad), /^Error: pace must be one of 0\.5, 1 \(times real time\), got /);
});
