// What each training chart plots, against env steps: its series (columns
// of worker/protocol.js), reference lines (fixed, or from the run's config),
// marked env steps (from the chart's data) and y ranges. No chart library here, so the element knows its charts even
// where the library fails to load. The charts below are tuned by hand; a
// chart that a metric's declaration row names (worker/metric-fields.js) and
// none of them is, is drawn plainly (PLAIN_CHARTS).

import { METRIC_FIELDS } from '../worker/metric-fields.js';

// A policy over two actions has at most ln 2 nats of entropy.
const MAX_ENTROPY = Math.LN2;
// CartPole-v1 counts as solved at a 100-episode mean of 475.
const SOLVED = 475;
// The max_grad_norm line is drawn, and the y range stretched to it, while it
// is at most this many times the largest gradient norm plotted; further up
// it clips nothing here, as with the coupling preset's 1e6 ("no clipping"),
// and the chart's text says so instead.
export const CLIP_LINE_REACH = 10;

// A log axis's range: whole decades around the data, within [LOG_FLOOR,
// 1/LOG_FLOOR]. From a minimum below about 1e-22 the chart library's log
// splits never reach the next decade (measured: 1e-22 draws in 50 ms, 1e-23
// loops for 9 s and holds a gigabyte), and pg_variance of a nearly certain
// policy goes far below that. Smaller values are drawn on the axis's bottom
// edge; the legend shows them as they are.
export const LOG_FLOOR = 1e-15;
export function logRange(u, min, max) {
  const decade = (v, round) => 10 ** round(Math.log10(Math.min(Math.max(v, LOG_FLOOR), 1 / LOG_FLOOR)));
  const hi = max > 0 ? decade(max, Math.ceil) : 1;
  const lo = min > 0 ? decade(min, Math.floor) : LOG_FLOOR;
  return [Math.min(lo, hi / 10), hi];
}

// The max_grad_norm line, for a config (null before the first run) and the
// largest gradient norm plotted; none when it is out of reach.
export function clipRefs(config, maxPlotted) {
  const limit = config?.max_grad_norm;
  if (!(limit > 0) || limit > CLIP_LINE_REACH * Math.max(maxPlotted, 0)) return [];
  return [{ value: limit, label: `max_grad_norm ${limit}` }];
}

