// <a2c-playground>: the whole playground as one custom element. Training runs
// in a worker (worker.js); this element only draws, once per animation frame.
//
// Attributes (read again whenever they change; settings apply on Reset, like
// the form's):
//   every config field, by its name (entropy_coef="0.05"), validated as the form is
//   preset, seed        the settings' base and the seed
//   speed               "1" | "10" | "100" | "max" (default), at once
//   autoplay            train on load (read once, when the element connects)
//   controls            "full" (default) | "minimal" (Train and Reset) | "none"
//   hide                comma list of config fields or panels (lib/attributes.js PANELS)
//   charts              comma list of the views to show (lib/attributes.js CHARTS)
//   compare             A3C workers of a second run trained beside this one, at equal
//                       env steps (starts both afresh; absent or 0: none)
//   sync-hash           keep the run's settings in the page's URL hash and start from it
// Methods: play(), pause(), reset(), step() (one update), watch({greedy}),
//   playYourself(), stopPolicy(), poke(direction); promises: forward(obs),
//   exportWeights(), importWeights(json), exportRun(), importRun(json), metricsCsv().
// Properties: metrics (the latest metrics object, in the learner's names),
//   shareLink (a link that reproduces the current run).
// Events: a2c-update (detail = metrics, at most once per frame),
//         a2c-error (detail = message).
// Test hooks: debugState (a snapshot of what is shown) and debugDraw(x, theta)
// (draws that cart-pole state now and returns the geometry drawn).
//
// Off screen or in a hidden tab the element pauses its worker, and resumes
// when seen again.

import css from './style.css?inline';
import uplotCss from 'uplot/dist/uPlot.min.css?inline';
import { TEMPLATE } from './template.js';
import { ChartSet, CHART_IDS } from './render/charts.js';
import { CartPoleView } from './render/cartpole.js';
import { ScatterView } from './render/scatter.js';
import { SettingsPanel } from './render/settings.js';
import { DiagnosticsView } from './render/diagnostics.js';
import { SharePanel } from './render/share.js';
import { setText, setMeter, formatEv } from './render/text.js';
import { MinMaxSeries } from './lib/downsample.js';
import { RowRing } from './lib/ring.js';
import { TracePlayer } from './lib/playback.js';
import { SCATTER_WIDTH } from './lib/returns.js';
import { changedFields, parseFieldValue } from './lib/fields.js';
import { configFromPairs, isConfigName, layoutFrom } from './lib/attributes.js';
import { encodeRun, decodePairs } from './lib/share.js';
import { formatNumber } from './lib/format.js';
import { METRIC_COLUMNS, EPISODE_COLUMNS, TRACE, TRACE_WIDTH, FLAG_TERMINATED, speedRate } from './lib/protocol.js';

// The charts and the scatter take turns: at most one of them redraws per
// frame (each canvas that changes costs the compositor a copy), the cart
// every frame.
const TURNS = [...CHART_IDS, 'scatter'];
// The panel each view sits in, for the charts and hide attributes.
const PANEL_OF = { ev_cosine: 'diagnostics', entropy_coef: 'diagnostics' };
// How long the "pole fell" / "time limit" marker stays up.
const MARKER_MS = 1200;
const SCATTER_POINTS = 2000;
const SERIES_POINTS = 2048;
const SEED_FIELD = { name: 'seed', type: 'int' };
const COLOR_NAMES = ['bg', 'fg', 'muted', 'grid', 'accent', 'second', 'pole', 'ref', 'old', 'new'];
// Watch and play are drawn in real time whatever the training speed.
const POLICY_SPEED = '1';
const ARROWS = { ArrowLeft: 0, ArrowRight: 1 };
// The playground page, which reads a run from its hash: index.html next to
// this module once built, the site's root in the dev server.
const PLAYGROUND_PAGE = new URL(import.meta.env.DEV ? '../index.html' : './index.html', import.meta.url);

let sheet = null;
function styleSheet() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(uplotCss + css);
  }
  return sheet;
}

