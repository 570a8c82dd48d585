// The training curves, all against env steps, drawn with uPlot: each chart
// is built once and updated in place with setData; the legend shows the
// values under the cursor, or the latest ones when the cursor is elsewhere.

import uPlot from 'uplot';
import { METRIC_COLUMNS, EPISODE_COLUMNS } from '../worker/protocol.js';
import { formatNumber } from '../ui/format.js';
import { CHARTS } from './chart-specs.js';
import { ChartText, lastRows } from './chart-text.js';

const MEAN = 1 + EPISODE_COLUMNS.indexOf('mean100');

// A plot's height, unless its slot's style sets --chart-height (a compact figure's does).
const HEIGHT = 150;

export class ChartSet {
  // slots: {id: element} where each chart goes; a figure of one view has
  // the slots of its charts only.
  constructor(slots, colors) {
    this.slots = slots;
    this.specs = CHARTS.filter((spec) => slots[spec.id]);
    this.colors = colors;
    this.data = {};
    this.plots = new Map();
    // The labels of the reference lines each chart last drew.
    this.drawnRefs = new Map();
    this.texts = new Map(this.specs.map((spec) => [spec.id, new ChartText(slots[spec.id], titleOf(slots[spec.id]))]));
    this.build();
    this.resizer = new ResizeObserver(() => this.resize());
    for (const slot of Object.values(slots)) this.resizer.observe(slot);
  }

  build() {
    // The data is read at each draw: the reference lines and marks follow the run.
    const data = () => this.data;
    for (const spec of this.specs) {
      const slot = this.slots[spec.id];
      const drawn = (refs) => this.drawnRefs.set(spec.id, refs.map((r) => r.label));
      const plot = new uPlot(options(spec, this.colors, widthOf(slot), heightOf(slot), data, drawn), this.chartData(spec), slot);
      this.plots.set(spec.id, plot);
    }
  }

  // Colours changed (light ↔ dark): rebuild the charts, keeping the data.
  setColors(colors) {
    this.colors = colors;
    for (const plot of this.plots.values()) plot.destroy();
    this.plots.clear();
    this.build();
  }

  // Redraws chart `id` from data {metrics: [x, ...METRIC_COLUMNS], episodes:
  // [x, ...EPISODE_COLUMNS], compare: {a2c, a3c} episode columns of the two
  // compared runs, config: the run's, or null}. One chart at a time, so a
  // frame never pays for all.
  update(id, data) {
    this.data = data;
    const spec = CHARTS.find((c) => c.id === id);
    const columns = this.chartData(spec);
    // Drawn now rather than in uPlot's microtask: its canvas text then comes
    // before this frame's readouts change, so it forces no layout.
    this.plots.get(id).batch((plot) => plot.setData(columns));
    this.texts.get(id).show(['env steps', ...spec.series.map((s) => s.label)], lastRows(columns), columns[0].length);
  }

  // How many points a chart's first series shows (the tests count episodes plotted).
  pointCount(id) {
    return this.plots.get(id).data[0].length;
  }

  // The labels of the reference lines and marks chart `id` last drew (the tests read them).
  refLabels(id) {
    return this.drawnRefs.get(id) ?? [];
  }

  chartData(spec) {
    if (spec.source === 'compare') return compareData(this.data.compare);
    if (spec.source === 'coupling') return couplingData(spec, this.data);
    const cols = this.data[spec.source];
    const names = spec.source === 'metrics' ? METRIC_COLUMNS : EPISODE_COLUMNS;
    if (!cols) return [[], ...spec.series.map(() => [])];
    // The batch's own Float64Arrays where they have no gaps: no copy per redraw.
    return [cols[0], ...spec.series.map((s) => withGaps(cols[1 + names.indexOf(s.col)]))];
  }

  resize() {
    for (const spec of this.specs) {
      const width = widthOf(this.slots[spec.id]);
      const plot = this.plots.get(spec.id);
      if (width > 0 && plot.width !== width) plot.setSize({ width, height: heightOf(this.slots[spec.id]) });
    }
  }

  destroy() {
    this.resizer.disconnect();
    for (const plot of this.plots.values()) plot.destroy();
  }
}

// Two runs' episodes end at different env steps; uPlot.join puts both
// means on one x axis, with nulls where a run has no point.
function compareData(runs) {
  const pick = (cols) => (cols ? [Array.from(cols[0]), withGaps(cols[MEAN])] : [[], []]);
  const a2c = pick(runs?.a2c);
  const a3c = pick(runs?.a3c);
  if (a2c[0].length > 0 && a3c[0].length > 0) return uPlot.join([a2c, a3c]);
  const none = (x) => x.map(() => null);
  return a2c[0].length > 0 ? [...a2c, none(a2c[0])] : [a3c[0], none(a3c[0]), a3c[1]];
}

// Episodes and updates end at different env steps: uPlot.join puts the
// episode columns and then the metric columns of `spec` (which lists them in
// that order) on one x axis, with nulls where one has no point.
function couplingData(spec, { metrics, episodes }) {
  const pick = (cols, names) => {
    const ys = spec.series.filter((s) => names.includes(s.col)).map((s) => names.indexOf(s.col));
    return cols ? [Array.from(cols[0]), ...ys.map((i) => Array.from(withGaps(cols[1 + i])))] : [[], ...ys.map(() => [])];
  };
  return uPlot.join([pick(episodes, EPISODE_COLUMNS), pick(metrics, METRIC_COLUMNS)]);
}

