// What each training chart plots, against env steps: its series (columns
// of lib/protocol.js), reference lines and y range. No chart library here,
// so the element knows its charts even where the library fails to load.

// A policy over two actions has at most ln 2 nats of entropy.
const MAX_ENTROPY = Math.LN2;
// CartPole-v1 counts as solved at a 100-episode mean of 475.
const SOLVED = 475;

export const CHARTS = [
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
  {
    id: 'grad_norm', source: 'metrics', yLabel: 'grad_norm',
    series: [{ col: 'grad_norm', label: 'grad_norm', color: 'accent' }],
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
    id: 'pg_variance', source: 'metrics', yLabel: 'pg_variance', log: true,
    series: [{ col: 'pg_variance', label: 'pg_variance', color: 'accent', spanGaps: true }],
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

export const CHART_IDS = CHARTS.map((c) => c.id);
