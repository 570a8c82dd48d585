// <a2c-playground>: the whole playground as one custom element. Training runs
// in a worker (worker.js); this element only draws, once per animation frame.
//
// Attributes: preset ("fast" | "seed" | "sb3"), seed (integer), speed ("1" |
// "10" | "100" | "max", default "max"), autoplay (present = train on load;
// read once, when the element connects). Preset and seed changes go into the
// form and apply on Reset, like the user's edits.
// Methods: play(), pause(), reset(), step() (one update).
// Property: metrics (the latest metrics object, in the learner's names).
// Events: a2c-update (detail = metrics, at most once per frame),
//         a2c-error (detail = message).
// Test hooks: debugState (a snapshot of what is shown) and debugDraw(x, theta)
// (draws that cart-pole state now and returns the geometry drawn).

import css from './style.css?inline';
import uplotCss from 'uplot/dist/uPlot.min.css?inline';
import { TEMPLATE } from './template.js';
import { ChartSet, CHART_IDS } from './render/charts.js';
import { CartPoleView } from './render/cartpole.js';
import { ScatterView } from './render/scatter.js';
import { SettingsPanel } from './render/settings.js';
import { MinMaxSeries } from './lib/downsample.js';
import { RowRing } from './lib/ring.js';
import { TracePlayer } from './lib/playback.js';
import { SCATTER_WIDTH } from './lib/returns.js';
import { changedFields, parseFieldValue } from './lib/fields.js';
import { formatNumber } from './lib/format.js';
import { METRIC_COLUMNS, EPISODE_COLUMNS, TRACE, TRACE_WIDTH, FLAG_TERMINATED, speedRate, PRESETS } from './lib/protocol.js';

// The charts and the scatter take turns: at most one of them redraws per
// frame (each canvas that changes costs the compositor a copy), the cart
// every frame.
const TURNS = [...CHART_IDS, 'scatter'];
// How long the "pole fell" / "time limit" marker stays up.
const MARKER_MS = 1200;
const SCATTER_POINTS = 2000;
const SERIES_POINTS = 2048;
const SEED_FIELD = { name: 'seed', type: 'int' };
const COLOR_NAMES = ['bg', 'fg', 'muted', 'grid', 'accent', 'second', 'pole', 'ref', 'old', 'new'];

let sheet = null;
function styleSheet() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(uplotCss + css);
  }
  return sheet;
}

