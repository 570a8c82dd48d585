// The training charts, with their library loaded on its own (a dynamic
// import), so that a library that fails to load or to evaluate (an Intl it
// cannot use, a blocked file) costs the charts and nothing else: each chart's
// slot then says so in one line. Until the library is there, the data is
// kept and drawn once it is.

import { showFallback } from '../ui/fallback.js';

export class LazyCharts {
  // slots: {id: element} where each chart goes; onReady(): the charts can draw.
  constructor(slots, colors, onReady) {
    this.slots = slots;
    this.colors = colors;
    this.set = null;
    this.failed = new Map();
    this.destroyed = false;
    import('./charts.js')
      .then(({ ChartSet }) => {
        if (this.destroyed) return;
        this.set = new ChartSet(slots, this.colors);
        onReady();
      })
      .catch((error) => {
        this.set = null;
        for (const id of Object.keys(this.slots)) this.fail(id, error);
      });
  }

  update(id, data) {
    if (this.failed.has(id) || !this.set || !this.slots[id]) return;
    try {
      this.set.update(id, data);
    } catch (error) {
      this.fail(id, error);
    }
  }

  // A chart that cannot draw says why in its slot, and is not drawn again.
  fail(id, error) {
    if (this.failed.has(id)) return;
    this.failed.set(id, error);
    showFallback(this.slots[id], 'This chart', error);
  }

  pointCount(id) {
    return this.set && this.slots[id] && !this.failed.has(id) ? this.set.pointCount(id) : 0;
  }

  refLabels(id) {
    return this.set && this.slots[id] && !this.failed.has(id) ? this.set.refLabels(id) : [];
  }

  setColors(colors) {
    this.colors = colors;
    this.set?.setColors(colors);
  }

  destroy() {
    this.destroyed = true;
    this.set?.destroy();
  }
}
