// The critic's report card: predicted V(s_t) against the discounted return
// G_t actually obtained from s_t, for the steps of recently finished episodes.
// Points on y = x are a perfect critic. An episode cut by the time limit has
// its return completed past the limit (by the trainer, off the training
// clock), so a solved agent's points still say how good its critic is. Drawn by hand: uPlot's scatter mode
// cannot colour each point by its own age.

import { fitCanvas } from '../ui/canvas.js';
import { niceTicks } from '../ui/ticks.js';
import { SCATTER_WIDTH, SCATTER_RETURN, SCATTER_VALUE, SCATTER_COMPLETED, SCATTER_EPISODE } from '../worker/protocol.js';

const PAD = { left: 46, right: 10, top: 10, bottom: 34 };
const AGE_SHADES = 12;

export class ScatterView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.rows = new Float32Array(0);
    this.colors = null;
    this.hover = null;
    canvas.addEventListener('pointermove', (e) => this.pointAt(e.offsetX, e.offsetY));
    canvas.addEventListener('pointerleave', () => this.pointAt(null, null));
  }

  // rows: flat scatter rows, oldest first. Returns what it drew: the number
  // of points (their explained variance comes with them, from the learner).
  draw(rows, colors) {
    this.rows = rows;
    this.colors = colors;
    const { canvas, ctx } = this;
    const { width, height } = fitCanvas(canvas, ctx);

    const n = rows.length / SCATTER_WIDTH;
    const g = new Float64Array(n);
    const v = new Float64Array(n);
    const completed = new Uint8Array(n);
    const episode = new Float64Array(n);
    let lo = Infinity, hi = -Infinity, newest = -Infinity, oldest = Infinity;
    for (let i = 0; i < n; i++) {
      const row = this.row(i);
      g[i] = row[SCATTER_RETURN];
      v[i] = row[SCATTER_VALUE];
      completed[i] = row[SCATTER_COMPLETED];
      lo = Math.min(lo, g[i], v[i]);
      hi = Math.max(hi, g[i], v[i]);
      episode[i] = row[SCATTER_EPISODE];
      newest = Math.max(newest, episode[i]);
      oldest = Math.min(oldest, episode[i]);
    }
    if (n === 0) { lo = 0; hi = 1; }
    // One range for both axes, so y = x is the diagonal and errors look alike both ways.
    const margin = (hi - lo) * 0.05 || 1;
    lo -= margin;
    hi += margin;
    const plot = { x: PAD.left, y: PAD.top, w: width - PAD.left - PAD.right, h: height - PAD.top - PAD.bottom };
    const px = (val) => plot.x + ((val - lo) / (hi - lo)) * plot.w;
    const py = (val) => plot.y + plot.h - ((val - lo) / (hi - lo)) * plot.h;
    this.transform = { px, py };

    this.drawAxes(plot, lo, hi, px, py);

    ctx.strokeStyle = colors.muted;
    ctx.setLineDash([4, 4]);
    ctx.beginPath();
    ctx.moveTo(px(lo), py(lo));
    ctx.lineTo(px(hi), py(hi));
    ctx.stroke();
    ctx.setLineDash([]);

    // Oldest first, so the newest points lie on top.
    const shades = ageShades(colors.old, colors.new);
    const span = Math.max(1, newest - oldest);
    const shadeOf = episode.map((ep) => Math.min(AGE_SHADES - 1, Math.floor(((ep - oldest) / span) * AGE_SHADES)));
    ctx.lineWidth = 1;
    for (let shade = 0; shade < AGE_SHADES; shade++) {
      ctx.fillStyle = shades[shade];
      ctx.strokeStyle = shades[shade];
      for (let i = 0; i < n; i++) {
        if (shadeOf[i] !== shade) continue;
        const x = px(g[i]), y = py(v[i]);
        if (completed[i]) ctx.strokeRect(x - 2.5, y - 2.5, 5, 5);
        else ctx.fillRect(x - 2, y - 2, 4, 4);
      }
    }
    if (this.hover) this.drawHover();
    return { points: n };
  }

  drawAxes(plot, lo, hi, px, py) {
    const { ctx, colors } = this;
    ctx.strokeStyle = colors.grid;
    ctx.fillStyle = colors.muted;
    ctx.lineWidth = 1;
    ctx.font = '11px system-ui, sans-serif';
    const ticks = niceTicks(lo, hi, 5);
    ctx.beginPath();
    for (const t of ticks) {
      ctx.moveTo(px(t), plot.y);
      ctx.lineTo(px(t), plot.y + plot.h);
      ctx.moveTo(plot.x, py(t));
      ctx.lineTo(plot.x + plot.w, py(t));
    }
    ctx.stroke();
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const t of ticks) ctx.fillText(String(t), px(t), plot.y + plot.h + 3);
    ctx.fillText('G_t, discounted return obtained', plot.x + plot.w / 2, plot.y + plot.h + 18);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const t of ticks) ctx.fillText(String(t), plot.x - 4, py(t));
    ctx.save();
    ctx.translate(11, plot.y + plot.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('V(s_t), predicted', 0, 0);
    ctx.restore();
  }

  // Hover: the nearest point within 10 px shows its values.
  pointAt(x, y) {
    if (x === null || !this.colors || !this.transform) {
      this.hover = null;
    } else {
      let best = null, bestD = 100;
      for (let i = 0; i < this.rows.length / SCATTER_WIDTH; i++) {
        const row = this.row(i);
        const d = (this.transform.px(row[SCATTER_RETURN]) - x) ** 2 + (this.transform.py(row[SCATTER_VALUE]) - y) ** 2;
        if (d < bestD) { bestD = d; best = Array.from(row); }
      }
      this.hover = best;
    }
    if (this.colors) this.draw(this.rows, this.colors);
  }

  row(i) {
    return this.rows.subarray(i * SCATTER_WIDTH, (i + 1) * SCATTER_WIDTH);
  }

  drawHover() {
    const { ctx, hover, transform } = this;
    const x = transform.px(hover[SCATTER_RETURN]);
    const y = transform.py(hover[SCATTER_VALUE]);
    const text = `G = ${hover[SCATTER_RETURN].toFixed(2)}, V = ${hover[SCATTER_VALUE].toFixed(2)} · episode ${hover[SCATTER_EPISODE]}${hover[SCATTER_COMPLETED] ? ' (time limit, return completed)' : ' (pole fell)'}`;
    ctx.font = '12px system-ui, sans-serif';
    const w = ctx.measureText(text).width + 10;
    const left = Math.min(Math.max(x + 8, 0), this.canvas.clientWidth - w);
    const top = Math.max(y - 26, 0);
    ctx.fillStyle = this.colors.bg;
    ctx.strokeStyle = this.colors.fg;
    ctx.fillRect(left, top, w, 20);
    ctx.strokeRect(left, top, w, 20);
    ctx.fillStyle = this.colors.fg;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, left + 5, top + 10);
    ctx.beginPath();
    ctx.arc(x, y, 5, 0, 2 * Math.PI);
    ctx.stroke();
  }
}

// AGE_SHADES colours from `old` to `new` (both "#rrggbb").
function ageShades(oldHex, newHex) {
  const a = hexRgb(oldHex), b = hexRgb(newHex);
  return Array.from({ length: AGE_SHADES }, (_, i) => {
    const f = i / (AGE_SHADES - 1);
    const c = a.map((av, k) => Math.round(av + (b[k] - av) * f));
    return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
  });
}

function hexRgb(hex) {
  const h = hex.trim().replace('#', '');
  return [0, 2, 4].map((i) => parseInt(h.slice(i, i + 2), 16));
}
