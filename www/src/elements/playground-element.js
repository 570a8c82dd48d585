// <a2c-playground>: the whole playground, a run (run/run.js) and every part
// of it (figure/display.js) laid out in one shadow root (template.js). The
// parts are the ones <a2c-figure> shows one at a time; this element adds the
// layout attributes and the scripting of the whole.
//
// Attributes (read again whenever they change; settings apply on Reset, like
// the form's; element-attributes.js documents them for the package's types):
//   every config field, by its name (entropy_coef="0.05"), validated as the form is
//   preset, seed        the settings' base and the seed
//   speed               "1" | "5" | "10" | "100" | "max" (default), at once
//   autoplay            train on load (read once, when the element connects)
//   controls            "full" (default) | "minimal" (Train/Pause and Reset, nothing else) | "none"
//   hide                comma list of config fields or panels (layout.js PANELS)
//   charts              comma list of the views to show (layout.js CHARTS)
//   compare             the comparison (compare/comparisons.js): "a3c" or a number of A3C
//                       workers (a second run trained beside this one, at equal env
//                       steps; starts both afresh), "remedy" (the preset against its
//                       remedy, in "Run N seeds"); absent, "none" or 0: none
//   seeds               how many seeds "Run N seeds" trains, 1 (default) to 16
//   sync-hash           keep the run's settings in the page's URL hash and start from it
// Methods: play(), pause(), reset(), step() (one update), watch({greedy}),
//   playYourself({pace}) (0.5, default, or 1 × real time), stopPolicy(), poke(direction), restart() (a fresh worker); promises: forward(obs),
//   exportWeights(), importWeights(json), exportRun(), importRun(json) (resolves to what of a run saved by an older version starts afresh, or null), metricsCsv(),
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

import { TEMPLATE } from './template.js';
import { styleSheet } from './styles.js';
import { Display } from '../figure/display.js';
import { Run } from '../run/run.js';
import { RunHost } from './run-host.js';
import { VIEWS } from '../run/run-data.js';
import { debugState } from './debug.js';
import { layoutFrom } from './layout.js';
import { companionWorkers } from '../compare/comparisons.js';
import { ELEMENT_ATTRIBUTES } from './element-attributes.js';
import './run-element.js';
import './figure-element.js';

// The panel each view sits in, for the charts and hide attributes.
const PANEL_OF = { ev_cosine: 'diagnostics', entropy_coef: 'diagnostics', pg_variance: 'diagnostics', coupling: 'notes' };
const LAYOUT_ATTRIBUTES = ['controls', 'hide', 'charts'];

export class A2cPlayground extends RunHost {
  static attributeTable = ELEMENT_ATTRIBUTES;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [styleSheet()];
    root.innerHTML = TEMPLATE;
    this.session = new Run(this);
    this.display = new Display(root, this.session, { loaded: () => this.applyLayout(), compareChanged: () => this.applyLayout() });
    this.session.mountForm(this.display);
    this.layoutErrors = '';
    this.attributeWatch = new MutationObserver((records) => this.onAttributes(records));
    this.attributeWatch.observe(this, { attributes: true });
  }

  connectedCallback() {
    this.layoutErrors = '';
    this.session.connect();
    this.display.connect();
    this.applyLayout();
  }

  disconnectedCallback() {
    this.display.disconnect();
    this.session.disconnect();
  }

  // --- public API (metrics, config, play, pause, reset and step: RunHost's) ---

  watch({ greedy = true } = {}) {
    this.display.ui.greedy.value = greedy ? 'greedy' : 'sampled';
    this.session.watch({ greedy });
  }

  playYourself({ pace } = {}) {
    this.display.cart.playYourself(pace);
  }

  stopPolicy() {
    this.session.stopPolicy();
  }

  poke(direction) {
    this.session.poke(direction);
  }

  restart() {
    this.session.restart();
  }

  forward(obs) {
    return this.session.request('forward', Float32Array.from(obs));
  }

  exportWeights() {
    return this.session.exportWeights();
  }

  importWeights(json) {
    return this.session.importWeights(json);
  }

  exportRun() {
    return this.session.exportRun();
  }

  // Resolves once the saved run is in place, after any action asked for before.
  importRun(json) {
    return this.session.importRun(json);
  }

  metricsCsv() {
    return this.session.metricsCsv();
  }

  lastUpdate() {
    return this.session.request('lastUpdate');
  }

  runSeeds({ steps } = {}) {
    return this.display.seeds.run({ steps });
  }

  stopSeeds() {
    this.display.seeds.stop('stopped');
  }

  get seedRuns() {
    return this.display.seeds.seedRuns;
  }

  get compareSeedRuns() {
    return this.display.seeds.compareSeedRuns;
  }

  get shareLink() {
    return this.session.shareLink;
  }

  // The element as the tests see it.
  get debugState() {
    return debugState(this.session, this.display, this.panels());
  }

  debugDraw(x, theta) {
    return this.display.cart.view.draw(x, theta, this.display.colors);
  }

  debugCrashWorker() {
    this.session.client.notice('crash');
  }

  debugMemory() {
    return this.session.request('debugMemory');
  }

  // The worker itself (the tests watch what the element sends it).
  get worker() {
    return this.session.client.worker;
  }

  // --- attributes and layout --------------------------------------------------

  // Attributes set before the element is on a page are read when it connects.
  onAttributes(records) {
    if (!this.isConnected) return;
    const names = new Set(records.map((r) => r.attributeName));
    if (LAYOUT_ATTRIBUTES.some((n) => names.has(n))) this.applyLayout();
    this.session.links.onAttributes(names);
  }

  panels() {
    return [...this.shadowRoot.querySelectorAll('[data-panel]')];
  }

  // What controls, hide and charts leave visible. Field names are known once
  // the trainer has loaded, so only then are unknown names reported.
  applyLayout() {
    const { catalog, compare, settings } = this.session;
    const names = catalog?.fields.map((f) => f.name) ?? [];
    const layout = layoutFrom({ controls: this.getAttribute('controls'), charts: this.getAttribute('charts'), hide: this.getAttribute('hide') }, names);
    if (catalog) {
      const report = layout.errors.join('\n');
      if (report !== this.layoutErrors) for (const message of layout.errors) this.session.emitError(message);
      this.layoutErrors = report;
    }
    // The comparison chart draws the companion; without one it is clutter, unless its menu is at hand.
    const controls = this.getAttribute('controls') ?? 'full';
    if (companionWorkers(compare.choice) === null && controls !== 'full') layout.panels.add('compare');
    const panels = this.panels();
    for (const panel of panels) panel.hidden = layout.panels.has(panel.dataset.panel);
    // A column goes when its panels do (a panel inside another, such as the
    // policy buttons in the cart's panel, goes with its own), and the other
    // then takes the whole width.
    for (const column of [this.shadowRoot.querySelector('.left'), this.shadowRoot.querySelector('.charts')]) {
      column.hidden = [...column.querySelectorAll('[data-panel]')].every((p) => p.hidden || p.parentElement.closest('[data-panel]'));
    }
    settings?.setHidden(layout.fields);
    this.display.setHidden(new Set(VIEWS.filter((id) => layout.panels.has(PANEL_OF[id] ?? id))));
  }
}

if (!customElements.get('a2c-playground')) customElements.define('a2c-playground', A2cPlayground);