export class A2cPlayground extends HTMLElement {
  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [styleSheet()];
    root.innerHTML = TEMPLATE;
    this.ui = Object.fromEntries([...root.querySelectorAll('[data-ref]')].map((el) => [el.dataset.ref, el]));
    this.chartSlots = Object.fromEntries([...root.querySelectorAll('[data-chart]')].map((el) => [el.dataset.chart, el]));
    this.panels = [...root.querySelectorAll('[data-panel]')];
    this.cartpole = new CartPoleView(this.ui.cartpole);
    this.scatter = new ScatterView(this.ui.scatter);
    this.diagnostics = new DiagnosticsView(this.ui);
    this.share = new SharePanel(this.ui, this);
    this.metricSeries = new MinMaxSeries(METRIC_COLUMNS.length, SERIES_POINTS);
    this.episodeSeries = new MinMaxSeries(EPISODE_COLUMNS.length, SERIES_POINTS);
    this.compareSeries = new MinMaxSeries(EPISODE_COLUMNS.length, SERIES_POINTS);
    this.scatterRing = new RowRing(SCATTER_WIDTH, SCATTER_POINTS);
    this.player = new TracePlayer(TRACE_WIDTH, TRACE.flag);
    this.frame = (now) => this.onFrame(now);
    this.stale = new Set(TURNS);
    this.hiddenViews = new Set();
    this.turn = 0;
    this.columns = null;
    this.shownRow = null;
    this.calls = new Map();
    this.callId = 0;
    this.bindControls();
    this.state = freshState();
    this.attributeWatch = new MutationObserver((records) => this.onAttributes(records));
    this.attributeWatch.observe(this, { attributes: true });
    this.onVisibility = () => this.updateSuspended();
    this.onHash = () => this.onHashChange();
  }

  connectedCallback() {
    this.colors = readColors(this);
    this.charts = new ChartSet(this.chartSlots, this.colors);
    this.scheme = matchMedia('(prefers-color-scheme: dark)');
    this.onScheme = () => {
      this.colors = readColors(this);
      this.charts.setColors(this.colors);
      this.invalidate();
    };
    this.scheme.addEventListener('change', this.onScheme);
    this.applyLayout();
    this.startWorker();
    // Until the observer has seen the element on screen it counts as off screen.
    this.viewport = new IntersectionObserver((entries) => {
      this.state.onScreen = entries[entries.length - 1].isIntersecting;
      this.updateSuspended();
    });
    this.viewport.observe(this);
    document.addEventListener('visibilitychange', this.onVisibility);
    if (this.hasAttribute('sync-hash')) addEventListener('hashchange', this.onHash);
    this.updateSuspended();
    this.raf = requestAnimationFrame(this.frame);
  }

  disconnectedCallback() {
    cancelAnimationFrame(this.raf);
    this.scheme.removeEventListener('change', this.onScheme);
    this.viewport.disconnect();
    document.removeEventListener('visibilitychange', this.onVisibility);
    removeEventListener('hashchange', this.onHash);
    this.charts.destroy();
    this.stopWorker('the element was removed from the page');
  }

  // --- public API ---------------------------------------------------------

  get metrics() {
    return this.state.metrics;
  }

  play() {
    this.request('play');
  }

  pause() {
    this.post({ type: 'pause' });
  }

  reset() {
    this.request('reset');
  }

  step() {
    this.request('step');
  }

  watch({ greedy = true } = {}) {
    this.ui.greedy.value = greedy ? 'greedy' : 'sampled';
    this.post({ type: 'policy', mode: 'watch', greedy });
  }

  playYourself() {
    this.post({ type: 'policy', mode: 'play', greedy: true });
    this.ui.cartpole.tabIndex = 0;
    this.ui.cartpole.focus();
  }

  stopPolicy() {
    this.post({ type: 'policy', mode: null });
  }

  // Pushes the pole while the policy is watched or played: +1 to the right.
  poke(direction) {
    this.post({ type: 'poke', direction: Math.sign(direction) });
  }

  forward(obs) {
    return this.call('forward', Float32Array.from(obs));
  }

  exportWeights() {
    return this.call('exportWeights');
  }

  importWeights(json) {
    return this.call('importWeights', json);
  }

  exportRun() {
    return this.call('exportRun');
  }

  importRun(json) {
    return this.call('importRun', json);
  }

  metricsCsv() {
    return this.call('metricsCsv');
  }

  get shareLink() {
    const s = this.state;
    if (!s.runConfig) return null;
    const preset = s.presets[s.runPreset] ? s.runPreset : 'fast';
    const hash = encodeRun(s.runConfig, preset, s.presets[preset], s.fields, { compare: s.runCompare });
    const page = this.hasAttribute('sync-hash') ? new URL(location.href) : new URL(PLAYGROUND_PAGE);
    page.hash = hash;
    return page.href;
  }

  get debugState() {
    const s = this.state;
    const drawn = this.cartpole.last;
    return {
      loaded: s.loaded,
      running: s.running,
      suspended: s.suspended,
      error: s.error,
      metrics: s.metrics,
      episodes: s.metrics ? s.metrics.episodes : 0,
      episodesPlotted: this.charts ? this.charts.pointCount('reward') : 0,
      chartPoints: this.charts ? Object.fromEntries(CHART_IDS.map((id) => [id, this.charts.pointCount(id)])) : {},
      compareEpisodes: this.compareSeries.length,
      scatterPoints: this.scatterRing.length,
      formErrors: { ...s.formErrors },
      changed: [...s.changed],
      config: s.runConfig && { ...s.runConfig },
      compare: s.runCompare,
      compareMetrics: s.compareMetrics,
      presets: Object.keys(s.presets),
      notes: [...s.notes.keys()],
      note: this.ui.note.hidden ? null : this.ui.noteTitle.textContent,
      hidden: this.panels.filter((p) => p.hidden).map((p) => p.dataset.panel),
      canCheckpoint: s.canCheckpoint,
      policy: s.policyMode,
      envRow: this.shownRow,
      score: this.ui.score.textContent,
      layers: Object.keys(s.metrics?.layer_grad_norms ?? {}),
      cartpole: drawn && { x: drawn.x, theta: drawn.theta, axle: { ...drawn.geometry.axle }, tip: { ...drawn.geometry.tip } },
    };
  }

  debugDraw(x, theta) {
    return this.cartpole.draw(x, theta, this.colors);
  }

  // --- worker ---------------------------------------------------------------

  startWorker() {
    this.state = freshState();
    this.clearRun();
    try {
      this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    } catch (error) {
      this.showError(`The training worker could not be created: ${error.message}`);
      return;
    }
    this.worker.onmessage = (e) => this.onMessage(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.showError(`The training worker failed${e.message ? `: ${e.message}` : ' to load'}. Serve this page over http(s) with its built files next to it.`);
    };
    this.setSpeed(this.getAttribute('speed') ?? 'max');
  }

  stopWorker(why) {
    this.worker?.terminate();
    this.worker = null;
    for (const { reject } of this.calls.values()) reject(new Error(`a2c-playground: ${why}`));
    this.calls.clear();
  }

  post(message) {
    this.worker?.postMessage(message);
  }

  // A request the worker answers with a reply: a promise of its value.
  call(method, arg) {
    if (!this.worker) return Promise.reject(new Error(`${method}: the trainer is not running (${this.state.error ?? 'no worker'})`));
    const id = ++this.callId;
    return new Promise((resolve, reject) => {
      this.calls.set(id, { resolve, reject });
      this.post({ type: 'call', id, method, arg });
    });
  }

  onMessage(m) {
    const s = this.state;
    switch (m.type) {
      case 'loaded':
        this.onLoaded(m);
        break;
      case 'reset':
        s.runConfig = m.config;
        s.runPreset = s.requestedPreset ?? this.ui.preset.value;
        s.runCompare = m.compare ? s.requestedCompare : null;
        s.runA3c = m.compare ? (m.config.a3c_workers > 0 ? 'main' : 'compare') : null;
        s.metrics = m.metrics;
        s.compareMetrics = null;
        s.fresh = true;
        this.clearRun();
        this.showConfig(m.config);
        // The form now shows the run's own config: nothing is pending.
        s.changed = [];
        this.settings.markChanged([]);
        this.updateStats();
        this.showComparison();
        this.writeHash();
        break;
      case 'rejected':
        this.emitError(m.message);
        this.ui.formErr.textContent = m.message;
        this.ui.settings.open = true;
        break;
      case 'running':
        s.running = m.running;
        if (m.running) s.fresh = false;
        break;
      case 'validated':
        if (m.id === s.validateId) this.onValidated(m);
        break;
      case 'seed':
        this.ui.seed.value = String(m.seed);
        this.formChanged();
        break;
      case 'batch':
        this.onBatch(m);
        break;
      case 'policy':
        this.onPolicy(m);
        break;
      case 'reply': {
        const pending = this.calls.get(m.id);
        this.calls.delete(m.id);
        if (m.ok) pending?.resolve(m.value);
        else pending?.reject(new Error(m.message));
        break;
      }
      case 'error':
        this.showError(m.message);
        break;
      default:
        this.showError(`Unexpected message from the worker: ${m.type}`);
    }
    this.updateControls();
  }

  onLoaded(m) {
    const s = this.state;
    s.loaded = true;
    s.fields = m.fields;
    s.presets = m.presets;
    s.notes = new Map(m.notes.map((n) => [n.name, n]));
    s.canCheckpoint = m.canCheckpoint;
    this.ui.preset.replaceChildren(...Object.keys(m.presets).map((name) => new Option(name, name)));
    this.settings = new SettingsPanel(this.ui.fields, m.fields, 'field', () => this.formChanged());
    this.ui.status.textContent = '';
    this.applyLayout();
    const fromHash = this.hasAttribute('sync-hash') ? decodePairs(location.hash) : [];
    this.applySettings(fromHash.length > 0 ? fromHash : this.attributePairs(), {
      base: true,
      then: this.hasAttribute('autoplay') ? 'play' : 'start',
    });
  }

  onBatch(m) {
    const s = this.state;
    s.pullOutstanding = false;
    if (m.latest) {
      s.fresh = false;
      s.metrics = m.latest;
    }
    if (m.compareLatest) s.compareMetrics = m.compareLatest;
    this.metricSeries.pushColumns(m.metrics[0], m.metrics.slice(1));
    this.episodeSeries.pushColumns(m.episodes[0], m.episodes.slice(1));
    this.compareSeries.pushColumns(m.compare[0], m.compare.slice(1));
    this.scatterRing.pushRows(m.scatter);
    this.player.push(m.trace);
    const sps = m.metrics[1 + METRIC_COLUMNS.indexOf('sps')];
    if (sps.length > 0) s.sps = sps[sps.length - 1];
    s.batchArrived = Boolean(m.latest);
    if (m.latest) this.invalidate();
  }

  clearRun() {
    this.metricSeries.clear();
    this.episodeSeries.clear();
    this.compareSeries.clear();
    this.scatterRing.clear();
    this.player.clear();
    this.state.sps = NaN;
    this.invalidate();
    this.ui.marker.textContent = '';
    this.ui.score.textContent = '';
  }

  // --- attributes, links and layout -----------------------------------------

  attributePairs() {
    return this.getAttributeNames().map((name) => [name, this.getAttribute(name)]);
  }

  onAttributes(records) {
    const s = this.state;
    const names = new Set(records.map((r) => r.attributeName));
    // Speed applies at once; the worker queues it until it has loaded.
    if (names.has('speed') && this.worker) this.setSpeed(this.getAttribute('speed') ?? 'max');
    if (['controls', 'hide', 'charts'].some((n) => names.has(n))) this.applyLayout();
    if (!s.loaded) return;
    const fieldNames = s.fields.map((f) => f.name);
    const settings = [...names].filter((n) => n === 'preset' || n === 'seed' || n === 'compare' || isConfigName(n, fieldNames));
    if (settings.length === 0) return;
    // A new preset replaces every field, and the field attributes apply on top of it.
    const pairs = names.has('preset') ? this.attributePairs() : settings.map((n) => [n, this.getAttribute(n)]);
    this.applySettings(pairs, { base: names.has('preset'), then: null });
  }

  onHashChange() {
    const pairs = decodePairs(location.hash);
    if (pairs.length > 0 && this.state.loaded && location.hash.slice(1) !== this.state.hashWritten) {
      this.applySettings(pairs, { base: true, then: 'reset' });
    }
  }

  // Settings as name → text pairs (attributes, URL parameters, a link's hash)
  // into the form, where they apply like the user's edits. base: the pairs
  // describe a whole run (a preset plus changes), so fields they do not name
  // take the preset's value; a pair whose text is null removes that setting.
  // then: the action to request once every pair is valid: 'reset', 'play',
  // 'start' (a first run, unless a method call has already asked for one) or null.
  async applySettings(pairs, { base, then }) {
    const s = this.state;
    const present = pairs.filter(([, text]) => text !== null);
    const removed = pairs.filter(([, text]) => text === null).map(([name]) => name);
    const config = configFromPairs(present, s.fields);
    const compare = present.find(([name]) => name === 'compare');
    if (compare || removed.includes('compare')) this.setCompare(compare ? compare[1] : null, false);
    let seedText = present.find(([name]) => name === 'seed')?.[1];
    const presetName = config.preset ?? (base ? 'fast' : this.ui.preset.value);
    const preset = s.presets[presetName];
    if (preset && (base || 'preset' in config)) {
      this.ui.preset.value = presetName;
      this.settings.setValues(preset);
      seedText ??= String(preset.seed);
    }
    const formPreset = s.presets[this.ui.preset.value];
    for (const name of removed) {
      if (name === 'seed') seedText = String(formPreset.seed);
      else if (name in formPreset) this.settings.setValues({ [name]: formPreset[name] });
    }
    if (seedText !== undefined) this.ui.seed.value = seedText;
    const fields = Object.fromEntries(Object.entries(config).filter(([name]) => name !== 'preset' && name !== 'seed'));
    this.settings.setValues(fields);
    this.showNote();
    this.formChanged();
    // The validator's messages for the settings as given (a typo in a
    // number, an unknown name) go to the host page as a2c-error.
    const given = { ...config, preset: presetName };
    if (seedText !== undefined) given.seed = parseFieldValue(SEED_FIELD, seedText).value ?? seedText;
    let errors;
    try {
      ({ errors } = await this.call('validate', given));
    } catch (error) {
      errors = { '': error.message };
    }
    // A wrong preset makes every field's check fail with the same message.
    for (const message of new Set(Object.values(errors))) this.emitError(message);
    if (!then || Object.keys(errors).length > 0) return;
    if (then !== 'start') this.request(then);
    else if (!s.resetPosted) this.request('reset');
  }

  // `compare`: A3C workers for the run trained beside this one, as text.
  setCompare(text, restart) {
    const s = this.state;
    const field = s.fields.find((f) => f.name === 'a3c_workers');
    let workers = null;
    if (text !== null && text.trim() !== '' && text.trim() !== '0') {
      const parsed = parseFieldValue(field ?? { name: 'compare', type: 'int' }, text);
      const max = field?.max ?? 64;
      if ('error' in parsed || parsed.value < 1 || parsed.value > max) {
        const message = `compare: expected the number of A3C workers, an integer from 1 to ${max} (0 or empty: no comparison), got "${text}"`;
        this.ui.compareErr.textContent = message;
        this.emitError(message);
        return;
      }
      workers = parsed.value;
    }
    this.ui.compareErr.textContent = '';
    s.compare = workers;
    this.ui.compareOn.checked = workers !== null;
    if (workers !== null) this.ui.compareWorkers.value = String(workers);
    this.applyLayout();
    if (restart && s.runConfig) this.request('reset');
  }

  writeHash() {
    if (!this.hasAttribute('sync-hash')) return;
    const link = new URL(this.shareLink);
    this.state.hashWritten = link.hash.slice(1);
    history.replaceState(history.state, '', link.hash);
  }

  // What controls, hide and charts leave visible. Field names are known once
  // the trainer has loaded, so only then are unknown names reported.
  applyLayout() {
    const s = this.state;
    const names = s.fields.map((f) => f.name);
    const layout = layoutFrom({ controls: this.getAttribute('controls'), charts: this.getAttribute('charts'), hide: this.getAttribute('hide') }, names);
    if (s.loaded) {
      const report = layout.errors.join('\n');
      if (report !== s.layoutErrors) for (const message of layout.errors) this.emitError(message);
      s.layoutErrors = report;
    }
    // An empty comparison chart is clutter unless its switch is at hand.
    const controls = this.getAttribute('controls') ?? 'full';
    if (s.compare === null && controls !== 'full') layout.panels.add('compare');
    for (const panel of this.panels) panel.hidden = layout.panels.has(panel.dataset.panel);
    for (const column of [this.shadowRoot.querySelector('.left'), this.shadowRoot.querySelector('.charts')]) {
      column.hidden = [...column.querySelectorAll('[data-panel]')].every((p) => p.hidden);
    }
    this.settings?.setHidden(layout.fields);
    const hidden = new Set(TURNS.filter((id) => layout.panels.has(PANEL_OF[id] ?? id)));
    for (const id of this.hiddenViews) if (!hidden.has(id)) this.stale.add(id);
    this.hiddenViews = hidden;
  }

  // Off screen or in a hidden tab, nothing runs: no training, no drawing.
  updateSuspended() {
    const s = this.state;
    const on = !(s.onScreen && document.visibilityState === 'visible');
    if (on === s.suspended) return;
    s.suspended = on;
    this.post({ type: 'suspend', on });
  }

  // --- drawing --------------------------------------------------------------

  onFrame(now) {
    this.raf = requestAnimationFrame(this.frame);
    const s = this.state;
    const dt = s.lastFrame === null ? 0 : Math.min(now - s.lastFrame, 250);
    s.lastFrame = now;
    if (s.suspended) return;
    if (s.loaded && !s.pullOutstanding && !s.error) {
      s.pullOutstanding = true;
      this.post({ type: 'pull' });
    }
    this.drawNextView();
    this.drawEnv(now, dt);
    if (s.batchArrived) {
      s.batchArrived = false;
      this.updateStats();
      this.dispatchEvent(new CustomEvent('a2c-update', { detail: s.metrics, bubbles: true }));
    }
  }

  // The next chart or scatter, in turn, that has new data since it was drawn.
  drawNextView() {
    for (let i = 0; i < TURNS.length; i++) {
      const id = TURNS[(this.turn + i) % TURNS.length];
      if (!this.stale.has(id) || this.hiddenViews.has(id)) continue;
      this.stale.delete(id);
      this.turn = (this.turn + i + 1) % TURNS.length;
      if (id === 'scatter') this.drawScatter();
      else this.charts.update(id, this.chartColumns());
      return;
    }
  }

  chartColumns() {
    if (this.columns) return this.columns;
    const main = this.episodeSeries.columnsCopy();
    const other = this.compareSeries.columnsCopy();
    const a3cIsMain = this.state.runA3c === 'main';
    this.columns = {
      metrics: this.metricSeries.columnsCopy(),
      episodes: main,
      compare: this.state.runA3c ? { a2c: a3cIsMain ? other : main, a3c: a3cIsMain ? main : other } : null,
    };
    return this.columns;
  }

  // Every view has data it has not drawn yet.
  invalidate() {
    this.columns = null;
    for (const id of TURNS) this.stale.add(id);
  }

  drawScatter() {
    const drawn = this.scatter.draw(this.scatterRing, this.colors);
    setText(this.ui.ev, formatEv(drawn.explainedVariance));
    setText(this.ui.evFell, formatEv(drawn.explainedVarianceFell));
  }

  drawEnv(now, dt) {
    const { row, ended } = this.player.advance(dt);
    const s = this.state;
    if (ended) {
      const fell = ended[TRACE.flag] === FLAG_TERMINATED;
      this.ui.marker.textContent = `${fell ? 'pole fell' : 'time limit'} (return ${ended[TRACE.ret]})`;
      this.ui.marker.className = `marker ${fell ? 'fell' : 'time'}`;
      s.markerUntil = now + MARKER_MS;
    } else if (now > s.markerUntil) {
      setText(this.ui.marker, '');
    }
    if (!row) {
      if (!this.cartpole.last) this.cartpole.draw(0, 0, this.colors);
      return;
    }
    this.cartpole.draw(row[TRACE.x], row[TRACE.theta], this.colors);
    this.shownRow = { theta: row[TRACE.theta], theta_dot: row[TRACE.theta_dot], value: row[TRACE.value], episode: row[TRACE.episode] };
    setText(this.ui.envEpisode, String(row[TRACE.episode]));
    setText(this.ui.envReturn, String(row[TRACE.ret]));
    setText(this.ui.envValue, row[TRACE.value].toFixed(2));
    setMeter(this.ui.leftMeter, this.ui.leftBar, this.ui.leftText, row[TRACE.p_left]);
    setMeter(this.ui.rightMeter, this.ui.rightBar, this.ui.rightText, row[TRACE.p_right]);
  }

  updateStats() {
    const s = this.state;
    const m = s.metrics;
    if (!m) return;
    setText(this.ui.statStep, String(m.global_step));
    setText(this.ui.statUpdates, String(m.updates));
    setText(this.ui.statEpisodes, String(m.episodes));
    setText(this.ui.statMean, m.mean_reward == null || Number.isNaN(m.mean_reward) ? '—' : m.mean_reward.toFixed(1));
    setText(this.ui.statSps, Number.isFinite(s.sps) ? formatNumber(Math.round(s.sps)) : '—');
    this.diagnostics.show(m, s.runConfig);
    this.showComparison();
  }

  showComparison() {
    const s = this.state;
    const a3cIsMain = s.runA3c === 'main';
    const [a2c, a3c] = a3cIsMain ? [s.compareMetrics, s.metrics] : [s.metrics, s.compareMetrics];
    this.diagnostics.showComparison(s.runA3c ? a2c : null, s.runA3c ? a3c : null, a3cIsMain ? s.runConfig.a3c_workers : s.runCompare);
  }

  // The failure mode (or remedy) the chosen preset demonstrates.
  showNote() {
    const s = this.state;
    const note = s.notes.get(this.ui.preset.value);
    this.diagnostics.showNote(note, note?.remedy_preset && s.presets[note.remedy_preset] ? note.remedy_preset : null);
  }

  // --- watch and play -------------------------------------------------------

  onPolicy({ mode, greedy, ended }) {
    const s = this.state;
    const ui = this.ui;
    if (mode !== s.policyMode) {
      s.policyMode = mode;
      this.player.clear();
      this.player.setRate(speedRate(mode ? POLICY_SPEED : ui.speed.value));
      ui.score.textContent = '';
      if (!mode) ui.cartpole.tabIndex = -1;
    }
    setText(ui.cartTitle, mode === 'watch' ? `Watching the policy (${greedy ? 'greedy' : 'sampled'}, no learning)` : mode === 'play' ? 'You are playing: ← → push the cart' : 'Env 0');
    if (ended) {
      const how = ended.fell ? 'the pole fell' : 'the time limit';
      ui.score.textContent = ended.agentRet === null
        ? `Episode ${ended.episode}: return ${ended.ret} (${how}).`
        : `You: ${ended.ret} (${how}). The agent from the same start: ${ended.agentRet}.`;
    }
  }

  onKey(event, down) {
    if (this.state.policyMode !== 'play' || !(event.key in ARROWS)) return;
    event.preventDefault();
    const action = ARROWS[event.key];
    if (down) {
      if (this.state.key !== action) this.post({ type: 'key', action });
      this.state.key = action;
    } else if (this.state.key === action) {
      this.state.key = null;
      this.post({ type: 'key', action: null });
    }
  }

  // A click beside the pole pushes it away from the click.
  onCanvasClick(event) {
    const drawn = this.cartpole.last;
    if (!this.state.policyMode || !drawn) return;
    const { axle, tip } = drawn.geometry;
    const rect = this.ui.cartpole.getBoundingClientRect();
    const x = event.clientX - rect.left;
    const y = event.clientY - rect.top;
    const along = axle.y === tip.y ? 0 : Math.min(1, Math.max(0, (axle.y - y) / (axle.y - tip.y)));
    this.poke(x > axle.x + along * (tip.x - axle.x) ? -1 : 1);
  }

  // --- controls ---------------------------------------------------------------

  bindControls() {
    const ui = this.ui;
    ui.train.addEventListener('click', () => (this.state.running ? this.pause() : this.play()));
    ui.step.addEventListener('click', () => this.step());
    ui.reset.addEventListener('click', () => this.reset());
    ui.speed.addEventListener('change', () => this.setSpeed(ui.speed.value));
    ui.random.addEventListener('click', () => this.post({ type: 'randomSeed' }));
    ui.seed.addEventListener('input', () => this.formChanged());
    ui.preset.addEventListener('change', () => this.choosePreset(ui.preset.value));
    ui.applyRemedy.addEventListener('click', () => {
      const note = this.state.notes.get(ui.preset.value);
      if (note?.remedy_preset && this.choosePreset(note.remedy_preset)) this.request('restart');
    });
    ui.watch.addEventListener('click', () => this.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.greedy.addEventListener('change', () => this.state.policyMode === 'watch' && this.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.playYourself.addEventListener('click', () => this.playYourself());
    ui.stopPolicy.addEventListener('click', () => this.stopPolicy());
    ui.cartpole.addEventListener('keydown', (e) => this.onKey(e, true));
    ui.cartpole.addEventListener('keyup', (e) => this.onKey(e, false));
    ui.cartpole.addEventListener('click', (e) => this.onCanvasClick(e));
    ui.compareOn.addEventListener('change', () => this.setCompare(ui.compareOn.checked ? ui.compareWorkers.value : null, true));
    ui.compareWorkers.addEventListener('change', () => ui.compareOn.checked && this.setCompare(ui.compareWorkers.value, true));
  }

  setSpeed(speed) {
    let rate;
    try {
      rate = speedRate(speed);
    } catch (error) {
      this.emitError(error.message);
      return;
    }
    this.ui.speed.value = String(speed);
    if (!this.state.policyMode) this.player.setRate(rate);
    this.post({ type: 'speed', speed: String(speed) });
  }

  // A preset replaces every field shown except the seed. Returns whether it did.
  choosePreset(name) {
    const s = this.state;
    if (!s.presets[name]) {
      this.emitError(`preset must be one of ${Object.keys(s.presets).map((p) => `"${p}"`).join(', ')}, got "${name}"`);
      return false;
    }
    this.ui.preset.value = name;
    this.settings.setValues(s.presets[name]);
    this.showNote();
    this.formChanged();
    return true;
  }

  showConfig(config) {
    this.ui.seed.value = String(config.seed);
    this.settings.setValues(config);
    this.showNote();
    this.formChanged();
  }

  // The form as a config, checked here for syntax and by the worker for the rest.
  formChanged() {
    const s = this.state;
    if (!this.settings) return;
    const { values, errors } = this.settings.read();
    const seed = parseFieldValue(SEED_FIELD, this.ui.seed.value);
    if ('error' in seed) errors.seed = seed.error;
    s.formConfig = { preset: this.ui.preset.value, ...values, seed: seed.value };
    // What parses goes to the validator even when some field does not, so
    // every wrong field shows its message at once.
    s.syntaxErrors = errors;
    s.validateId += 1;
    s.checking = true;
    const checkable = Object.fromEntries(Object.entries(s.formConfig).filter(([, v]) => v !== undefined));
    this.post({ type: 'validate', id: s.validateId, config: checkable });
    this.updateControls();
  }

  onValidated(result) {
    const s = this.state;
    const errors = { ...result.errors, ...s.syntaxErrors };
    const config = Object.keys(s.syntaxErrors).length === 0 ? result.config : null;
    s.checking = false;
    s.formErrors = errors;
    this.settings.showErrors(errors);
    this.ui.seedErr.textContent = errors.seed ?? '';
    this.ui.presetErr.textContent = errors.preset ?? '';
    const shown = new Set([...this.settings.names, 'seed', 'preset']);
    this.ui.formErr.textContent = Object.entries(errors).filter(([k]) => !shown.has(k)).map(([, v]) => v).join('\n');
    if (Object.keys(errors).some((k) => this.settings.names.includes(k))) this.ui.settings.open = true;
    const fields = [...s.fields.filter((f) => f.name !== 'seed'), SEED_FIELD];
    s.changed = config && s.runConfig ? changedFields(config, s.runConfig, fields) : [];
    this.settings.markChanged(s.changed);
    // Actions asked for while the form was being checked run now, in order,
    // or are dropped if it turned out invalid.
    const pending = s.pending.splice(0);
    if (Object.keys(errors).length === 0) for (const action of pending) this.request(action);
    this.updateControls();
  }

  // Train, Step, Reset and restart (Reset, then Train): refused while the
  // form is invalid; a run that has not started yet takes the form's settings first.
  request(action) {
    const s = this.state;
    if (!s.loaded || s.error) return;
    if (action === 'play' && s.running) return;
    if (s.checking) {
      s.pending.push(action);
      return;
    }
    if (Object.keys(s.formErrors).length > 0) return;
    const fromForm = action === 'reset' || action === 'restart' || !s.runConfig || (s.fresh && s.changed.length > 0);
    if (!fromForm) {
      this.post({ type: action });
      return;
    }
    s.resetPosted = true;
    s.requestedPreset = s.formConfig.preset;
    s.requestedCompare = s.compare;
    const then = action === 'restart' ? 'play' : action === 'reset' ? null : action;
    this.post({ type: 'reset', config: s.formConfig, then, compare: s.compare });
  }

  updateControls() {
    const s = this.state;
    const ui = this.ui;
    const blocked = !s.loaded || Boolean(s.error);
    const invalid = Object.keys(s.formErrors).length > 0;
    const noRun = blocked || !s.runConfig;
    ui.train.textContent = s.running ? 'Pause' : 'Train';
    ui.train.disabled = blocked || (!s.running && invalid);
    ui.step.disabled = blocked || invalid;
    ui.reset.disabled = blocked || invalid;
    ui.random.disabled = blocked;
    ui.watch.disabled = noRun;
    ui.playYourself.disabled = noRun;
    ui.stopPolicy.hidden = !s.policyMode;
    this.share.enable(!noRun, s.canCheckpoint);
    if (s.error || !s.loaded) return;
    let status = '';
    if (invalid) status = 'Fix the highlighted settings to train.';
    else if (s.changed.length > 0) status = `Changed settings (${s.changed.join(', ')}) apply when you press ${s.fresh ? 'Train or ' : ''}Reset.`;
    ui.status.textContent = status;
    ui.status.classList.toggle('notice', status !== '');
    ui.settingsHint.textContent = s.changed.length > 0 ? `(${s.changed.length} changed: press Reset to apply)` : '(apply on Reset)';
  }

  showError(message) {
    const s = this.state;
    s.error = message;
    s.running = false;
    this.ui.error.hidden = false;
    this.ui.error.textContent = message;
    this.ui.status.textContent = '';
    this.updateControls();
    this.emitError(message);
  }

  emitError(message) {
    this.dispatchEvent(new CustomEvent('a2c-error', { detail: message, bubbles: true }));
  }
}

function freshState() {
  return {
    loaded: false,
    running: false,
    error: null,
    fields: [],
    presets: {},
    notes: new Map(),
    canCheckpoint: false,
    runConfig: null,
    runPreset: null,
    runCompare: null,
    runA3c: null,
    compareMetrics: null,
    requestedPreset: null,
    resetPosted: false,
    requestedCompare: null,
    compare: null,
    formConfig: null,
    formErrors: {},
    syntaxErrors: {},
    changed: [],
    checking: false,
    pending: [],
    validateId: 0,
    fresh: true,
    metrics: null,
    sps: NaN,
    pullOutstanding: false,
    batchArrived: false,
    lastFrame: null,
    markerUntil: 0,
    onScreen: false,
    suspended: false,
    policyMode: null,
    key: null,
    layoutErrors: '',
    hashWritten: null,
  };
}

function readColors(el) {
  const style = getComputedStyle(el);
  return Object.fromEntries(COLOR_NAMES.map((name) => [name, style.getPropertyValue(`--${name}`).trim()]));
}

if (!customElements.get('a2c-playground')) customElements.define('a2c-playground', A2cPlayground);
