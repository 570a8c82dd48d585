// Several seeds of one setting on one chart: the min–max band, the
// interquartile band and the median of the solve test's window mean over
// seeds against env steps, each seed as a thin line under them, and the
// solve threshold dashed. Drawn by hand, since uPlot has no bands over a
// varying number of series.

import { fitCanvas } from './canvas.js';
import { niceTicks } from '../lib/ticks.js';
import { formatNumber } from '../lib/format.js';

const PAD = { left: 40, right: 22, top: 8, bottom: 30 };
// CartPole-v1's most reward in an episode.
const TOP = 500;

// canvas: the chart's; rows: bands() rows [x, min, q1, median, q3, max];
// curves: the seeds' SeedCurves; budget: env steps per seed; reward: the
// solve threshold. Returns what it drew: {bandPoints, seedLines}.
export function drawBands(canvas, { rows, curves, budget, reward }, colors) {
  const ctx = canvas.getContext('2d');
  const { width, height } = fitCanvas(canvas, ctx);
  const plot = { x: PAD.left, y: PAD.top, w: width - PAD.left - PAD.right, h: height - PAD.top - PAD.bottom };
  const px = (v) => plot.x + (v / budget) * plot.w;
  const py = (v) => plot.y + plot.h - (v / TOP) * plot.h;

  ctx.font = '11px system-ui, sans-serif';
  ctx.lineWidth = 1;
  ctx.strokeStyle = colors.grid;
  ctx.fillStyle = colors.muted;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const y of niceTicks(0, TOP, 5)) {
    line(ctx, [[plot.x, py(y)], [plot.x + plot.w, py(y)]]);
    ctx.fillText(String(y), plot.x - 4, py(y));
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const x of niceTicks(0, budget, Math.max(2, Math.floor(plot.w / 80)))) ctx.fillText(formatNumber(x), px(x), plot.y + plot.h + 4);
  ctx.fillText('env steps', plot.x + plot.w / 2, plot.y + plot.h + 16);

  ctx.strokeStyle = colors.ref;
  ctx.setLineDash([4, 3]);
  line(ctx, [[plot.x, py(reward)], [plot.x + plot.w, py(reward)]]);
  ctx.setLineDash([]);
  ctx.fillStyle = colors.ref;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'bottom';
  ctx.fillText(`solved (${reward})`, plot.x + plot.w, py(reward) - 2);

  ctx.strokeStyle = colors.muted;
  ctx.globalAlpha = 0.45;
  for (const curve of curves) line(ctx, curve.means.map(([x, m]) => [px(x), py(m)]));

  ctx.fillStyle = colors.accent;
  ctx.globalAlpha = 0.15;
  band(ctx, rows.map((r) => [px(r[0]), py(r[1]), py(r[5])]));
  ctx.globalAlpha = 0.3;
  band(ctx, rows.map((r) => [px(r[0]), py(r[2]), py(r[4])]));
  ctx.globalAlpha = 1;
  ctx.strokeStyle = colors.accent;
  ctx.lineWidth = 2;
  line(ctx, rows.map((r) => [px(r[0]), py(r[3])]));
  return { bandPoints: rows.length, seedLines: curves.filter((c) => c.means.length > 0).length };
}

function line(ctx, points) {
  if (points.length === 0) return;
  ctx.beginPath();
  ctx.moveTo(points[0][0], points[0][1]);
  for (const [x, y] of points.slice(1)) ctx.lineTo(x, y);
  ctx.stroke();
}

// points: [x, y of the low edge, y of the high edge].
function band(ctx, points) {
  if (points.length === 0) return;
  ctx.beginPath();
  points.forEach(([x, lo], i) => (i === 0 ? ctx.moveTo(x, lo) : ctx.lineTo(x, lo)));
  for (const [x, , hi] of [...points].reverse()) ctx.lineTo(x, hi);
  ctx.closePath();
  ctx.fill();
}
