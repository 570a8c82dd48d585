// Collects what the worker learns between two animation frames into one
// message of transferable typed arrays. Every part is bounded, so a tab that
// stops asking (hidden, busy) never makes the worker's memory grow.

import { MinMaxSeries } from './downsample.js';
import { RowRing } from './ring.js';
import { METRIC_COLUMNS, EPISODE_COLUMNS, TRACE_WIDTH } from './protocol.js';
import { SCATTER_WIDTH } from './returns.js';

export class Batcher {
  constructor({ seriesCapacity = 512, scatterCapacity = 2000, traceCapacity = 1024 } = {}) {
    this.metrics = new MinMaxSeries(METRIC_COLUMNS.length, seriesCapacity);
    this.episodes = new MinMaxSeries(EPISODE_COLUMNS.length, seriesCapacity);
    // The episodes of a second run trained beside the first (A2C vs A3C).
    this.compare = new MinMaxSeries(EPISODE_COLUMNS.length, seriesCapacity);
    this.scatter = new RowRing(SCATTER_WIDTH, scatterCapacity);
    this.trace = new RowRing(TRACE_WIDTH, traceCapacity);
    this.row = new Float64Array(METRIC_COLUMNS.length);
    this.latest = null;
    this.compareLatest = null;
  }

  clear() {
    this.metrics.clear();
    this.episodes.clear();
    this.compare.clear();
    this.scatter.clear();
    this.trace.clear();
    this.latest = null;
    this.compareLatest = null;
  }

  // One update's metrics object (the learner's names) plus the measured sps.
  addMetrics(metrics, sps) {
    for (let j = 0; j < METRIC_COLUMNS.length; j++) {
      const name = METRIC_COLUMNS[j];
      this.row[j] = name === 'sps' ? sps : toNumber(metrics[name]);
    }
    this.metrics.push(metrics.global_step, this.row);
    this.latest = metrics;
  }

  addEpisode(globalStep, reward, mean100) {
    this.episodes.push(globalStep, [reward, mean100]);
  }

  addCompareEpisode(globalStep, reward, mean100) {
    this.compare.push(globalStep, [reward, mean100]);
  }

  // The compared run's latest metrics object.
  addCompareMetrics(metrics) {
    this.compareLatest = metrics;
  }

  addScatter(rows) {
    this.scatter.pushRows(rows);
  }

  addTrace(rows) {
    this.trace.pushRows(rows);
  }

  // New metrics, or trace rows alone (watching the policy learns nothing).
  hasData() {
    return this.latest !== null || this.trace.length > 0;
  }

  // The batch message and its transfer list; the batcher starts over empty.
  take() {
    const metrics = this.metrics.columnsCopy();
    const episodes = this.episodes.columnsCopy();
    const compare = this.compare.columnsCopy();
    const scatter = this.scatter.toArray();
    const trace = this.trace.toArray();
    const message = {
      type: 'batch',
      metrics,
      episodes,
      compare,
      scatter,
      trace,
      // Rows that fell out of the rings before this batch, so the page knows it skipped.
      traceSkipped: this.trace.pushed - this.trace.length,
      latest: this.latest && { ...this.latest },
      compareLatest: this.compareLatest && { ...this.compareLatest },
    };
    const transfer = [...metrics, ...episodes, ...compare, scatter, trace].map((a) => a.buffer);
    this.clear();
    return { message, transfer };
  }
}

// The learner reports "no value yet" (e.g. mean_reward before any episode) as null.
function toNumber(v) {
  return v === null || v === undefined ? NaN : v;
}
