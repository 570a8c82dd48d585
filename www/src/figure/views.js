// What <a2c-figure show="…"> can show: one view of a run each, as markup
// built from the playground's own parts (markup.js), so a view has the same
// readouts, text alternatives and "What am I seeing?" as its panel there.
// Every view starts with the error box, where a failed worker says so.

import { explainHtml } from './explain.js';
import { PLAIN_CHARTS } from '../charts/chart-specs.js';
import {
  TRAIN_BUTTONS, SPEED, STATUS, ERROR, NOTE, STATS, CARTPOLE, MAPS, SCATTER,
  EV_READOUT, COSINE_READOUT, EV_COSINE, ENTROPY_COEF, PG_VARIANCE, LAYERS, plainChart,
  CHART_REWARD, CHART_LOSSES, CHART_ENTROPY, CHART_GRAD_NORM, CHART_SPS, SEEDS, COMPARE_MENU, UPDATE,
} from './markup.js';

// A chart's panel, for the views that are a chart or two.
const panel = (name, inner) => `<section class="view" role="group" aria-label="${name}">${inner}</section>`;

const BODIES = {
  cartpole: CARTPOLE,
  reward: panel('Episode reward', CHART_REWARD),
  losses: panel('Losses', CHART_LOSSES),
  entropy: panel('Policy entropy', CHART_ENTROPY),
  'entropy-coef': panel('Entropy coefficient', `${ENTROPY_COEF}${explainHtml('entropy_coef')}`),
  value: panel('Explained variance and gradient cosine', `<ul class="stats diag">${EV_READOUT}${COSINE_READOUT}</ul>${EV_COSINE}${explainHtml('diagnostics')}`),
  'grad-norms': panel('Gradient norms', `${CHART_GRAD_NORM}${LAYERS}`),
  'pg-variance': panel('Policy gradient variance', `${PG_VARIANCE}${explainHtml('diagnostics')}`),
  // A chart only metric rows name is a view of its own: approx_kl's is "approx-kl".
  ...Object.fromEntries(PLAIN_CHARTS.map((spec) => [spec.id.replaceAll('_', '-'), panel(spec.id, `${plainChart(spec)}${explainHtml('diagnostics')}`)])),
  speed: panel('Training speed', `${STATS}${CHART_SPS}`),
  scatter: SCATTER,
  inside: UPDATE.replace('<details class="panel inside"', '<details open class="panel inside"'),
  maps: MAPS,
  seeds: panel('Reward over seeds', `${SEEDS}${COMPARE_MENU}`),
  note: NOTE,
  settings: `<section class="view" role="group" aria-label="Settings">
    <div class="bar"><i data-mount="seed" hidden></i><i data-mount="preset" hidden></i><i data-mount="seedErr" hidden></i></div>
    <i data-mount="settings" hidden></i></section>`,
  controls: `<div class="bar" role="toolbar" aria-label="Training controls" data-panel="controls">${TRAIN_BUTTONS}${SPEED}</div>${STATUS}`,
};

export const VIEW_NAMES = Object.keys(BODIES);

// The markup of view `name`, or null when there is no such view.
export function viewMarkup(name) {
  return Object.hasOwn(BODIES, name) ? ERROR + BODIES[name] : null;
}

// The `show` attribute's message when it names no view.
export function unknownView(name) {
  return `show must be one of ${VIEW_NAMES.join(', ')}, got "${name}"`;
}
