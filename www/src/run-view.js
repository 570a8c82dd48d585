// What the element shows of a run: the charts and the scatter as the
// worker's batches bring them, env 0's cart played back at the speed it was
// simulated, and the readouts of the latest metrics.

import { CHART_IDS } from './render/chart-specs.js';
import { CartPoleView } from './render/cartpole.js';
import { ScatterView } from './render/scatter.js';
import { DiagnosticsView } from './render/diagnostics.js';
import { showFallback } from './render/fallback.js';
import { ChartText, TABLE_ROWS } from './render/chart-text.js';
import { setText, setMeter } from './render/text.js';
import { TracePlayer } from './lib/playback.js';
import { formatNumber, fixed } from './lib/format.js';
import { TRACE, TRACE_WIDTH, SCATTER_WIDTH, SCATTER_RETURN, SCATTER_VALUE, SCATTER_COMPLETED, SCATTER_EPISODE, FLAG_TERMINATED } from './lib/protocol.js';

// The views that take turns to redraw, one per frame: the charts and the scatter.
export const VIEWS = [...CHART_IDS, 'scatter'];
// Each view redraws at most this often: a chart over a whole run changes
// little in a quarter of a second, and redrawing less leaves the main thread
// (and on a small machine, the worker's core) to training.
export const VIEW_REDRAW_MS = 250;
// The panel each view sits in, for the charts and hide attributes.
export const PANEL_OF = { ev_cosine: 'diagnostics', entropy_coef: 'diagnostics', pg_variance: 'diagnostics', coupling: 'notes' };
// How long the "pole fell" / "time limit" marker stays up.
const MARKER_MS = 1200;

export class RunView {
  constructor(ui) {
    this.ui = ui;
    this.cartpole = new CartPoleView(ui.cartpole);
    this.scatter = new ScatterView(ui.scatter);
    this.scatterText = new ChartText(ui.scatter, 'Critic: predicted value vs return obtained');
    this.diagnostics = new DiagnosticsView(ui);
    this.player = new TracePlayer(TRACE_WIDTH, TRACE.flag);
    this.charts = null;
    this.cartFailed = false;
    this.clear();
  }

  // A new run: nothing to show yet.
  clear() {
    this.series = { metrics: null, episodes: null, compare: null };
    this.scatterRows = new Float32Array(0);
    this.player.clear();
    this.sps = NaN;
    this.shownRow = null;
    this.markerUntil = 0;
    this.ui.marker.textContent = '';
    this.ui.score.textContent = '';
  }

  // A batch from the worker (lib/batch.js); its series and scatter replace
  // what is shown, its trace rows queue up for playback.
  take(batch) {
    for (const name of ['metrics', 'episodes', 'compare']) if (batch[name]) this.series[name] = batch[name];
    if (batch.scatter) this.scatterRows = batch.scatter;
    if (batch.latest) this.sps = batch.sps;
    this.player.push(batch.trace);
  }

  // run: the element's run (null before the first); for the compare chart,
  // which of the two runs is the A3C one.
  drawView(id, run, colors) {
    if (id === 'scatter') {
      const drawn = this.scatter.draw(this.scatterRows, colors);
      setText(this.ui.ev, fixed(drawn.explainedVariance, 2));
      this.showScatterText();
      return;
    }
    // The coupling lesson's chart is drawn only while its note shows it.
    if (id === 'coupling' && this.ui.noteWatch.hidden) return;
    const { metrics, episodes, compare } = this.series;
    const a3cIsMain = run?.compare?.a3cIsMain;
    this.charts.update(id, {
      config: run?.config ?? null,
      metrics,
      episodes,
      compare: run?.compare ? { a2c: a3cIsMain ? compare : episodes, a3c: a3cIsMain ? episodes : compare } : null,
    });
  }

  // A view whose drawing threw (a canvas this browser will not give): its
  // place says so, and the frame loop draws it no more.
  failView(id, error) {
    if (id === 'scatter') showFallback(this.ui.scatter, 'The value-vs-return scatter', error);
    else this.charts.fail(id, error);
  }

  showScatterText() {
    const rows = [];
    for (let i = Math.max(0, this.scatterPoints - TABLE_ROWS); i < this.scatterPoints; i++) {
      const row = this.scatterRows.subarray(i * SCATTER_WIDTH, (i + 1) * SCATTER_WIDTH);
      rows.push([row[SCATTER_EPISODE], row[SCATTER_RETURN], row[SCATTER_VALUE]]);
    }
    this.scatterText.show(['episode', 'G_t', 'V(s_t)'], rows, this.scatterPoints);
  }

  get scatterPoints() {
    return this.scatterRows.length / SCATTER_WIDTH;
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

  drawEnv(now, dt, colors) {
    const { row, ended } = this.player.advance(dt);
    const ui = this.ui;
    if (ended) {
      const fell = ended[TRACE.flag] === FLAG_TERMINATED;
      ui.marker.textContent = `${fell ? 'pole fell' : 'time limit'} (return ${ended[TRACE.ret]})`;
      ui.marker.className = `marker ${fell ? 'fell' : 'time'}`;
      this.markerUntil = now + MARKER_MS;
    } else if (now > this.markerUntil) {
      setText(ui.marker, '');
    }
    if (!row) {
      if (!this.cartpole.last) this.drawCart(0, 0, colors);
      return;
    }
    this.drawCart(row[TRACE.x], row[TRACE.theta], colors);
    this.shownRow = { x: row[TRACE.x], x_dot: row[TRACE.x_dot], theta: row[TRACE.theta], theta_dot: row[TRACE.theta_dot], value: row[TRACE.value], episode: row[TRACE.episode] };
    setText(ui.envEpisode, String(row[TRACE.episode]));
    setText(ui.envReturn, String(row[TRACE.ret]));
    setText(ui.envValue, fixed(row[TRACE.value], 2));
    setMeter(ui.leftMeter, ui.leftBar, ui.leftText, row[TRACE.p_left]);
    setMeter(ui.rightMeter, ui.rightBar, ui.rightText, row[TRACE.p_right]);
  }

  // The cart and pole, unless its canvas has failed: then its place says so
  // and the readouts beside it go on.
  drawCart(x, theta, colors) {
    if (this.cartFailed) return;
    try {
      this.cartpole.draw(x, theta, colors);
    } catch (error) {
      this.cartFailed = true;
      showFallback(this.ui.cartpole, 'The cart and pole', error);
    }
  }

  // The stats bar, the diagnostics and the comparison, for the run's latest metrics.
  showStats(run) {
    const m = run?.metrics;
    if (!m) return;
    const ui = this.ui;
    setText(ui.statStep, String(m.global_step));
    setText(ui.statUpdates, String(m.updates));
    setText(ui.statEpisodes, String(m.episodes));
    setText(ui.statMean, fixed(m.mean_reward, 1));
    setText(ui.statSps, Number.isFinite(this.sps) ? formatNumber(Math.round(this.sps)) : '—');
    this.diagnostics.show(m, run.config);
    this.showComparison(run);
  }

  showComparison(run) {
    const compare = run?.compare;
    if (!compare) {
      this.diagnostics.showComparison(null, null, null);
      return;
    }
    const [a2c, a3c] = compare.a3cIsMain ? [compare.metrics, run.metrics] : [run.metrics, compare.metrics];
    this.diagnostics.showComparison(a2c, a3c, compare.a3cIsMain ? run.config.a3c_workers : compare.workers);
  }
}
