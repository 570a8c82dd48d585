// <a2c-figure run="ID" show="VIEW">: one view (figure/views.js) of the run
// of the <a2c-run id="ID"> on the page, anywhere on it; any number of
// figures follow one run. Without `run` the figure makes a run of its own from its
// own attributes, those of <a2c-run>, so one line embeds it:
// <a2c-figure show="reward" preset="seed" autoplay></a2c-figure>.
// `show` and `run` are read when the figure first connects; `controls`
// ("minimal": none but Train/Pause and Reset) trims its own controls.

import { A2cRun } from './run-element.js';
import { Run } from '../run/run.js';
import { RunHost } from './run-host.js';
import { Display } from '../figure/display.js';
import { FIGURE_ATTRIBUTES, RUN_SETTINGS } from './element-attributes.js';
import { isConfigName } from '../settings/pairs.js';
import { styleSheet } from './styles.js';
import { viewMarkup, unknownView } from '../figure/views.js';
import { ERROR } from '../figure/markup.js';
import { showFailure } from '../figure/failure.js';

export class A2cFigure extends RunHost {
  static attributeTable = FIGURE_ATTRIBUTES;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [styleSheet()];
    this.display = null;
    // The figure's own run, when it has no `run` attribute.
    this.ownRun = null;
    new MutationObserver((records) => {
      if (this.isConnected) this.ownRun?.links.onAttributes(new Set(records.map((r) => r.attributeName)));
    }).observe(this, { attributes: true });
  }

  connectedCallback() {
    // The run named may come later in a page still being parsed.
    if (!this.display && !this.build() && document.readyState === 'loading') {
      document.addEventListener('DOMContentLoaded', () => this.isConnected && this.connectedCallback(), { once: true });
      return;
    }
    if (!this.display) return;
    this.ownRun?.connect();
    this.display.connect();
  }

  disconnectedCallback() {
    if (!this.display) return;
    this.display.disconnect();
    this.ownRun?.disconnect();
  }

  // The view's markup and the run it shows; false, saying why, when the
  // attributes name no view or no run.
  build() {
    const markup = viewMarkup(this.getAttribute('show'));
    const id = this.getAttribute('run');
    const runEl = id === null ? null : document.getElementById(id);
    const why = markup === null ? unknownView(this.getAttribute('show'))
      : id !== null && !(runEl instanceof A2cRun) ? `run="${id}": no <a2c-run id="${id}"> on this page`
      : id !== null ? settingsBesideRun(this, runEl) : null;
    if (why) {
      if (document.readyState !== 'loading') this.fail(why);
      return false;
    }
    const run = runEl?.session ?? (this.ownRun = new Run(this));
    this.shadowRoot.innerHTML = markup;
    this.display = new Display(this.shadowRoot, run);
    return true;
  }

  fail(message) {
    this.shadowRoot.innerHTML = ERROR;
    showFailure(this.shadowRoot.querySelector('.error'), message, null);
    this.dispatchEvent(new CustomEvent('a2c-error', { detail: message, bubbles: true }));
  }

  // Its own run, or the <a2c-run>'s: RunHost's metrics, config, play(), … are that run's.
  get session() {
    return this.display?.run ?? null;
  }

  // The figure as the tests see it.
  get debugState() {
    const display = this.display;
    if (!display) return null;
    const { run } = display;
    return {
      view: this.getAttribute('show'),
      onScreen: display.onScreen,
      suspended: run.own.suspended,
      running: run.trainer.running,
      metrics: run.metrics,
      chartPoints: Object.fromEntries(Object.keys(display.slots).map((id) => [id, display.charts?.pointCount(id) ?? 0])),
      cartDrawn: display.cart?.view.last ? { ...display.cart.view.last.geometry.axle } : null,
    };
  }
}

if (!customElements.get('a2c-figure')) customElements.define('a2c-figure', A2cFigure);

// A figure that shows another element's run has no settings of its own: a
// run setting on it would be ignored, so it is refused, saying where it goes.
function settingsBesideRun(figure, runEl) {
  const fields = runEl.session?.catalog?.fields.map((f) => f.name) ?? [];
  const names = figure.getAttributeNames().filter((name) => RUN_SETTINGS.some((a) => a.name === name) || isConfigName(name, fields));
  if (names.length === 0) return null;
  const id = runEl.id;
  return `run="${id}": this figure shows <a2c-run id="${id}">'s run, which its own attributes set; ${names.join(', ')} on the figure would be ignored: put ${names.length === 1 ? 'it' : 'them'} on <a2c-run id="${id}">`;
}
