// What one shadow root shows of a run: the parts its markup holds (the
// playground's every part, a figure's one view), each drawn from the run's
// data when the run's frame loop says so. A part absent from the markup is
// simply not made; the run tells every display of a run what happened
// (loaded, a new run, new metrics, the policy, a failure) and each shows
// what it has of it.

import { LazyCharts } from '../charts/lazy-charts.js';
import { ScatterView } from '../scatter/scatter.js';
import { ChartText, TABLE_ROWS } from '../charts/chart-text.js';
import { DiagnosticsView } from '../diagnostics/diagnostics.js';
import { showFallback } from '../ui/fallback.js';
import { showFailure } from './failure.js';
import { setText } from '../ui/text.js';
import { InsidePart } from '../inside/inside-part.js';
import { MapsPart } from '../maps/maps-part.js';
import { SeedsPanel } from '../seeds/seeds-panel.js';
import { CartPart } from '../cartpole/cart-part.js';
import { ControlsPart } from './controls-part.js';
import { CompareMenu } from '../compare/compare-menu.js';
import { SharePanel } from '../share/share-panel.js';
import { refsOf } from '../ui/refs.js';
import { formatNumber, fixed } from '../ui/format.js';
import { a2cThenA3c } from '../compare/comparisons.js';

const COLOR_NAMES = ['bg', 'fg', 'muted', 'grid', 'accent', 'second', 'third', 'pole', 'ref', 'old', 'new'];

export class Display {
  // root: a shadow root with its markup in place; run: the run it shows
  // (run/run.js). hooks: {loaded(), compareChanged()}, for a host that lays
  // out its parts by the run's state (the playground).
  constructor(root, run, hooks = {}) {
    this.root = root;
    this.host = root.host;
    this.run = run;
    this.hooks = hooks;
    this.onScreen = false;
    // Views the host hides (its charts and hide attributes), and views whose drawing threw.
    this.hidden = new Set();
    this.failedViews = new Set();
    const ui = refsOf(root);
    this.ui = ui;
    this.slots = Object.fromEntries([...root.querySelectorAll('[data-chart]')].map((el) => [el.dataset.chart, el]));
    this.cart = ui.cartpole ? new CartPart(root, ui, run) : null;
    this.scatter = ui.scatter ? new ScatterView(ui.scatter) : null;
    this.scatterText = ui.scatter ? new ChartText(ui.scatter, 'Critic: predicted value vs return obtained') : null;
    this.diagnostics = new DiagnosticsView(ui);
    const request = (method, arg) => run.client.request(method, arg);
    this.inside = ui.updatePanel ? new InsidePart(ui, request) : null;
    this.maps = ui.mapsPanel ? new MapsPart(ui, request) : null;
    this.seeds = ui.seedsCanvas ? new SeedsPanel(ui, {
      settings: async () => {
        if (!run.settings) return null;
        const { settings, errors } = await run.settings.state.settled();
        return Object.keys(errors).length > 0 ? null : settings;
      },
      sides: (settings) => run.compare.sides(settings),
      solve: () => run.catalog?.solve ?? null,
      colors: () => this.colors,
      parallel: () => navigator.hardwareConcurrency || 2,
      beforeRun: () => run.act('pause'),
      emitError: (message) => run.emitError(message),
      onCount: () => run.links.writeHash(),
      tryPreset: (name) => run.choosePreset(name) && run.act('restart'),
    }) : null;
    this.controls = ui.train ? new ControlsPart(ui, run) : null;
    this.compareMenu = ui.compareChoice ? new CompareMenu(ui, run) : null;
    this.share = ui.copyLink ? new SharePanel(ui, run) : null;
    ui.applyRemedy?.addEventListener('click', () => run.applyRemedy());
    this.charts = null;
    this.onScheme = () => {
      this.colors = readColors(this.host);
      this.charts.setColors(this.colors);
      this.maps?.recolor();
      this.seeds?.redraw();
      run.frames?.invalidate();
    };
  }

  // On the page: colours, charts, the viewport's word on visibility, and the run.
  connect() {
    this.colors = readColors(this.host);
    this.charts = new LazyCharts(this.slots, this.colors, () => this.run.frames?.invalidate());
    this.scheme = matchMedia('(prefers-color-scheme: dark)');
    this.scheme.addEventListener('change', this.onScheme);
    // Until the observer has seen the element on screen it counts as off screen.
    this.viewport = new IntersectionObserver((entries) => {
      this.onScreen = entries[entries.length - 1].isIntersecting;
      this.run.updateSuspended();
      this.run.updateHidden();
    });
    this.viewport.observe(this.host);
    this.run.attach(this);
  }

