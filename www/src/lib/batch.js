// What the page draws of a run, kept by the worker and sent once per
// animation frame as one message of transferable typed arrays. The charts'
// series cover the whole run, min/max downsampled here and only here, and the
// scatter holds the newest points, so the page draws what a batch brings as
// it is; the env-0 trace is a stream of the rows since the last batch, which
// the page plays back at its own pace. Every part is bounded, so a tab that
// stops asking (hidden, busy) never makes the worker's memory grow.

import { MinMaxSeries } from './downsample.js';
import { RowRing } from './ring.js';
import { METRIC_COLUMNS, EPISODE_COLUMNS, TRACE_WIDTH, SCATTER_WIDTH } from './protocol.js';

export class Batcher {
  constructor({ seriesCapacity = 2048, scatterCapacity = 2000, traceCapacity = 1024 } = {}) {
    this.metrics = new MinMaxSeries(METRIC_COLUMNS.length, seriesCapacity);
    this.episodes = new MinMaxSeries(EPISODE_COLUMNS.length, seriesCapacity);
    // The episodes of a second run trained beside the first (A2C vs A3C).
    this.compare = new MinMaxSeries(EPISODE_COLUMNS.length, seriesCapacity);
    this.scatter = new RowRing(SCATTER_WIDTH, scatterCapacity);
    this.trace = new RowRing(TRACE_WIDTH, traceCapacity);
    this.clear();
  }

  // A new run: nothing drawn yet.
  clear() {
    for (const part of [this.metrics, this.episodes, this.compare, this.scatter, this.trace]) part.clear();
    this.changed = new Set();
    this.latest = null;
    this.compareLatest = null;
    this.sps = NaN;
  }

  // One update: its chart row (METRIC_COLUMNS values), the trainer's
  // metricsArray() and the steps per second measured so far.
  addMetrics(globalStep, row, latest, sps) {
    this.metrics.push(globalStep, row);
    this.changed.add('metrics');
    this.latest = latest;
    this.sps = sps;
  }

  // The episodes of the trainer's takeFinished().
  addEpisodes(finished) {
    this.addFinished(this.episodes, finished, 'episodes');
    if (finished.scatter.length > 0) {
      this.scatter.pushRows(finished.scatter);
      this.changed.add('scatter');
    }
  }

  // The compared run's takeFinished() and metricsArray().
  addCompare(finished, latest) {
    this.addFinished(this.compare, finished, 'compare');
    this.compareLatest = latest;
  }

  addFinished(series, { global_step: step, rewards, mean100 }, part) {
    for (let k = 0; k < rewards.length; k++) series.push(step, [rewards[k], mean100[k]]);
    if (rewards.length > 0) this.changed.add(part);
  }

  addTrace(rows) {
    this.trace.pushRows(rows);
  }

  // New metrics, or trace rows alone (watching the policy learns nothing).
  hasData() {
    return this.latest !== null || this.trace.length > 0;
  }

  // The batch message and its transfer list. A part that has not changed
  // since the last batch is null: the page keeps what it has.
  take() {
    const series = (name) => (this.changed.has(name) ? this[name].columnsCopy() : null);
    const message = {
      type: 'batch',
      metrics: series('metrics'),
      episodes: series('episodes'),
      compare: series('compare'),
      scatter: this.changed.has('scatter') ? this.scatter.toArray() : null,
      trace: this.trace.toArray(),
      latest: this.latest,
      compareLatest: this.compareLatest,
      sps: this.sps,
    };
    const arrays = [message.metrics, message.episodes, message.compare].flatMap((cols) => cols ?? []);
    for (const a of [message.scatter, message.trace, message.latest, message.compareLatest]) if (a) arrays.push(a);
    this.trace.clear();
    this.changed.clear();
    this.latest = null;
    this.compareLatest = null;
    return { message, transfer: arrays.map((a) => a.buffer) };
  }
}
