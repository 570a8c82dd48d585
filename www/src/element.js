// <a2c-playground>: the whole playground as one custom element. Training runs
// in a worker (worker.js, reached through client.js); this element only
// draws (run-view.js), once per animation frame (frames.js).
//
// Attributes (read again whenever they change; settings apply on Reset, like
// the form's; lib/element-attributes.js documents them for the package's types):
//   every config field, by its name (entropy_coef="0.05"), validated as the form is
//   preset, seed        the settings' base and the seed
//   speed               "1" | "5" | "10" | "100" | "max" (default), at once
//   autoplay            train on load (read once, when the element connects)
//   controls            "full" (default) | "minimal" (Train and Reset) | "none"
//   hide                comma list of config fields or panels (lib/attributes.js PANELS)
//   charts              comma list of the views to show (lib/attributes.js CHARTS)
//   compare             the comparison (lib/compare.js): "a3c" or a number of A3C
//                       workers (a second run trained beside this one, at equal env
//                       steps; starts both afresh), "remedy" (the preset against its
//                       remedy, in "Run N seeds"); absent, "none" or 0: none
//   seeds               how many seeds "Run N seeds" trains, 1 (default) to 16
//   sync-hash           keep the run's settings in the page's URL hash and start from it
// Methods: play(), pause(), reset(), step() (one update), watch({greedy}),
//   playYourself(), stopPolicy(), poke(direction), restart() (a fresh worker); promises: forward(obs),
//   exportWeights(), importWeights(json), exportRun(), importRun(json), metricsCsv(),
//   lastUpdate() (the trainer's lastUpdate(): the batch the "Inside one update" panel shows),
//   runSeeds({steps}) (trains the seeds, each to `steps` env steps; resolves to seedRuns), stopSeeds().
// Properties: metrics (the latest metrics object, in the learner's names),
//   config (the run's full config), shareLink (a link that reproduces the current run),
//   seedRuns ([{seed, metrics}] of the last "Run N seeds", in seed order, or null),
//   compareSeedRuns ([{label, settings, runs: [{seed, metrics}]}], a setting each,
//   when that run compared settings; else null).
// Events: a2c-update (detail = metrics, at most once per frame),
//         a2c-run (detail = config: a new run is in place),
//         a2c-error (detail = message).
// Test hooks: debugState (a snapshot of what is shown), debugDraw(x, theta)
// (draws that cart-pole state now and returns the geometry drawn),
// debugCrashWorker() (the worker throws an uncaught error, as a crash would)
// and debugMemory() (a promise of {wasmBytes}, the trainer's wasm memory).
// A worker that fails after loading leaves a Restart button (restart()).
//
// Off screen or in a hidden tab the element pauses its worker, and resumes
// when seen again.

import css from './style.css?inline';
import uplotCss from 'uplot/dist/uPlot.min.css?inline';
import { TEMPLATE } from './template.js';
import { CHART_IDS } from './render/chart-specs.js';
import { LazyCharts } from './render/lazy-charts.js';
import { SharePanel } from './render/share.js';
import { RunView, VIEWS, PANEL_OF, VIEW_REDRAW_MS } from './run-view.js';
import { Inspector } from './inspect.js';
import { setText } from './render/text.js';
import { showFailure } from './render/failure.js';
import { WorkerClient } from './client.js';
import { FrameLoop } from './frames.js';
import { SettingsForm } from './settings-form.js';
import { PushPad } from './push-pad.js';
import { isConfigName, layoutFrom } from './lib/attributes.js';
import { encodeRun, decodePairs, staleLink } from './lib/share.js';
import { metricsObject } from './lib/metrics.js';
import { speedRate } from './lib/protocol.js';
import { andList } from './lib/format.js';
import { CompareGate, parseCompare, compareText } from './lib/compare.js';
import { SeedsPanel } from './seeds-panel.js';

