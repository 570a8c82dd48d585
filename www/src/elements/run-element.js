// <a2c-run id="…">: one training run in one worker, for the figures that
// show it (<a2c-figure run="…">). It draws nothing, or with `controls` a
// small bar: "minimal" is Train/Pause and Reset, "full" adds Step and the
// speed.
//
// Attributes: every config field by its name, preset, seed, speed and
// autoplay, as <a2c-playground> takes them (and compare, seeds, sync-hash).
// Methods: play(), pause(), reset(), step(). Property: metrics.
// Events: a2c-update (detail = metrics), a2c-run (detail = config), a2c-error (detail = message).
//
// It trains only while one of its figures (or its bar) is on screen in a
// visible tab.

import { Run } from '../run/run.js';
import { RunHost } from './run-host.js';
import { Display } from '../figure/display.js';
import { styleSheet } from './styles.js';
import { viewMarkup } from '../figure/views.js';
import { RUN_ATTRIBUTES } from './element-attributes.js';

export class A2cRun extends RunHost {
  static attributeTable = RUN_ATTRIBUTES;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [styleSheet()];
    root.innerHTML = viewMarkup('controls');
    this.session = new Run(this);
    this.bar = new Display(root, this.session);
    new MutationObserver((records) => {
      if (this.isConnected) this.session.links.onAttributes(new Set(records.map((r) => r.attributeName)));
    }).observe(this, { attributes: true });
  }

  connectedCallback() {
    this.session.connect();
    this.bar.connect();
  }

  disconnectedCallback() {
    this.bar.disconnect();
    this.session.disconnect();
  }
}

if (!customElements.get('a2c-run')) customElements.define('a2c-run', A2cRun);