const TUNED_CHARTS = [
  {
    id: 'reward', source: 'episodes', yLabel: 'reward',
    series: [
      { col: 'reward', label: 'episode', dots: true, color: 'muted' },
      { col: 'mean100', label: '100-episode mean', color: 'accent' },
    ],
    refs: [{ value: SOLVED, label: 'solved (475)' }],
    range: (u, min, max) => [0, Math.max(510, max)],
  },
  {
    id: 'losses', source: 'metrics', yLabel: 'policy_loss', y2Label: 'value_loss',
    series: [
      { col: 'policy_loss', label: 'policy_loss', color: 'accent' },
      { col: 'value_loss', label: 'value_loss', color: 'second', scale: 'v' },
    ],
  },
  {
    id: 'entropy', source: 'metrics', yLabel: 'entropy (nats)',
    series: [{ col: 'entropy', label: 'entropy', color: 'accent' }],
    refs: [{ value: MAX_ENTROPY, label: 'max ln 2' }],
    range: (u, min, max) => [0, Math.max(0.75, max)],
  },
  // Beside each update's norm, the share of the last 100 optimiser steps
  // that clipping scaled down, on its own 0–1 axis.
  {
    id: 'grad_norm', source: 'metrics', yLabel: 'grad_norm', y2Label: 'clipped fraction',
    series: [
      { col: 'grad_norm', label: 'grad_norm', color: 'accent' },
      { col: 'grad_clip_fraction', label: 'grad_clip_fraction', color: 'second', scale: 'v' },
    ],
    refs: (config, max) => clipRefs(config, max),
    range: (u, min, max, config) => [0, Math.max(max, ...clipRefs(config, max).map((r) => r.value)) * 1.05 || 1],
    y2Range: [0, 1],
  },
  {
    id: 'sps', source: 'metrics', yLabel: 'steps / s',
    series: [{ col: 'sps', label: 'steps/s', color: 'accent' }],
    range: (u, min, max) => [0, max > 0 ? max * 1.1 : 1],
  },
  // Both are measured only on some updates (grad_cosine every
  // diagnostics_every), hence the lines across the gaps. Below −1 the
  // explained variance only says "much worse than the mean", so the axis stops there.
  {
    id: 'ev_cosine', source: 'metrics', yLabel: 'EV, cosine',
    series: [
      { col: 'explained_variance', label: 'batch explained variance', color: 'accent', spanGaps: true },
      { col: 'grad_cosine', label: 'grad_cosine', color: 'second', spanGaps: true },
    ],
    refs: [{ value: 0, label: '0' }],
    // Once solved the returns barely vary, and the explained variance means
    // something else (see its "What am I seeing?"): the step is marked.
    marks: ({ solvedAt }) => (solvedAt == null ? [] : [{ at: solvedAt, label: 'solved' }]),
    range: () => [-1, 1],
  },
  {
    id: 'entropy_coef', source: 'metrics', yLabel: 'entropy_coef',
    series: [{ col: 'entropy_coef', label: 'entropy_coef', color: 'accent' }],
    range: (u, min, max) => [0, max > 0 ? max * 1.1 : 0.01],
  },
  // Measured every diagnostics_every updates; it falls by orders of
  // magnitude as a critic takes over from the raw returns, hence the log axis.
  {
    id: 'pg_variance', source: 'metrics', yLabel: 'pg_variance', log: true, range: logRange,
    series: [{ col: 'pg_variance', label: 'pg_variance', color: 'accent', spanGaps: true }],
  },
  // The coupling lesson's own diagnostic beside the reward it explains: the
  // episodes' rewards and grad_cosine (every diagnostics_every updates) on
  // one env-step axis, so the collapse and the cosine line up.
  {
    id: 'coupling', source: 'coupling', yLabel: 'reward', y2Label: 'grad_cosine',
    series: [
      { col: 'reward', label: 'episode', dots: true, color: 'muted' },
      { col: 'mean100', label: '100-episode mean', color: 'accent', spanGaps: true },
      { col: 'grad_cosine', label: 'grad_cosine', color: 'second', scale: 'v', spanGaps: true },
    ],
    range: (u, min, max) => [0, Math.max(510, max)],
    y2Range: [-1, 1],
  },
  // The A2C run and the A3C run trained beside it, at equal env steps.
  {
    id: 'compare', source: 'compare', yLabel: 'mean reward',
    series: [
      { label: 'A2C', color: 'accent', spanGaps: true },
      { label: 'A3C', color: 'second', spanGaps: true },
    ],
    refs: [{ value: SOLVED, label: 'solved (475)' }],
    range: (u, min, max) => [0, Math.max(510, max)],
  },
];

// A chart only metric rows name: their metrics on one plain axis, gaps
// bridged (a diagnostic is measured every diagnostics_every updates), the
// first row's unit on the axis and its doc under the chart.
function plainChart(id, fields) {
  const unit = fields[0].unit;
  return {
    id, source: 'metrics', yLabel: unit ? `${id} (${unit})` : id, doc: fields[0].doc,
    series: fields.map((f, i) => ({ col: f.name, label: f.name, color: i === 0 ? 'accent' : 'second', spanGaps: true })),
  };
}

const tuned = new Set(TUNED_CHARTS.map((c) => c.id));
const plainIds = [...new Set(METRIC_FIELDS.map((f) => f.chart).filter((id) => id !== null && !tuned.has(id)))];
export const PLAIN_CHARTS = plainIds.map((id) => plainChart(id, METRIC_FIELDS.filter((f) => f.chart === id)));

export const CHARTS = [...TUNED_CHARTS, ...PLAIN_CHARTS];
export const CHART_IDS = CHARTS.map((c) => c.id);
