// The last update's gradient norm per layer, as bars on a log scale relative
// to the largest: a layer whose gradient is 1000× smaller than another's is
// one that barely learns, which a linear bar would hide.

import { formatNumber } from '../lib/format.js';

// Decades shown below the largest norm; smaller norms get the shortest bar.
const DECADES = 4;

export class LayerNorms {
  constructor(container) {
    this.container = container;
    this.rows = new Map();
    this.names = '';
  }

  // norms: {layer name: norm} (the metrics' layer_grad_norms), or null.
  show(norms) {
    const entries = Object.entries(norms ?? {});
    const names = entries.map(([n]) => n).join('\n');
    if (names !== this.names) this.build(entries.map(([n]) => n));
    const max = Math.max(...entries.map(([, v]) => v), 0);
    for (const [name, value] of entries) {
      const row = this.rows.get(name);
      const text = formatNumber(value);
      if (row.value.textContent === text) continue;
      const fraction = max > 0 && value > 0 ? Math.min(1, Math.max(0.02, 1 + Math.log10(value / max) / DECADES)) : 0.02;
      row.fill.style.transform = `scaleX(${fraction.toFixed(3)})`;
      row.value.textContent = text;
    }
  }

  build(names) {
    this.names = names.join('\n');
    this.rows.clear();
    this.container.replaceChildren();
    for (const name of names) {
      const label = document.createElement('span');
      label.className = 'label';
      label.textContent = name;
      const track = document.createElement('div');
      track.className = 'bar-track';
      const fill = document.createElement('div');
      fill.className = 'bar-fill';
      track.append(fill);
      const value = document.createElement('b');
      this.container.append(label, track, value);
      this.rows.set(name, { fill, value });
    }
  }
}
