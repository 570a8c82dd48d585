// The last update's gradient norm per layer, as bars on a log scale relative
// to the largest: a layer whose gradient is 1000× smaller than another's is
// one that barely learns, which a linear bar would hide. With several
// gradient steps per update (critic_updates > 1) each layer has two bars,
// the policy step's and the last value step's, on one scale.

import { formatNumber } from '../ui/format.js';

// Decades shown below the largest norm; smaller norms get the shortest bar.
const DECADES = 4;

export class LayerNorms {
  constructor(container) {
    this.container = container;
    this.rows = new Map();
    this.names = '';
  }

  // norms: {layer name: norm} (the metrics' layer_grad_norms), or null;
  // valueNorms: the metrics' value_layer_grad_norms ({} with one step).
  show(norms, valueNorms) {
    const steps = Object.keys(valueNorms ?? {}).length > 0 ? [['policy step', norms], ['value step', valueNorms]] : [['', norms]];
    const entries = Object.keys(norms ?? {}).flatMap((layer) => steps.map(([step, of]) => [layer, step, of[layer] ?? 0]));
    const names = entries.map(([layer, step]) => `${layer} ${step}`).join('\n');
    if (names !== this.names) this.build(entries, names);
    const max = Math.max(...entries.map(([, , v]) => v), 0);
    for (const [layer, step, value] of entries) {
      const row = this.rows.get(`${layer} ${step}`);
      const text = formatNumber(value);
      if (row.value.textContent === text) continue;
      const fraction = max > 0 && value > 0 ? Math.min(1, Math.max(0.02, 1 + Math.log10(value / max) / DECADES)) : 0.02;
      row.fill.style.transform = `scaleX(${fraction.toFixed(3)})`;
      row.value.textContent = text;
    }
  }

  // One row per layer and step, each named by both.
  build(entries, names) {
    this.names = names;
    this.rows.clear();
    this.container.replaceChildren();
    for (const [layer, step] of entries) {
      const label = document.createElement('span');
      label.className = 'label';
      label.textContent = step ? `${layer} · ${step}` : layer;
      const track = document.createElement('div');
      track.className = 'bar-track';
      const fill = document.createElement('div');
      fill.className = step === 'value step' ? 'bar-fill second' : 'bar-fill';
      track.append(fill);
      const value = document.createElement('b');
      this.container.append(label, track, value);
      this.rows.set(`${layer} ${step}`, { fill, value });
    }
  }
}
