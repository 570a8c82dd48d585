// The two panels that look inside the networks, "Inside one update" and the
// value and policy maps: each asks the worker for its data only while it is
// open and shown, at most one request at a time, after each new update (so
// Step shows exactly the update it made) and, while training, at most at
// its own pace, so they never hold training up.

import { UpdateTable } from './render/update-table.js';
import { MapsView, PLANES } from './render/maps.js';
import { setText } from './render/text.js';
import { fixed } from './lib/format.js';

// While training, the table refreshes twice a second; the maps, a batched
// forward pass of 64 × 64 states each, a little more than once a second.
const REFRESH_MS = { update: 500, maps: 900 };
// The grid of the maps: one batched forward pass of 64 × 64 states.
const MAP_SIZE = 64;

export class Inspector {
  // ui: the element's refs; request(method, arg): a promise of the worker's answer.
  constructor(ui, request) {
    this.ui = ui;
    this.request = request;
    this.table = new UpdateTable(ui);
    this.maps = new MapsView(ui);
    // The sliders' ranges per plane, from the trainer's own stateMap() answers.
    this.ranges = null;
    this.mapsHint = ui.mapsNote.textContent;
    this.feeds = {
      update: feed(ui.updatePanel, 'lastUpdate', () => undefined, REFRESH_MS.update),
      maps: feed(ui.mapsPanel, 'stateMap', () => this.mapSpec(), REFRESH_MS.maps),
    };
    ui.mapPlane.addEventListener('change', () => this.showSliders());
    for (const slider of [ui.mapFixedA, ui.mapFixedB]) slider.addEventListener('input', () => this.showSliders());
    this.clear();
  }

  // A new run: nothing fetched for it yet.
  clear() {
    for (const f of Object.values(this.feeds)) f.key = null;
    this.table.clear();
    this.maps.clear();
  }

  // The colour scheme changed: the maps are drawn again (their axes' colours).
  recolor() {
    this.feeds.maps.key = null;
  }

  // Once per frame. run: the element's run (null before the first);
  // running: whether it trains; env: env 0's state shown now, or null.
  frame(now, run, running, env, colors) {
    this.maps.mark(env);
    if (!run) return;
    const updates = run.metrics?.updates ?? 0;
    this.poll('update', now, `${updates}`, running, (batch) => this.table.show(batch, run.config));
    if (!this.ranges && isOpen(this.ui.mapsPanel)) this.learnRanges();
    else if (this.ranges) this.poll('maps', now, `${updates}|${JSON.stringify(this.mapSpec())}`, running, (map) => this.maps.draw(map, colors));
  }

  // Asks feed `name` again when its panel is open, no request is on its way
  // and its key (the update shown, the slice asked for) has changed, but no
  // sooner than its refresh interval after the last while training.
  poll(name, now, key, running, show) {
    const f = this.feeds[name];
    if (!isOpen(f.panel) || f.pending || key === f.key || (running && now - f.at < f.every)) return;
    f.pending = true;
    f.key = key;
    f.at = now;
    this.request(f.method, f.arg())
      .then((value) => {
        if (f.key !== key) return;
        show(value);
        if (name === 'maps') setText(this.ui.mapsNote, this.mapsHint);
      })
      .catch((error) => setText(name === 'update' ? this.ui.updateSummary : this.ui.mapsNote, error.message))
      .finally(() => {
        f.pending = false;
      });
  }

  // Each plane's ranges (the sliders of the other plane), from two 2 × 2 maps.
  learnRanges() {
    const f = this.feeds.maps;
    if (f.pending) return;
    f.pending = true;
    Promise.all(Object.keys(PLANES).map((plane) => this.request('stateMap', { plane, size: 2 })))
      .then((maps) => {
        this.ranges = Object.fromEntries(maps.map((m) => [m.plane, [m.x_range, m.y_range]]));
        this.showSliders();
      })
      .catch((error) => setText(this.ui.mapsNote, error.message))
      .finally(() => {
        f.pending = false;
      });
  }

  // The sliders hold the two state variables the chosen plane does not plot.
  showSliders() {
    const ui = this.ui;
    const plane = PLANES[ui.mapPlane.value];
    const other = Object.keys(PLANES).find((p) => p !== ui.mapPlane.value);
    const sliders = [ui.mapFixedA, ui.mapFixedB];
    const labels = [ui.mapFixedALabel, ui.mapFixedBLabel];
    sliders.forEach((slider, k) => {
      if (this.ranges && slider.dataset.plane !== ui.mapPlane.value) {
        const [lo, hi] = this.ranges[other][k];
        slider.min = String(lo);
        slider.max = String(hi);
        slider.step = String((hi - lo) / 100);
        slider.value = '0';
        slider.dataset.plane = ui.mapPlane.value;
      }
      setText(labels[k], `${plane.fixedLabels[k]} = ${fixed(Number(slider.value), 2)}`);
    });
  }

  mapSpec() {
    const ui = this.ui;
    return { plane: ui.mapPlane.value, fixed: [Number(ui.mapFixedA.value), Number(ui.mapFixedB.value)], size: MAP_SIZE };
  }

  get mapDraws() {
    return this.maps.draws;
  }
}

function feed(panel, method, arg, every) {
  return { panel, method, arg, every, key: null, at: -Infinity, pending: false };
}

function isOpen(panel) {
  return panel.open && !panel.hidden;
}