// The chart's heading names it in its text alternative.
function titleOf(slot) {
  return slot.closest('.chart')?.querySelector('h3')?.textContent ?? '';
}

function widthOf(slot) {
  return Math.max(200, Math.floor(slot.clientWidth));
}

function heightOf(slot) {
  return Number.parseFloat(getComputedStyle(slot).getPropertyValue('--chart-height')) || HEIGHT;
}

// uPlot draws null as a gap; NaN would poison its scale ranges. A column
// with nothing missing goes to uPlot as it is.
function withGaps(col) {
  if (col.every(Number.isFinite)) return col;
  return Array.from(col, (v) => (Number.isFinite(v) ? v : null));
}

// data(): the chart data at draw time (update's); drawn(refs): told the
// reference lines and marks of each draw.
function options(spec, colors, width, height, data, drawn) {
  const config = () => data().config ?? null;
  const axis = (label, extra = {}) => ({
    label,
    stroke: colors.muted,
    grid: { stroke: colors.grid, width: 1 },
    ticks: { stroke: colors.grid, width: 1 },
    labelSize: 18,
    size: 58,
    // A log axis with nothing to show yet has null splits.
    values: (u, splits) => splits.map((v) => (v == null ? '' : formatNumber(v))),
    ...extra,
  });
  const axes = [axis('env steps', { size: 36 }), axis(spec.yLabel)];
  const scales = { x: { time: false }, y: spec.range ? { range: (u, min, max) => spec.range(u, min, max, config()) } : {} };
  // uPlot's log scale (distr 3).
  if (spec.log) scales.y.distr = 3;
  if (spec.y2Label) {
    axes.push(axis(spec.y2Label, { scale: 'v', side: 1, grid: { show: false } }));
    scales.v = spec.y2Range ? { range: () => spec.y2Range } : {};
  }
  return {
    width,
    height,
    scales,
    axes,
    cursor: { drag: { x: false, y: false }, points: { size: 6 } },
    legend: { live: true },
    series: [
      { label: 'env steps', value: legendValue },
      ...spec.series.map((s) => ({
        label: s.label,
        scale: s.scale ?? 'y',
        stroke: colors[s.color],
        width: s.dots ? 0 : 1.5,
        spanGaps: Boolean(s.spanGaps),
        value: legendValue,
        ...(s.dots ? { paths: () => null, points: { show: true, size: 3, stroke: colors[s.color], fill: colors[s.color] } } : { points: { show: false } }),
      })),
    ],
    hooks: {
      draw: [(u) => {
        const refs = refsOf(spec, u, config()).filter((ref) => drawRef(u, ref, colors));
        const marks = (spec.marks?.(data()) ?? []).filter((mark) => drawMark(u, mark, colors));
        drawn([...refs, ...marks]);
      }],
    },
  };
}

// A series' value in the legend: at the cursor's point, or with no cursor
// on the chart, the series' latest value.
function legendValue(u, v, series, idx) {
  let shown = v;
  if (idx == null) {
    const col = u.data[series];
    for (let i = col.length - 1; i >= 0 && shown == null; i--) shown = col[i];
  }
  return shown == null ? '—' : formatNumber(shown);
}

// A chart's reference lines: fixed, or from the config and the largest
// value its first series plots.
function refsOf(spec, u, config) {
  if (typeof spec.refs !== 'function') return spec.refs ?? [];
  let max = 0;
  for (const v of u.data[1]) if (v > max) max = v;
  return spec.refs(config, max);
}

// A vertical line at env steps mark.at, labelled at its top; false when it
// lies outside the plot and is not drawn.
function drawMark(u, mark, colors) {
  const { bbox } = u;
  const dpr = globalThis.devicePixelRatio || 1;
  const x = Math.round(u.valToPos(mark.at, 'x', true));
  if (x < bbox.left || x > bbox.left + bbox.width) return false;
  drawLine(u, colors, { dash: [2, 3], from: [x, bbox.top], to: [x, bbox.top + bbox.height], label: mark.label, at: [x - 3 * dpr, bbox.top + 2 * dpr], baseline: 'top' });
  return true;
}

// A horizontal reference line (the solved threshold, the entropy maximum,
// max_grad_norm); false when it lies outside the plot and is not drawn.
function drawRef(u, ref, colors) {
  const { bbox } = u;
  const dpr = globalThis.devicePixelRatio || 1;
  const y = Math.round(u.valToPos(ref.value, 'y', true));
  if (y < bbox.top || y > bbox.top + bbox.height) return false;
  const right = bbox.left + bbox.width;
  drawLine(u, colors, { dash: [5, 4], from: [bbox.left, y], to: [right, y], label: ref.label, at: [right - 4 * dpr, y - 2 * dpr], baseline: 'bottom' });
  return true;
}

// A dashed line in the reference colour from `from` to `to` (canvas pixels),
// its label right-aligned at `at`; dash in CSS pixels.
function drawLine(u, colors, { dash, from, to, label, at, baseline }) {
  const { ctx } = u;
  const dpr = globalThis.devicePixelRatio || 1;
  ctx.save();
  ctx.strokeStyle = colors.ref;
  ctx.fillStyle = colors.ref;
  ctx.lineWidth = dpr;
  ctx.setLineDash(dash.map((d) => d * dpr));
  ctx.beginPath();
  ctx.moveTo(...from);
  ctx.lineTo(...to);
  ctx.stroke();
  ctx.font = `${11 * dpr}px system-ui, sans-serif`;
  ctx.textAlign = 'right';
  ctx.textBaseline = baseline;
  ctx.fillText(label, ...at);
  ctx.restore();
}
