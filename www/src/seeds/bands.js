// Several seeds of one or more settings on one chart: for each setting, in
// a colour of its own, the min–max band, the interquartile band and the
// median over seeds against env steps of the solve test's window mean (or of
// pg_variance, on a log axis), each seed as a thin line under them; the
// solve threshold dashed and, when settings are compared, a legend naming each. Drawn by hand, since uPlot
// has no bands over a varying number of series.

import { fitCanvas } from '../ui/canvas.js';
import { niceTicks } from '../ui/ticks.js';
import { formatNumber } from '../ui/format.js';

const PAD = { left: 40, right: 22, top: 8, bottom: 30 };
// CartPole-v1's most reward in an episode.
const TOP = 500;
// The settings' colours in order (the element's colour names): blue, orange
// and purple stay apart for every kind of colour blindness, light or dark.
export const SET_COLORS = ['accent', 'second', 'third'];

// The reward's axis, 0 to 500, with the solve threshold `reward` dashed.
export function rewardAxis(reward) {
  return { ticks: niceTicks(0, TOP, 5), at: (v) => v / TOP, label: String, ref: { value: reward, text: `solved (${reward})` } };
}

// A log axis over the positive values of `rows` (bands() rows), for
// readings that span orders of magnitude (pg_variance); ticks at powers of 10.
export function logAxis(sets) {
  const values = sets.flatMap(({ rows }) => rows.flatMap((r) => r.slice(1))).filter((v) => v > 0);
  const lo = Math.floor(Math.log10(Math.min(...values, 1)));
  const hi = Math.max(lo + 1, Math.ceil(Math.log10(Math.max(...values, 10))));
  const ticks = Array.from({ length: hi - lo + 1 }, (_, i) => 10 ** (lo + i));
  return { ticks, at: (v) => (Math.log10(Math.max(v, 10 ** lo)) - lo) / (hi - lo), label: formatNumber, ref: null };
}

// canvas: the chart's; sets: one per setting, {label, rows: bands() rows
// [x, min, q1, median, q3, max], curves: its seeds' StepCurves}; budget: env
// steps per seed; axis: rewardAxis() or logAxis(). Returns what it drew:
// {bandPoints, seedLines, bandSets}, the points and lines summed over sets.
export function drawBands(canvas, { sets, budget, axis }, colors) {
  const ctx = canvas.getContext('2d');
  const { width, height } = fitCanvas(canvas, ctx);
  const plot = { x: PAD.left, y: PAD.top, w: width - PAD.left - PAD.right, h: height - PAD.top - PAD.bottom };
  const px = (v) => plot.x + (v / budget) * plot.w;
  const py = (v) => plot.y + plot.h - axis.at(v) * plot.h;

  ctx.font = '11px system-ui, sans-serif';
  ctx.lineWidth = 1;
  ctx.strokeStyle = colors.grid;
  ctx.fillStyle = colors.muted;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const y of axis.ticks) {
    line(ctx, [[plot.x, py(y)], [plot.x + plot.w, py(y)]]);
    ctx.fillText(axis.label(y), plot.x - 4, py(y));
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const x of niceTicks(0, budget, Math.max(2, Math.floor(plot.w / 80)))) ctx.fillText(formatNumber(x), px(x), plot.y + plot.h + 4);
  ctx.fillText('env steps', plot.x + plot.w / 2, plot.y + plot.h + 16);

  if (axis.ref) {
    ctx.strokeStyle = colors.ref;
    ctx.setLineDash([4, 3]);
    line(ctx, [[plot.x, py(axis.ref.value)], [plot.x + plot.w, py(axis.ref.value)]]);
    ctx.setLineDash([]);
    ctx.fillStyle = colors.ref;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'bottom';
    ctx.fillText(axis.ref.text, plot.x + plot.w, py(axis.ref.value) - 2);
  }

  // One setting alone keeps its seeds grey, so the median stands out; compared, each seed takes its setting's colour.
  const single = sets.length === 1;
  sets.forEach(({ curves }, i) => {
    ctx.strokeStyle = single ? colors.muted : colors[SET_COLORS[i]];
    ctx.globalAlpha = single ? 0.45 : 0.3;
    ctx.lineWidth = 1;
    for (const curve of curves) line(ctx, curve.means.map(([x, m]) => [px(x), py(m)]));
  });
  sets.forEach(({ rows }, i) => {
    ctx.fillStyle = colors[SET_COLORS[i]];
    ctx.globalAlpha = single ? 0.15 : 0.1;
    band(ctx, rows.map((r) => [px(r[0]), py(r[1]), py(r[5])]));
    ctx.globalAlpha = single ? 0.3 : 0.22;
    band(ctx, rows.map((r) => [px(r[0]), py(r[2]), py(r[4])]));
  });
  ctx.globalAlpha = 1;
  ctx.lineWidth = 2;
  sets.forEach(({ rows }, i) => {
    ctx.strokeStyle = colors[SET_COLORS[i]];
    line(ctx, rows.map((r) => [px(r[0]), py(r[3])]));
  });
  if (!single) legend(ctx, sets.map(({ label }, i) => [label, colors[SET_COLORS[i]]]), plot, colors);
  return {
    bandPoints: sets.reduce((n, s) => n + s.rows.length, 0),
    seedLines: sets.reduce((n, s) => n + s.curves.filter((c) => c.means.length > 0).length, 0),
    bandSets: sets.filter((s) => s.rows.length > 0).length,
  };
}

// The settings' names at the plot's top left, each after a stroke of its colour, on the background.
function legend(ctx, entries, plot, colors) {
  ctx.font = '12px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  const rowHeight = 16;
  const width = Math.min(plot.w - 8, 28 + Math.max(...entries.map(([label]) => ctx.measureText(label).width)));
  ctx.fillStyle = colors.bg;
  ctx.globalAlpha = 0.85;
  ctx.fillRect(plot.x + 4, plot.y + 2, width, rowHeight * entries.length + 4);
  ctx.globalAlpha = 1;
  entries.forEach(([label, color], i) => {
    const y = plot.y + 4 + rowHeight * i + rowHeight / 2;
    ctx.strokeStyle = color;
    ctx.lineWidth = 3;
    line(ctx, [[plot.x + 8, y], [plot.x + 24, y]]);
    ctx.fillStyle = colors.fg;
    ctx.fillText(label, plot.x + 28, y);
  });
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