export class A2cPlayground extends HTMLElement {
  static observedAttributes = ['preset', 'seed', 'speed'];

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [styleSheet()];
    root.innerHTML = TEMPLATE;
    this.ui = Object.fromEntries([...root.querySelectorAll('[data-ref]')].map((el) => [el.dataset.ref, el]));
    this.chartSlots = Object.fromEntries([...root.querySelectorAll('[data-chart]')].map((el) => [el.dataset.chart, el]));
    this.cartpole = new CartPoleView(this.ui.cartpole);
    this.scatter = new ScatterView(this.ui.scatter);
    this.metricSeries = new MinMaxSeries(METRIC_COLUMNS.length, SERIES_POINTS);
    this.episodeSeries = new MinMaxSeries(EPISODE_COLUMNS.length, SERIES_POINTS);
    this.scatterRing = new RowRing(SCATTER_WIDTH, SCATTER_POINTS);
    this.player = new TracePlayer(TRACE_WIDTH, TRACE.flag);
    this.frame = (now) => this.onFrame(now);
    this.stale = new Set(TURNS);
    this.turn = 0;
    this.columns = null;
    this.bindControls();
    this.state = freshState();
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
    this.startWorker();
    this.raf = requestAnimationFrame(this.frame);
  }

  disconnectedCallback() {
    cancelAnimationFrame(this.raf);
    this.scheme.removeEventListener('change', this.onScheme);
    this.charts.destroy();
    this.worker?.terminate();
    this.worker = null;
  }

  attributeChangedCallback(name, old, value) {
    // Speed applies at once; the worker queues it until it has loaded.
    if (name === 'speed' && this.worker) this.setSpeed(value ?? 'max');
    if (!this.state.loaded) return;
    if (name === 'preset' && value !== null) this.choosePreset(value);
    if (name === 'seed' && value !== null) {
      this.ui.seed.value = value;
      this.formChanged();
    }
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

  get debugState() {
    const s = this.state;
    const drawn = this.cartpole.last;
    return {
      loaded: s.loaded,
      running: s.running,
      error: s.error,
      metrics: s.metrics,
      episodes: s.metrics ? s.metrics.episodes : 0,
      episodesPlotted: this.charts ? this.charts.pointCount('reward') : 0,
      scatterPoints: this.scatterRing.length,
      formErrors: { ...s.formErrors },
      changed: [...s.changed],
      config: s.runConfig && { ...s.runConfig },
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
    const config = { preset: this.getAttribute('preset') ?? 'fast' };
    const seed = this.getAttribute('seed');
    if (seed !== null) {
      const parsed = parseFieldValue(SEED_FIELD, seed);
      if ('error' in parsed) this.emitError(parsed.error);
      else config.seed = parsed.value;
    }
    this.setSpeed(this.getAttribute('speed') ?? 'max');
    this.post({ type: 'start', config, then: this.hasAttribute('autoplay') ? 'play' : null });
  }

  post(message) {
    this.worker?.postMessage(message);
  }

  onMessage(m) {
    const s = this.state;
    switch (m.type) {
      case 'loaded':
        s.loaded = true;
        s.fields = m.fields;
        s.presets = m.presets;
        this.settings = new SettingsPanel(this.ui.fields, m.fields, 'field', () => this.formChanged());
        this.ui.status.textContent = '';
        // Until the first run is in place (or if its attributes are invalid)
        // the form shows a preset, so there is always something to fix or start.
        this.ui.preset.value = PRESETS.includes(this.getAttribute('preset')) ? this.getAttribute('preset') : 'fast';
        this.showConfig(m.presets[this.ui.preset.value]);
        break;
      case 'reset':
        s.runConfig = m.config;
        s.metrics = m.metrics;
        s.fresh = true;
        this.clearRun();
        this.showConfig(m.config);
        // The form now shows the run's own config: nothing is pending.
        s.changed = [];
        this.settings.markChanged([]);
        this.updateStats();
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
      case 'error':
        this.showError(m.message);
        break;
      default:
        this.showError(`Unexpected message from the worker: ${m.type}`);
    }
    this.updateControls();
  }

  onBatch(m) {
    const s = this.state;
    s.pullOutstanding = false;
    s.fresh = false;
    s.metrics = m.latest;
    this.metricSeries.pushColumns(m.metrics[0], m.metrics.slice(1));
    this.episodeSeries.pushColumns(m.episodes[0], m.episodes.slice(1));
    this.scatterRing.pushRows(m.scatter);
    this.player.push(m.trace);
    const sps = m.metrics[1 + METRIC_COLUMNS.indexOf('sps')];
    if (sps.length > 0) s.sps = sps[sps.length - 1];
    s.batchArrived = true;
    this.invalidate();
  }

  clearRun() {
    this.metricSeries.clear();
    this.episodeSeries.clear();
    this.scatterRing.clear();
    this.player.clear();
    this.state.sps = NaN;
    this.invalidate();
    this.ui.marker.textContent = '';
  }

  // --- drawing --------------------------------------------------------------

  onFrame(now) {
    this.raf = requestAnimationFrame(this.frame);
    const s = this.state;
    const dt = s.lastFrame === null ? 0 : Math.min(now - s.lastFrame, 250);
    s.lastFrame = now;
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
      if (!this.stale.has(id)) continue;
      this.stale.delete(id);
      this.turn = (this.turn + i + 1) % TURNS.length;
      if (id === 'scatter') {
        this.drawScatter();
      } else {
        this.columns ??= { metrics: this.metricSeries.columnsCopy(), episodes: this.episodeSeries.columnsCopy() };
        this.charts.update(id, this.columns.metrics, this.columns.episodes);
      }
      return;
    }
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
    setText(this.ui.envEpisode, String(row[TRACE.episode]));
    setText(this.ui.envReturn, String(row[TRACE.ret]));
    setText(this.ui.envValue, row[TRACE.value].toFixed(2));
    setMeter(this.ui.leftMeter, this.ui.leftBar, this.ui.leftText, row[TRACE.p_left]);
    setMeter(this.ui.rightMeter, this.ui.rightBar, this.ui.rightText, row[TRACE.p_right]);
  }

  updateStats() {
    const m = this.state.metrics;
    if (!m) return;
    setText(this.ui.statStep, String(m.global_step));
    setText(this.ui.statUpdates, String(m.updates));
    setText(this.ui.statEpisodes, String(m.episodes));
    setText(this.ui.statMean, m.mean_reward == null || Number.isNaN(m.mean_reward) ? '—' : m.mean_reward.toFixed(1));
    setText(this.ui.statSps, Number.isFinite(this.state.sps) ? formatNumber(Math.round(this.state.sps)) : '—');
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
    this.player.setRate(rate);
    this.post({ type: 'speed', speed: String(speed) });
  }

  // A preset replaces every field shown except the seed.
  choosePreset(name) {
    const s = this.state;
    if (!PRESETS.includes(name)) {
      this.emitError(`preset must be one of ${PRESETS.map((p) => `"${p}"`).join(', ')}, got "${name}"`);
      return;
    }
    this.ui.preset.value = name;
    this.settings.setValues(s.presets[name]);
    this.formChanged();
  }

  showConfig(config) {
    if (PRESETS.includes(config.preset)) this.ui.preset.value = config.preset;
    this.ui.seed.value = String(config.seed);
    this.settings.setValues(config);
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
    s.validateId += 1;
    if (Object.keys(errors).length > 0) {
      this.onValidated({ errors, config: null });
    } else {
      s.checking = true;
      this.post({ type: 'validate', id: s.validateId, config: s.formConfig });
    }
    this.updateControls();
  }

  onValidated({ errors, config }) {
    const s = this.state;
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
    if (s.pendingAction && Object.keys(errors).length === 0) {
      const action = s.pendingAction;
      s.pendingAction = null;
      this.request(action);
    }
    s.pendingAction = null;
    this.updateControls();
  }

  // Train, Step and Reset: refused while the form is invalid; a run that has
  // not started yet takes the form's settings first.
  request(action) {
    const s = this.state;
    if (!s.loaded || s.error) return;
    if (action === 'play' && s.running) return;
    if (s.checking) {
      s.pendingAction = action;
      return;
    }
    if (Object.keys(s.formErrors).length > 0) return;
    const applySettings = action === 'reset' || !s.runConfig || (s.fresh && s.changed.length > 0);
    if (applySettings) this.post({ type: 'reset', config: s.formConfig, then: action === 'reset' ? null : action });
    else this.post({ type: action });
  }

  updateControls() {
    const s = this.state;
    const ui = this.ui;
    const blocked = !s.loaded || Boolean(s.error);
    const invalid = Object.keys(s.formErrors).length > 0;
    ui.train.textContent = s.running ? 'Pause' : 'Train';
    ui.train.disabled = blocked || (!s.running && invalid);
    ui.step.disabled = blocked || invalid;
    ui.reset.disabled = blocked || invalid;
    ui.random.disabled = blocked;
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
    runConfig: null,
    formConfig: null,
    formErrors: {},
    changed: [],
    checking: false,
    pendingAction: null,
    validateId: 0,
    fresh: true,
    metrics: null,
    sps: NaN,
    pullOutstanding: false,
    batchArrived: false,
    lastFrame: null,
    markerUntil: 0,
  };
}

function readColors(el) {
  const style = getComputedStyle(el);
  return Object.fromEntries(COLOR_NAMES.map((name) => [name, style.getPropertyValue(`--${name}`).trim()]));
}

function setMeter(meter, bar, text, p) {
  const shown = p.toFixed(2);
  if (text.textContent === shown) return;
  bar.style.transform = `scaleX(${shown})`;
  meter.setAttribute('aria-valuenow', shown);
  text.textContent = shown;
}

// Text that changes every frame is only written when it differs, so an
// unchanged readout costs no style or layout work.
function setText(el, text) {
  if (el.textContent !== text) el.textContent = text;
}

function formatEv(ev) {
  return Number.isFinite(ev) ? ev.toFixed(2) : '—';
}

if (!customElements.get('a2c-playground')) customElements.define('a2c-playground', A2cPlayground);
