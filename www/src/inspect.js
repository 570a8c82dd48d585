// The two panels that look inside the networks, "Inside one update" and the
// value and policy maps: each asks the worker for its data only while it is
// open and shown, at most one request at a time, after each new update (so
// Step shows exactly the update it made) and, while training, at most at
// its own pace, so they never hold training up. A figure may show only one
// of the two.

import { UpdateTable } from './render/update-table.js';
import { MapsView, PLANES } from './render/maps.js';
import { setText } from './render/text.js';
import { fixed } from './lib/format.js';
import { Feed } from './lib/feed.js';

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
    this.table = ui.updatePanel ? new UpdateTable(ui) : null;
    this.maps = ui.mapsPanel ? new MapsView(ui) : null;
    // The sliders' ranges per plane, from the trainer's own stateMap() answers.
    this.ranges = null;
    this.learning = false;
    this.feeds = { update: new Feed(REFRESH_MS.update), maps: new Feed(REFRESH_MS.maps) };
    if (this.maps) {
      this.mapsHint = ui.mapsNote.textContent;
      ui.mapPlane.addEventListener('change', () => this.showSliders());
      for (const slider of [ui.mapFixedA, ui.mapFixedB]) slider.addEventListener('input', () => this.showSliders());
    }
    this.clear();
  }

  // A new run: nothing fetched for it yet.
  clear() {
    for (const f of Object.values(this.feeds)) f.forget();
    this.learning = false;
    this.table?.clear();
    this.maps?.clear();
  }

  // The colour scheme changed: the maps are drawn again (their axes' colours).
  recolor() {
    this.feeds.maps.forget();
  }

  // Once per frame. run: the element's run (null before the first);
  // running: whether it trains; env: env 0's state shown now, or null.
  frame(now, run, running, env, colors) {
    this.maps?.mark(env);
    if (!run) return;
    const ui = this.ui;
    const updates = run.metrics?.updates ?? 0;
    if (this.table) {
      this.feeds.update.poll({ now, key: `${updates}`, running, open: isOpen(ui.updatePanel) },
        () => this.request('lastUpdate'),
        (batch) => this.table.show(batch, run.config),
        (error) => setText(ui.updateSummary, error.message));
    }
    if (!this.maps) return;
    if (!this.ranges) {
      if (isOpen(ui.mapsPanel)) this.learnRanges();
      return;
    }
    const spec = this.mapSpec();
    this.feeds.maps.poll({ now, key: `${updates}|${JSON.stringify(spec)}`, running, open: isOpen(ui.mapsPanel) },
      () => this.request('stateMap', spec),
      (map) => {
        this.maps.draw(map, colors);
        setText(ui.mapsNote, this.mapsHint);
      },
      (error) => setText(ui.mapsNote, error.message));
  }

  // Each plane's ranges (the sliders of the other plane), from two 2 × 2
  // maps. A refusal is shown and not asked again until the next run.
  learnRanges() {
    if (this.learning) return;
    this.learning = true;
    Promise.all(Object.keys(PLANES).map((plane) => this.request('stateMap', { plane, size: 2 })))
      .then((maps) => {
        this.ranges = Object.fromEntries(maps.map((m) => [m.plane, [m.x_range, m.y_range]]));
        this.showSliders();
      }, (error) => setText(this.ui.mapsNote, error.message));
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
    return this.maps?.draws ?? 0;
  }
}

function isOpen(panel) {
  return panel.open && !panel.hidden;
}
