// The value and policy maps' part of a figure: V(s) and π(right|s) over a
// slice of states, asked of the worker only while the panel is open and
// shown, at most one request at a time, after each new update (so Step
// shows exactly the update it made) and, while training, at most at its own
// pace, so it never holds training up; and env 0's state marked on them.

import { MapsView, PLANES } from './maps.js';
import { setText } from '../ui/text.js';
import { fixed } from '../ui/format.js';
import { Feed, isOpen } from '../ui/feed.js';

// While training, a little more than once a second: each map is a batched
// forward pass of MAP_SIZE × MAP_SIZE states.
const REFRESH_MS = 900;
const MAP_SIZE = 64;

export class MapsPart {
  // ui: the figure's refs; request(method, arg): a promise of the worker's answer.
  constructor(ui, request) {
    this.ui = ui;
    this.request = request;
    this.view = new MapsView(ui);
    // The sliders' ranges per plane, from the trainer's own stateMap() answers.
    this.ranges = null;
    this.learning = false;
    this.feed = new Feed(REFRESH_MS);
    this.hint = ui.mapsNote.textContent;
    ui.mapPlane.addEventListener('change', () => this.showSliders());
    for (const slider of [ui.mapFixedA, ui.mapFixedB]) slider.addEventListener('input', () => this.showSliders());
    this.clear();
  }

  // A new run: nothing fetched for it yet.
  clear() {
    this.feed.forget();
    this.learning = false;
    this.view.clear();
  }

  // The colour scheme changed: the maps are drawn again (their axes' colours).
  recolor() {
    this.feed.forget();
  }

  // Once per frame. run: the element's run (null before the first);
  // running: whether it trains; env: env 0's state shown now, or null.
  frame(now, run, running, env, colors) {
    this.view.mark(env);
    if (!run) return;
    const ui = this.ui;
    if (!this.ranges) {
      if (isOpen(ui.mapsPanel)) this.learnRanges();
      return;
    }
    const spec = this.mapSpec();
    this.feed.poll({ now, key: `${run.metrics?.updates ?? 0}|${JSON.stringify(spec)}`, running, open: isOpen(ui.mapsPanel) },
      () => this.request('stateMap', spec),
      (map) => {
        this.view.draw(map, colors);
        setText(ui.mapsNote, this.hint);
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

  // How many times the maps have been drawn (the tests count them).
  get draws() {
    return this.view.draws;
  }
}
