// What the critic and the actor have learned: V(s) and π(right|s) over a
// 2-D slice of the state space, as the trainer's stateMap() computes them
// (one batched forward pass in the worker). Each map is size × size cells
// written once into ImageData and scaled up by drawImage, so a redraw costs
// next to nothing; the ring of env 0's state is a positioned element, moved
// every frame without redrawing the map.

import { fitCanvas } from '../ui/canvas.js';
import { setText } from '../ui/text.js';
import { fixed } from '../ui/format.js';

// The two slices: the axes drawn and the two state variables the sliders hold.
export const PLANES = {
  theta: { axes: ['θ (rad)', 'θ̇ (rad/s)'], state: ['theta', 'theta_dot'], fixed: ['x', 'x_dot'], fixedLabels: ['x', 'ẋ'] },
  x: { axes: ['x (m)', 'ẋ (m/s)'], state: ['x', 'x_dot'], fixed: ['theta', 'theta_dot'], fixedLabels: ['θ', 'θ̇'] },
};
// Colour ramps as [position, r, g, b]: V low → high (dark blue to yellow,
// readable in both schemes), π(right) from left (blue) through undecided
// (grey) to right (orange).
const VALUE_RAMP = [[0, 40, 30, 90], [0.35, 40, 110, 160], [0.7, 80, 180, 120], [1, 245, 225, 70]];
const POLICY_RAMP = [[0, 31, 111, 209], [0.5, 200, 200, 200], [1, 214, 90, 20]];
const PAD = { left: 40, right: 6, top: 6, bottom: 30 };
// Shades per ramp, looked up per cell rather than interpolated.
const SHADES = 256;

export class MapsView {
  // ui: the element's refs (mapValue, mapPolicy, their markers and legends).
  constructor(ui) {
    this.ui = ui;
    this.maps = [
      { canvas: ui.mapValue, marker: ui.mapValueMarker, legend: ui.mapValueLegend, lo: ui.mapValueLo, hi: ui.mapValueHi, ramp: VALUE_RAMP, key: 'value' },
      { canvas: ui.mapPolicy, marker: ui.mapPolicyMarker, legend: ui.mapPolicyLegend, lo: null, hi: null, ramp: POLICY_RAMP, key: 'p_right' },
    ];
    for (const m of this.maps) {
      m.ctx = m.canvas.getContext('2d');
      m.cells = document.createElement('canvas');
      m.legend.style.background = gradient(m.ramp);
      m.shades = Uint8Array.from({ length: SHADES * 3 }, (_, i) => rampAt(m.ramp, Math.floor(i / 3) / (SHADES - 1))[i % 3]);
    }
    this.shown = null;
    this.draws = 0;
  }

  clear() {
    this.shown = null;
    for (const m of this.maps) {
      m.ctx.clearRect(0, 0, m.canvas.width, m.canvas.height);
      m.marker.hidden = true;
    }
  }

  // map: stateMap()'s answer {plane, size, x_range, y_range, value, p_right}.
  draw(map, colors) {
    this.shown = map;
    this.draws += 1;
    for (const m of this.maps) {
      const data = map[m.key];
      let [lo, hi] = m.key === 'p_right' ? [0, 1] : extent(data);
      if (hi - lo < 1e-6) hi = lo + 1e-6;
      paint(m, map.size, data, lo, hi);
      const { width, height } = fitCanvas(m.canvas, m.ctx);
      const plot = { x: PAD.left, y: PAD.top, w: width - PAD.left - PAD.right, h: height - PAD.top - PAD.bottom };
      m.plot = plot;
      m.ctx.imageSmoothingEnabled = false;
      m.ctx.drawImage(m.cells, plot.x, plot.y, plot.w, plot.h);
      drawAxes(m.ctx, plot, map, colors);
      // V's colours span its own range, so its legend says what that is.
      if (m.lo) {
        setText(m.lo, fixed(lo, 2));
        setText(m.hi, fixed(hi, 2));
      }
    }
  }

  // Env 0's state now ({x, x_dot, theta, theta_dot}, or null), as a ring on both maps.
  mark(state) {
    const map = this.shown;
    for (const m of this.maps) {
      if (!map || !state || !m.plot) {
        m.marker.hidden = true;
        continue;
      }
      const [a, b] = PLANES[map.plane].state.map((name) => state[name]);
      const fx = clamp01((a - map.x_range[0]) / (map.x_range[1] - map.x_range[0]));
      const fy = clamp01((b - map.y_range[0]) / (map.y_range[1] - map.y_range[0]));
      m.marker.hidden = false;
      m.marker.style.transform = `translate(${(m.plot.x + fx * m.plot.w).toFixed(1)}px, ${(m.plot.y + (1 - fy) * m.plot.h).toFixed(1)}px)`;
    }
  }
}

// The cells of one map into its size × size canvas, row 0 (the y axis's low
// end) at the bottom.
function paint(m, size, data, lo, hi) {
  if (m.cells.width !== size) {
    m.cells.width = size;
    m.cells.height = size;
    m.image = new ImageData(size, size);
  }
  const px = m.image.data;
  const scale = (SHADES - 1) / (hi - lo);
  for (let row = 0; row < size; row++) {
    for (let col = 0; col < size; col++) {
      const v = data[row * size + col];
      const shade = 3 * Math.min(SHADES - 1, Math.max(0, Math.round((v - lo) * scale) || 0));
      const o = ((size - 1 - row) * size + col) * 4;
      px[o] = m.shades[shade];
      px[o + 1] = m.shades[shade + 1];
      px[o + 2] = m.shades[shade + 2];
      px[o + 3] = 255;
    }
  }
  m.cells.getContext('2d').putImageData(m.image, 0, 0);
}

function drawAxes(ctx, plot, map, colors) {
  const [xLabel, yLabel] = PLANES[map.plane].axes;
  ctx.fillStyle = colors.muted;
  ctx.font = '11px system-ui, sans-serif';
  ctx.textBaseline = 'top';
  const bottom = plot.y + plot.h + 3;
  ctx.textAlign = 'left';
  ctx.fillText(fixed(map.x_range[0], 2), plot.x, bottom);
  ctx.textAlign = 'right';
  ctx.fillText(fixed(map.x_range[1], 2), plot.x + plot.w, bottom);
  ctx.textAlign = 'center';
  ctx.fillText(xLabel, plot.x + plot.w / 2, bottom + 12);
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  ctx.fillText(fixed(map.y_range[1], 1), plot.x - 3, plot.y + 6);
  ctx.fillText(fixed(map.y_range[0], 1), plot.x - 3, plot.y + plot.h - 6);
  ctx.save();
  ctx.translate(10, plot.y + plot.h / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
}

function extent(data) {
  let lo = Infinity, hi = -Infinity;
  for (const v of data) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return [lo, hi];
}

function clamp01(f) {
  return Math.min(1, Math.max(0, f));
}

// The colour at f ∈ [0, 1] of a ramp, interpolated between its stops.
export function rampAt(ramp, f) {
  const t = clamp01(Number.isFinite(f) ? f : 0);
  let k = 1;
  while (k < ramp.length - 1 && ramp[k][0] < t) k++;
  const [p0, ...c0] = ramp[k - 1];
  const [p1, ...c1] = ramp[k];
  const u = (t - p0) / (p1 - p0);
  return c0.map((c, j) => Math.round(c + (c1[j] - c) * u));
}

function gradient(ramp) {
  return `linear-gradient(to right, ${ramp.map(([p, r, g, b]) => `rgb(${r}, ${g}, ${b}) ${p * 100}%`).join(', ')})`;
}
