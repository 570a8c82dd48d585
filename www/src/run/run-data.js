// What a run has to show, as the worker's batches bring it: the chart
// series, the scatter's rows and env 0's trace, played back at the speed it
// was simulated. Every figure of the run draws from this one copy. DOM-free,
// so Node tests it.

import { CHART_IDS } from '../charts/chart-specs.js';
import { TracePlayer } from './playback.js';
import { a2cThenA3c } from '../compare/comparisons.js';
import { TRACE, TRACE_WIDTH, SCATTER_WIDTH, SCATTER_RETURN, SCATTER_VALUE, SCATTER_COMPLETED, SCATTER_EPISODE } from '../worker/protocol.js';

// The views that take turns to redraw, one per frame: the charts and the scatter.
export const VIEWS = [...CHART_IDS, 'scatter'];
// Each view redraws at most this often: a chart over a whole run changes
// little in a quarter of a second, and redrawing less leaves the main thread
// (and on a small machine, the worker's core) to training.
export const VIEW_REDRAW_MS = 250;

export class RunData {
  constructor() {
    this.player = new TracePlayer(TRACE_WIDTH, TRACE.flag);
    this.clear();
  }

  // A new run: nothing to show yet.
  clear() {
    this.series = { metrics: null, episodes: null, compare: null };
    this.scatterRows = new Float32Array(0);
    this.scatterEv = NaN;
    this.player.clear();
    this.sps = NaN;
    this.shownRow = null;
  }

  // Moves env 0's playback on by dtMs: the row to draw now (or null) and the
  // row of an episode's end passed on the way (or null), as TracePlayer gives them.
  advance(dtMs) {
    const step = this.player.advance(dtMs);
    const row = step.row;
    if (row) this.shownRow = { x: row[TRACE.x], x_dot: row[TRACE.x_dot], theta: row[TRACE.theta], theta_dot: row[TRACE.theta_dot], value: row[TRACE.value], episode: row[TRACE.episode], ret: row[TRACE.ret] };
    return step;
  }

  // A frame from the worker (worker/protocol.js); its series and scatter replace
  // what is kept, its trace rows queue up for playback.
  take(batch) {
    for (const name of ['metrics', 'episodes', 'compare']) if (batch[name]) this.series[name] = batch[name];
    if (batch.scatter) {
      this.scatterRows = batch.scatter;
      this.scatterEv = batch.scatterEv;
    }
    if (batch.latest) this.sps = batch.sps;
    this.player.push(batch.trace);
  }

  // The chart data for a run (the element's, null before the first): for
  // the compare chart, its episodes and its companion's as A2C's and A3C's;
  // solvedAt: the env steps at which the run was solved (its solved_at), or null.
  chartData(run) {
    const { metrics, episodes, compare } = this.series;
    const [a2c, a3c] = run?.compare ? a2cThenA3c(run.config, episodes, compare) : [];
    return { config: run?.config ?? null, solvedAt: run?.metrics?.solved_at ?? null, metrics, episodes, compare: run?.compare ? { a2c, a3c } : null };
  }

  get scatterPoints() {
    return this.scatterRows.length / SCATTER_WIDTH;
  }

  // The scatter's last `count` points as [episode, G_t, V(s_t)] rows, oldest first.
  scatterTable(count) {
    const rows = [];
    for (let i = Math.max(0, this.scatterPoints - count); i < this.scatterPoints; i++) {
      const row = this.scatterRows.subarray(i * SCATTER_WIDTH, (i + 1) * SCATTER_WIDTH);
      rows.push([row[SCATTER_EPISODE], row[SCATTER_RETURN], row[SCATTER_VALUE]]);
    }
    return rows;
  }

  // Points whose return the trainer completed past the time limit.
  get scatterCompleted() {
    let count = 0;
    for (let i = SCATTER_COMPLETED; i < this.scatterRows.length; i += SCATTER_WIDTH) count += this.scatterRows[i];
    return count;
  }

  get compareEpisodes() {
    return this.series.compare ? this.series.compare[0].length : 0;
  }
}