  disconnect() {
    this.seeds?.stop('the element was removed from the page');
    this.run.detach(this);
    this.onScreen = false;
    this.viewport.disconnect();
    this.scheme.removeEventListener('change', this.onScheme);
    this.charts.destroy();
  }

  // Views the host hides are not drawn; one shown again is drawn afresh.
  setHidden(ids) {
    this.hidden = ids;
    this.run.updateHidden();
  }

  // Whether this display draws view `id` (a chart or the scatter).
  draws(id) {
    if (this.hidden.has(id) || this.failedViews.has(id)) return false;
    return id === 'scatter' ? this.scatter !== null : id in this.slots;
  }

  drawView(id) {
    const { run } = this;
    try {
      if (id === 'scatter') {
        this.scatter.draw(run.data.scatterRows, this.colors);
        setText(this.ui.ev, fixed(run.data.scatterEv, 2));
        this.scatterText.show(['episode', 'G_t', 'V(s_t)'], run.data.scatterTable(TABLE_ROWS), run.data.scatterPoints);
        return;
      }
      // The coupling lesson's chart is drawn only while its note shows it.
      if (id === 'coupling' && this.ui.noteWatch.hidden) return;
      this.charts.update(id, run.data.chartData(run.run));
    } catch (error) {
      // A canvas this browser will not give: its place says so, and it is drawn no more.
      this.failedViews.add(id);
      if (id === 'scatter') showFallback(this.ui.scatter, 'The value-vs-return scatter', error);
      else this.charts.fail(id, error);
    }
  }

  // Every frame while on screen: the cart, and the panels that ask the worker.
  frame(now, step) {
    const { run } = this;
    this.cart?.frame(now, step, this.colors);
    this.inside?.frame(now, run.run, run.trainer.running);
    this.maps?.frame(now, run.run, run.trainer.running, run.data.shownRow, this.colors);
  }

  loaded() {
    this.setStatus('');
    this.hooks.loaded?.();
  }

  // A new run (or none yet): nothing of the last one stays.
  runChanged() {
    this.cart?.clear();
    this.inside?.clear();
    this.maps?.clear();
    this.update();
  }

  // The stats bar, the diagnostics and the comparison, for the run's latest metrics.
  update() {
    const run = this.run.run;
    const m = run?.metrics;
    if (!m) return;
    const ui = this.ui;
    const sps = this.run.data.sps;
    setText(ui.statStep, String(m.global_step));
    setText(ui.statUpdates, String(m.updates));
    setText(ui.statEpisodes, String(m.episodes));
    setText(ui.statMean, fixed(m.mean_reward, 1));
    setText(ui.statSps, Number.isFinite(sps) ? formatNumber(Math.round(sps)) : '—');
    this.diagnostics.show(m, run.config);
    const compare = run.compare;
    if (!compare) {
      this.diagnostics.showComparison(null, null, null);
      return;
    }
    const [a2c, a3c] = a2cThenA3c(run.config, run, compare);
    this.diagnostics.showComparison(a2c.metrics, a3c.metrics, a3c.config.a3c_workers);
  }

  // state: the run's controlState.
  refresh(state) {
    this.controls?.refresh(state);
    this.cart?.refresh(state);
    this.share?.enable(!state.noRun);
  }

  policy(message) {
    this.cart?.policy(message);
  }

  showNote(note, remedy, failure) {
    setText(this.ui.remedyNote, '');
    this.diagnostics.showNote(note, remedy, failure);
  }

  remedyNotice(text) {
    setText(this.ui.remedyNote, text);
  }

  compareChanged(compare) {
    this.compareMenu?.show(compare);
    this.hooks.compareChanged?.();
  }

  setStatus(text) {
    if (this.ui.status) this.ui.status.textContent = text;
  }

  failed(message, restart) {
    showFailure(this.ui.error, message, restart);
    this.setStatus('');
  }

  // A fresh worker is loading.
  restarting() {
    this.ui.error.hidden = true;
    this.setStatus('Loading the trainer…');
    this.runChanged();
  }
}

function readColors(el) {
  const style = getComputedStyle(el);
  return Object.fromEntries(COLOR_NAMES.map((name) => [name, style.getPropertyValue(`--${name}`).trim()]));
}