const COLOR_NAMES = ['bg', 'fg', 'muted', 'grid', 'accent', 'second', 'third', 'pole', 'ref', 'old', 'new'];
// Watch and play are drawn in real time whatever the training speed.
const POLICY_SPEED = '1';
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
    this.view = new RunView(this.ui);
    this.share = new SharePanel(this.ui, this);
    this.inspect = new Inspector(this.ui, (method, arg) => this.client.request(method, arg));
    this.seeds = new SeedsPanel(this.ui, {
      settings: async () => {
        if (!this.form) return null;
        const { settings, errors } = await this.form.state.settled();
        return Object.keys(errors).length > 0 ? null : settings;
      },
      sides: (settings) => this.comparisonSides(settings),
      solve: () => this.catalog?.solve ?? null,
      colors: () => this.colors,
      parallel: () => navigator.hardwareConcurrency || 2,
      beforeRun: () => this.pause(),
      emitError: (message) => this.emitError(message),
      onCount: () => this.run && this.writeHash(),
    });
    this.pad = new PushPad(root, this.ui, { hold: (action) => this.client.notice('key', { action }), poke: (d) => this.poke(d) });
    this.bindControls();
    this.connection();
    this.attributeWatch = new MutationObserver((records) => this.onAttributes(records));
    this.attributeWatch.observe(this, { attributes: true });
    this.onVisibility = () => this.updateSuspended();
    this.onHash = () => this.onHashChange();
  }

  // What the element knows of its worker, reset each time it connects.
  connection() {
    // From the worker's 'loaded': {fields, presets, notes: Map, presetsVersion, solve}.
    this.catalog = null;
    // The run in place: {config, preset, names, metrics, fresh, compare:
    // {workers, a3cIsMain, names, metrics} | null}, or null before the first.
    this.run = null;
    // What the worker last said of itself.
    this.trainer = { running: false, policy: null, error: null };
    // The settings form (settings-form.js), once the fields are known.
    this.form = null;
    // Train, Step, Reset and the like run one after another (act()).
    this.actions = Promise.resolve();
    this.newMetrics = false;
    // What the element decides for itself.
    this.own = { onScreen: false, suspended: false, compare: null, layoutErrors: '', hashWritten: null, linkWarning: null, runNotice: null };
  }

  connectedCallback() {
    this.connection();
    this.colors = readColors(this);
    this.view.charts = new LazyCharts(this.chartSlots, this.colors, () => this.frames.invalidate());
    this.scheme = matchMedia('(prefers-color-scheme: dark)');
    this.onScheme = () => {
      this.colors = readColors(this);
      this.view.charts.setColors(this.colors);
      this.inspect.recolor();
      this.seeds.redraw();
      this.frames.invalidate();
    };
    this.scheme.addEventListener('change', this.onScheme);
    this.frames = new FrameLoop(VIEWS, {
      drawView: (id) => this.view.drawView(id, this.run, this.colors),
      viewFailed: (id, error) => this.view.failView(id, error),
      everyFrame: (now, dt) => this.everyFrame(now, dt),
      pull: () => this.client.notice('pull'),
      canPull: () => this.catalog !== null && !this.trainer.error,
      suspended: () => this.own.suspended,
    }, { redrawEveryMs: VIEW_REDRAW_MS });
    this.applyLayout();
    this.startWorker();
    // Until the observer has seen the element on screen it counts as off screen.
    this.viewport = new IntersectionObserver((entries) => {
      this.own.onScreen = entries[entries.length - 1].isIntersecting;
      this.updateSuspended();
    });
    this.viewport.observe(this);
    document.addEventListener('visibilitychange', this.onVisibility);
    if (this.hasAttribute('sync-hash')) addEventListener('hashchange', this.onHash);
    this.updateSuspended();
    this.frames.start();
  }

  disconnectedCallback() {
    this.frames.stop();
    this.scheme.removeEventListener('change', this.onScheme);
    this.viewport.disconnect();
    document.removeEventListener('visibilitychange', this.onVisibility);
    removeEventListener('hashchange', this.onHash);
    this.view.charts.destroy();
    this.seeds.stop('the element was removed from the page');
    this.client.stop('the element was removed from the page');
  }

  // --- public API ---------------------------------------------------------

  get metrics() {
    return this.run?.metrics ?? null;
  }

  get config() {
    return this.run ? { ...this.run.config } : null;
  }

  play() {
    this.act('play');
  }

  pause() {
    this.act('pause');
  }

  reset() {
    this.act('reset');
  }

  step() {
    this.act('step');
  }

  watch({ greedy = true } = {}) {
    this.ui.greedy.value = greedy ? 'greedy' : 'sampled';
    this.client.notice('policy', { mode: 'watch', greedy });
  }

  playYourself() {
    this.client.notice('policy', { mode: 'play', greedy: true });
    this.ui.cartpole.tabIndex = 0;
    this.ui.cartpole.focus();
  }

  stopPolicy() {
    this.client.notice('policy', { mode: null });
  }

  // Pushes the pole while the policy is watched or played: +1 to the right.
  poke(direction) {
    this.client.notice('poke', { direction: Math.sign(direction) });
  }

  forward(obs) {
    return this.client.request('forward', Float32Array.from(obs));
  }

  exportWeights() {
    return this.client.request('exportWeights');
  }

  importWeights(json) {
    return this.client.request('importWeights', json);
  }

  exportRun() {
    return this.client.request('exportRun');
  }

  // Resolves once the saved run is in place, after any action asked for before.
  importRun(json) {
    return this.queue(async () => {
      this.showRun(await this.client.request('importRun', json), this.ui.preset.value, null);
    });
  }

  metricsCsv() {
    return this.client.request('metricsCsv');
  }

  lastUpdate() {
    return this.client.request('lastUpdate');
  }

  runSeeds({ steps } = {}) {
    return this.seeds.run({ steps });
  }

  stopSeeds() {
    this.seeds.stop('stopped');
  }

  get seedRuns() {
    return this.seeds.seedRuns;
  }

  get compareSeedRuns() {
    return this.seeds.compareSeedRuns;
  }

  get shareLink() {
    if (!this.run) return null;
    const hash = encodeRun(this.run.config, this.run.preset, this.catalog.fields, { compare: compareText(this.own.compare), seeds: this.seeds.count > 1 ? this.seeds.count : null });
    const page = this.hasAttribute('sync-hash') ? new URL(location.href) : new URL(PLAYGROUND_PAGE);
    page.hash = hash;
    return page.href;
  }

  // The element as the tests see it.
  get debugState() {
    const { run, catalog, trainer } = this;
    const form = this.form?.state;
    const drawn = this.view.cartpole.last;
    const charts = this.view.charts;
    return {
      loaded: catalog !== null,
      running: trainer.running,
      suspended: this.own.suspended,
      error: trainer.error,
      metrics: this.metrics,
      episodes: run?.metrics ? run.metrics.episodes : 0,
      episodesPlotted: charts ? charts.pointCount('reward') : 0,
      chartPoints: charts ? Object.fromEntries(CHART_IDS.map((id) => [id, charts.pointCount(id)])) : {},
      chartRefs: charts ? Object.fromEntries(CHART_IDS.map((id) => [id, charts.refLabels(id)])) : {},
      compareEpisodes: this.view.compareEpisodes,
      scatterPoints: this.view.scatterPoints,
      scatterCompleted: this.view.scatterCompleted,
      mapDraws: this.inspect.mapDraws,
      seeds: this.seeds.debugState,
      formErrors: { ...form?.errors },
      changed: [...(form?.changed ?? [])],
      config: run && { ...run.config },
      compare: run?.compare?.workers ?? null,
      compareChoice: compareText(this.own.compare),
      compareMetrics: run?.compare?.metrics ?? null,
      presets: Object.keys(catalog?.presets ?? {}),
      notes: [...(catalog?.notes.keys() ?? [])],
      note: this.ui.note.hidden ? null : this.ui.noteTitle.textContent,
      hidden: this.panels.filter((p) => p.hidden).map((p) => p.dataset.panel),
      policy: trainer.policy,
      envRow: this.view.shownRow,
      score: this.ui.score.textContent,
      layers: Object.keys(run?.metrics?.layer_grad_norms ?? {}),
      cartpole: drawn && { x: drawn.x, theta: drawn.theta, axle: { ...drawn.geometry.axle }, tip: { ...drawn.geometry.tip } },
    };
  }

  debugDraw(x, theta) {
    return this.view.cartpole.draw(x, theta, this.colors);
  }

  debugCrashWorker() {
    this.client.notice('crash');
  }

  debugMemory() {
    return this.client.request('debugMemory');
  }

  // The worker itself (the tests watch what the element sends it).
  get worker() {
    return this.client.worker;
  }

  // --- worker ---------------------------------------------------------------

  startWorker() {
    this.clearRun();
    this.client = new WorkerClient((message) => this.onPush(message));
    this.client.start();
    this.setSpeed(this.getAttribute('speed') ?? 'max');
  }

  // A fresh worker after one failed: it loads again and starts a run from
  // the attributes, as on connecting.
  restart() {
    const { onScreen } = this.own;
    this.client.stop('the worker was restarted');
    this.ui.error.hidden = true;
    this.connection();
    this.own.onScreen = onScreen;
    this.frames.arrived();
    this.ui.status.textContent = 'Loading the trainer…';
    this.startWorker();
    this.updateSuspended();
    this.updateControls();
  }

  onPush(m) {
    switch (m.type) {
      case 'loaded':
        this.onLoaded(m);
        break;
      case 'batch':
        this.onBatch(m);
        break;
      case 'running':
        this.trainer.running = m.running;
        break;
      case 'policy':
        this.onPolicy(m);
        break;
      case 'error':
        this.showError(m.message);
        break;
    }
    this.updateControls();
  }

  onLoaded({ fields, presets, notes, presetsVersion, solve }) {
    this.catalog = { fields, presets, notes: new Map(notes.map((n) => [n.name, n])), presetsVersion, solve };
    const check = (config) => this.client.request('validate', config);
    this.compareGate = new CompareGate(check);
    this.form = new SettingsForm(this.ui, this.catalog, check, {
      onVerdict: () => {
        this.updateControls();
        this.checkCompare();
      },
      onPreset: () => this.showNote(),
    });
    this.ui.status.textContent = '';
    this.applyLayout();
    const then = this.hasAttribute('autoplay') ? 'play' : 'start';
    const fromHash = this.hasAttribute('sync-hash') ? decodePairs(location.hash) : [];
    if (fromHash.length > 0) this.applyLink(fromHash, then);
    else this.applySettings(this.attributePairs(), { base: true, then });
  }

  onBatch(batch) {
    this.frames.arrived();
    this.view.take(batch);
    const run = this.run;
    if (!run) return;
    if (batch.compareLatest && run.compare) run.compare.metrics = metricsObject(run.compare.names, batch.compareLatest);
    if (batch.latest) {
      run.fresh = false;
      run.metrics = metricsObject(run.names, batch.latest);
      this.newMetrics = true;
      this.frames.invalidate();
    }
  }

  // A run the worker has put in place (reset or importRun answered): its
  // preset's name and the A3C workers of the run beside it, as asked for.
  showRun({ config, names, metrics, compare }, preset, workers) {
    this.run = {
      config,
      preset,
      names,
      metrics: metricsObject(names, metrics),
      fresh: true,
      compare: compare && { workers, a3cIsMain: config.a3c_workers > 0, names: compare.names, metrics: null },
    };
    this.own.linkWarning = null;
    this.own.runNotice = null;
    this.clearRun();
    this.form.state.runChanged(config);
    this.form.showConfig(config);
    this.view.showStats(this.run);
    this.writeHash();
    this.updateControls();
    this.dispatchEvent(new CustomEvent('a2c-run', { detail: this.config, bubbles: true }));
  }

  clearRun() {
    this.view.clear();
    this.inspect.clear();
    this.frames?.invalidate();
  }

  everyFrame(now, dt) {
    this.view.drawEnv(now, dt, this.colors);
    this.inspect.frame(now, this.run, this.trainer.running, this.view.shownRow, this.colors);
    if (!this.newMetrics) return;
    this.newMetrics = false;
    this.view.showStats(this.run);
    this.dispatchEvent(new CustomEvent('a2c-update', { detail: this.run.metrics, bubbles: true }));
  }

  // --- actions ----------------------------------------------------------------

  // Runs task() after every action asked for before it; resolves or rejects as it does.
  queue(task) {
    const done = this.actions.then(task);
    this.actions = done.catch(() => {});
    return done;
  }

  // Train ('play'), Pause, Step, Reset, 'restart' (Reset, then Train) and
  // 'start' (a first run, unless an action has already made one), one after
  // another. Each but Pause waits for the form's check and is refused while
  // the form is invalid; a run that has not started yet takes the form's
  // settings first.
  act(action) {
    this.queue(() => this.perform(action)).catch((error) => {
      if (!this.trainer.error) this.emitError(error.message);
    });
  }

  async perform(action) {
    if (!this.catalog || this.trainer.error) return;
    if (action === 'pause') {
      this.client.notice('pause');
      return;
    }
    if (action === 'play' && this.trainer.running) return;
    const { settings, errors } = await this.form.state.settled();
    if (Object.keys(errors).length > 0 || settings === null) return;
    if (action === 'start' && this.run) return;
    if (this.form.state.takesForm(action, this.run)) await this.startRun(settings, action);
    if (action === 'play' || action === 'restart' || action === 'step') {
      this.run.fresh = false;
      await this.client.request(action === 'step' ? 'step' : 'play');
    }
  }

  // A fresh run of the form's settings; one the trainer refuses changes
  // nothing. Settings that have no A3C form start alone, and the page says
  // so where the run was asked for (the status line, or beside the remedy).
  async startRun(settings, action) {
    const choice = this.own.compare;
    let workers = choice?.name === 'a3c' ? choice.workers : null;
    const alone = workers === null ? null : (await this.compareGate.sides(choice, settings, this.catalog)).reason ?? null;
    if (alone) {
      this.setCompare(null, false);
      workers = null;
    }
    let run;
    try {
      run = await this.client.request('reset', { config: settings, compare: workers });
    } catch (error) {
      this.form.showRejection(error.message);
      throw error;
    }
    this.showRun(run, settings.preset, workers);
    if (alone) {
      this.own.runNotice = `${settings.preset} runs without the A3C comparison: ${alone}.`;
      if (action === 'restart') this.ui.remedyNote.textContent = this.own.runNotice;
      this.updateControls();
    }
  }

  // The settings "Run N seeds" trains: the comparison's sides, or the
  // settings alone, saying why, when these settings have no such comparison.
  async comparisonSides(settings) {
    const choice = this.own.compare;
    const found = choice && (await this.compareGate.sides(choice, settings, this.catalog));
    if (!found?.sides) return { sides: [{ label: settings.preset, settings }], alone: found ? `The seeds run without the comparison: ${found.reason}.` : null };
    return { sides: found.sides, alone: null };
  }

  // A choice these settings have no form of is off limits in the menu, with
  // the reason beside it; the one chosen says so, that the next run goes
  // without it. Choices other than A3C train in "Run N seeds", which the
  // line beside the menu says.
  async checkCompare() {
    const { settings, invalid } = this.form.state;
    const ui = this.ui;
    const chosen = this.own.compare;
    const lines = [];
    let compared = null;
    // Settings that are wrong themselves say so in the form, once; no
    // comparison repeats it.
    const valid = settings && !invalid && (await this.compareGate.reason(settings)) === null;
    for (const option of ui.compareChoice.options) {
      if (option.value === 'none') continue;
      // The rule for A3C is about A3C at all, so the number typed (or any) will do.
      const choice = option.value === chosen?.name ? chosen : { name: option.value, workers: Number(ui.compareWorkers.value) || 1 };
      const found = valid ? await this.compareGate.sides(choice, settings, this.catalog) : null;
      const reason = found?.reason ?? null;
      const isChosen = option.value === chosen?.name;
      option.disabled = reason !== null && !isChosen;
      if (reason !== null) lines.push(`${isChosen ? 'The next run goes without the comparison' : 'Not for these settings'} "${option.textContent}": ${reason}.`);
      else if (isChosen && found) compared = found.sides.map((s) => s.label);
      if (isChosen && compared && choice.name !== 'a3c') lines.push(`"Run N seeds" in the Seeds panel trains ${andList(compared)} on the same seeds.`);
    }
    ui.compareBlocked.textContent = lines.join(' ');
    this.seeds.setCompared(compared);
  }

  // --- attributes, links and layout -----------------------------------------

  attributePairs() {
    return this.getAttributeNames().map((name) => [name, this.getAttribute(name)]);
  }

  // Attributes set before the element is on a page are read when it connects.
  onAttributes(records) {
    if (!this.isConnected) return;
    const names = new Set(records.map((r) => r.attributeName));
    // Speed applies at once; the worker queues it until it has loaded.
    if (names.has('speed')) this.setSpeed(this.getAttribute('speed') ?? 'max');
    if (['controls', 'hide', 'charts'].some((n) => names.has(n))) this.applyLayout();
    if (!this.catalog) return;
    const fieldNames = this.catalog.fields.map((f) => f.name);
    const settings = [...names].filter((n) => n === 'preset' || n === 'seed' || n === 'compare' || n === 'seeds' || isConfigName(n, fieldNames));
    if (settings.length === 0) return;
    // A new preset replaces every field, and the field attributes apply on top of it.
    const pairs = names.has('preset') ? this.attributePairs() : settings.map((n) => [n, this.getAttribute(n)]);
    this.applySettings(pairs, { base: names.has('preset'), then: null });
  }

  onHashChange() {
    const pairs = decodePairs(location.hash);
    if (pairs.length > 0 && this.catalog && location.hash.slice(1) !== this.own.hashWritten) this.applyLink(pairs, 'reset');
  }

  // A link's settings (the page's hash) into the form, then `then` if they
  // replay the run the link was made from; if they cannot, the page says so
  // and starts nothing.
  applyLink(pairs, then) {
    const stale = staleLink(pairs, this.catalog.fields, this.catalog.presetsVersion);
    this.own.linkWarning = stale;
    if (stale) this.emitError(stale);
    this.applySettings(pairs, { base: true, then: stale ? null : then });
  }

  // Settings as name → text pairs (attributes, URL parameters, a link's hash)
  // into the form (SettingsForm.applyPairs); a pair whose text is null
  // removes that setting. then: the action (act()) once every pair is
  // valid, or null.
  async applySettings(pairs, { base, then }) {
    const present = pairs.filter(([, text]) => text !== null);
    const removed = pairs.filter(([, text]) => text === null).map(([name]) => name);
    const compare = present.find(([name]) => name === 'compare');
    if (compare || removed.includes('compare')) this.setCompare(compare ? compare[1] : null, false);
    const seeds = present.find(([name]) => name === 'seeds');
    if (seeds || removed.includes('seeds')) this.seeds.setCount(seeds ? seeds[1] : null);
    const given = this.form.applyPairs(present, removed, base);
    // The validator's messages for the settings as given (a typo in a
    // number, an unknown name) go to the host page as a2c-error.
    let errors;
    try {
      ({ errors } = await this.client.request('validate', given));
    } catch (error) {
      errors = { '': error.message };
    }
    // A wrong preset makes every field's check fail with the same message.
    for (const message of new Set(Object.values(errors))) this.emitError(message);
    if (then && Object.keys(errors).length === 0) this.act(then);
  }

  // `compare` (lib/compare.js's parseCompare) as text; null: none. A wrong
  // one is shown and reported, and the comparison stays. Only a change to
  // or from A3C, which trains beside the run, starts the run afresh.
  setCompare(text, restart) {
    const max = this.catalog?.fields.find((f) => f.name === 'a3c_workers')?.max ?? 64;
    const parsed = text === null ? { value: null } : parseCompare(text, max);
    if (parsed.error) {
      this.ui.compareErr.textContent = parsed.error;
      this.emitError(parsed.error);
      return;
    }
    const choice = parsed.value;
    const beside = (c) => (c?.name === 'a3c' ? c.workers : null);
    const changed = beside(choice) !== beside(this.own.compare);
    this.ui.compareErr.textContent = '';
    this.own.compare = choice;
    this.ui.compareChoice.value = choice?.name ?? 'none';
    if (choice?.name === 'a3c') this.ui.compareWorkers.value = String(choice.workers);
    this.ui.compareWorkers.disabled = choice !== null && choice.name !== 'a3c';
    this.applyLayout();
    if (this.form) this.checkCompare();
    if (this.run) this.writeHash();
    if (restart && changed && this.run) this.act('reset');
  }

  writeHash() {
    if (!this.hasAttribute('sync-hash')) return;
    const link = new URL(this.shareLink);
    this.own.hashWritten = link.hash.slice(1);
    history.replaceState(history.state, '', link.hash);
  }

  // What controls, hide and charts leave visible. Field names are known once
  // the trainer has loaded, so only then are unknown names reported.
  applyLayout() {
    const names = this.catalog?.fields.map((f) => f.name) ?? [];
    const layout = layoutFrom({ controls: this.getAttribute('controls'), charts: this.getAttribute('charts'), hide: this.getAttribute('hide') }, names);
    if (this.catalog) {
      const report = layout.errors.join('\n');
      if (report !== this.own.layoutErrors) for (const message of layout.errors) this.emitError(message);
      this.own.layoutErrors = report;
    }
    // An empty comparison chart is clutter unless its menu is at hand; only A3C trains beside the run.
    const controls = this.getAttribute('controls') ?? 'full';
    if (this.own.compare?.name !== 'a3c' && controls !== 'full') layout.panels.add('compare');
    for (const panel of this.panels) panel.hidden = layout.panels.has(panel.dataset.panel);
    // A column goes when its panels do (a panel inside another, such as the
    // policy buttons in the cart's panel, goes with its own), and the other
    // then takes the whole width.
    for (const column of [this.shadowRoot.querySelector('.left'), this.shadowRoot.querySelector('.charts')]) {
      column.hidden = [...column.querySelectorAll('[data-panel]')].every((p) => p.hidden || p.parentElement.closest('[data-panel]'));
    }
    this.form?.setHidden(layout.fields);
    this.frames.setHidden(new Set(VIEWS.filter((id) => layout.panels.has(PANEL_OF[id] ?? id))));
  }

  // Off screen or in a hidden tab, nothing runs: no training, no drawing.
  updateSuspended() {
    const on = !(this.own.onScreen && document.visibilityState === 'visible');
    if (on === this.own.suspended) return;
    this.own.suspended = on;
    this.client.notice('suspend', { on });
  }

  // The failure mode (or remedy) the chosen preset demonstrates.
  showNote() {
    const { notes, presets } = this.catalog;
    const note = notes.get(this.form.preset);
    this.ui.remedyNote.textContent = '';
    this.view.diagnostics.showNote(note, note?.remedy_preset && presets[note.remedy_preset] ? note.remedy_preset : null, presets[note?.failure_preset]);
    this.frames.invalidate();
  }

  // --- watch and play -------------------------------------------------------

  onPolicy({ mode, greedy, ended }) {
    const ui = this.ui;
    if (mode !== this.trainer.policy) {
      this.trainer.policy = mode;
      this.view.player.clear();
      this.view.player.setRate(speedRate(mode ? POLICY_SPEED : ui.speed.value));
      ui.score.textContent = '';
      this.pad.setMode(mode);
    }
    setText(ui.cartTitle, mode === 'watch' ? `Watching the policy (${greedy ? 'greedy' : 'sampled'}, no learning)` : mode === 'play' ? 'You are playing: ← → push the cart' : 'Env 0');
    if (ended) {
      const how = ended.fell ? 'the pole fell' : 'the time limit';
      ui.score.textContent = ended.agentRet === null
        ? `Episode ${ended.episode}: return ${ended.ret} (${how}).`
        : `You: ${ended.ret} (${how}). The agent from the same start: ${ended.agentRet}.`;
    }
  }

  // A click beside the pole pushes it away from the click.
  onCanvasClick(event) {
    const drawn = this.view.cartpole.last;
    if (!this.trainer.policy || !drawn) return;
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
    ui.train.addEventListener('click', () => (this.trainer.running ? this.pause() : this.play()));
    ui.step.addEventListener('click', () => this.step());
    ui.reset.addEventListener('click', () => this.reset());
    ui.speed.addEventListener('change', () => this.setSpeed(ui.speed.value));
    ui.speedMax.addEventListener('click', () => this.setSpeed('max'));
    ui.random.addEventListener('click', () => this.drawSeed());
    ui.seed.addEventListener('input', () => this.form?.changed());
    ui.preset.addEventListener('change', () => this.choosePreset(ui.preset.value));
    ui.applyRemedy.addEventListener('click', () => {
      const note = this.catalog.notes.get(ui.preset.value);
      if (note?.remedy_preset && this.choosePreset(note.remedy_preset)) this.act('restart');
    });
    ui.watch.addEventListener('click', () => this.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.greedy.addEventListener('change', () => this.trainer.policy === 'watch' && this.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.playYourself.addEventListener('click', () => this.playYourself());
    ui.stopPolicy.addEventListener('click', () => this.stopPolicy());
    ui.cartpole.addEventListener('click', (e) => this.onCanvasClick(e));
    const chooseCompare = () => this.setCompare(ui.compareChoice.value === 'a3c' ? ui.compareWorkers.value : ui.compareChoice.value, true);
    ui.compareChoice.addEventListener('change', chooseCompare);
    ui.compareWorkers.addEventListener('change', () => ui.compareChoice.value === 'a3c' && chooseCompare());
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
    this.ui.speedMax.hidden = String(speed) === 'max';
    if (!this.trainer.policy) this.view.player.setRate(rate);
    this.client.notice('speed', { speed: String(speed) });
  }

  async drawSeed() {
    try {
      this.ui.seed.value = String(await this.client.request('randomSeed'));
    } catch (error) {
      this.emitError(error.message);
      return;
    }
    this.form.changed();
  }

  // A preset replaces every field shown except the seed. Returns whether it did.
  choosePreset(name) {
    const error = this.form.choosePreset(name);
    if (error) this.emitError(error);
    return error === null;
  }

  updateControls() {
    const ui = this.ui;
    const { run, trainer } = this;
    const form = this.form?.state;
    const blocked = !this.catalog || Boolean(trainer.error);
    const invalid = Boolean(form?.invalid);
    const noRun = blocked || !run;
    // Called on every batch: text is written only when it changes, which costs no layout otherwise.
    setText(ui.train, trainer.running ? 'Pause' : 'Train');
    ui.train.disabled = blocked || (!trainer.running && invalid);
    ui.step.disabled = blocked || invalid;
    ui.reset.disabled = blocked || invalid;
    ui.random.disabled = blocked;
    ui.watch.disabled = noRun;
    ui.playYourself.disabled = noRun;
    ui.stopPolicy.hidden = !trainer.policy;
    this.share.enable(!noRun);
    if (blocked) return;
    const status = this.own.linkWarning ?? (form.status(run) || (this.own.runNotice ?? ''));
    setText(ui.status, status);
    ui.status.classList.toggle('notice', status !== '');
    ui.status.classList.toggle('failed', Boolean(form.errors.preset));
    setText(ui.settingsHint, form.hint());
  }

  showError(message) {
    this.trainer.error = message;
    this.trainer.running = false;
    // Starting afresh helps where the worker had loaded and then failed.
    showFailure(this.ui.error, message, this.catalog ? () => this.restart() : null);
    this.ui.status.textContent = '';
    this.updateControls();
    this.emitError(message);
  }

  emitError(message) {
    this.dispatchEvent(new CustomEvent('a2c-error', { detail: message, bubbles: true }));
  }
}

function readColors(el) {
  const style = getComputedStyle(el);
  return Object.fromEntries(COLOR_NAMES.map((name) => [name, style.getPropertyValue(`--${name}`).trim()]));
}

if (!customElements.get('a2c-playground')) customElements.define('a2c-playground', A2cPlayground);
