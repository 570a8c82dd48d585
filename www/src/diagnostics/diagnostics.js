// The text around the tutorial's diagnostics: the readouts of the latest
// update, what grad_cosine, clipping and the entropy schedule mean for this
// run's config, the A2C vs A3C comparison, and the chosen preset's note.

import { LayerNorms } from './layers.js';
import { setText } from '../ui/text.js';
import { formatNumber, fixed } from '../ui/format.js';
import { CLIP_LINE_REACH } from '../charts/chart-specs.js';

const fixed2 = (v) => fixed(v, 2);

export class DiagnosticsView {
  constructor(ui) {
    this.ui = ui;
    // A figure of one view has only some of these readouts; setText skips the others.
    this.layers = ui.layers ? new LayerNorms(ui.layers) : null;
  }

  // m: the latest metrics; config: the run's (null before the first run).
  show(m, config) {
    const ui = this.ui;
    const shares = config && config.architecture !== 'separate';
    setText(ui.diagEv, fixed2(m.explained_variance));
    setText(ui.diagCosine, m.grad_cosine == null && !shares ? 'none (nothing shared)' : fixed2(m.grad_cosine));
    setText(ui.diagCoef, m.entropy_coef == null ? '—' : formatNumber(m.entropy_coef));
    this.layers?.show(m.layer_grad_norms, m.value_layer_grad_norms);
    setText(ui.layersTitle, Object.keys(m.value_layer_grad_norms ?? {}).length > 0
      ? 'Gradient norm of each layer (last update, log scale): the policy step and, below it, the last value step'
      : 'Gradient norm of each layer (last update, log scale)');
    if (!config) return;
    const title = stepTitle(config);
    if (ui.step && ui.step.title !== title) ui.step.title = title;
    setText(ui.clipHint, clipHint(config, m));
    if (ui.noteWatch && !ui.noteWatch.hidden) setText(ui.noteWatchHint, shares
      ? `grad_cosine, on the right axis, is measured every ${config.diagnostics_every} updates on the shared trunk: near 1 the policy part's and the value part's gradients pull it the same way, near −1 against each other. Compare it with the rewards before and at a collapse.`
      : 'This run\'s actor and critic are separate networks: no parameter receives both gradients, so there is no grad_cosine to plot. The rewards stay, to compare with the failure preset\'s.');
    setText(ui.cosineHint, shares
      ? `grad_cosine compares the policy part's gradient with the value part's on the parameters they share (measured every ${config.diagnostics_every} updates): near 1 they pull the same way, near −1 against each other.`
      : 'Separate networks share no parameters, so their gradients cannot interfere and there is no grad_cosine to measure.');
    setText(ui.schedule, config.entropy_coef_final == null
      ? `No schedule: entropy_coef stays at ${config.entropy_coef}. Set entropy_coef_final and entropy_decay_steps to decay it.`
      : `Schedule: entropy_coef goes linearly from ${config.entropy_coef} to ${config.entropy_coef_final} over ${formatNumber(config.entropy_decay_steps)} env steps, then stays there.`);
  }

  // a2c, a3c: the two compared runs' latest metrics (null: no comparison);
  // workers: the A3C run's.
  showComparison(a2c, a3c, workers) {
    const mean = (x) => fixed(x.mean_reward, 1);
    setText(this.ui.compareNow, a2c && a3c
      ? `100-episode mean: A2C ${mean(a2c)} after ${formatNumber(a2c.global_step)} env steps, A3C ${mean(a3c)} after ${formatNumber(a3c.global_step)}.`
      : '');
    setText(this.ui.compareHint, workers
      ? `A3C here has ${workers} workers: each gradient is computed on parameters up to ${workers - 1} updates old; A2C's are always fresh. Both runs share the seed and every other setting.`
      : 'A3C\'s workers each compute a gradient on parameters copied when they started, so each gradient is up to workers − 1 updates stale; A2C\'s are always fresh.');
  }

  // note: worker/catalog.js's shape, or undefined; remedy: the preset the button
  // applies, or null; failure: the config of the preset that shows the
  // note's failure, or undefined. A failure on parameters the actor and critic
  // share is theirs interfering there, which grad_cosine measures: the note
  // then plots it beside the rewards.
  showNote(note, remedy, failure) {
    const ui = this.ui;
    if (!ui.note) return;
    ui.note.hidden = !note;
    ui.noteWatch.hidden = !failure || failure.architecture === 'separate';
    if (!note) return;
    ui.noteTitle.textContent = note.title;
    ui.noteSummary.textContent = note.summary ?? '';
    ui.noteSummary.hidden = note.summary === null;
    ui.noteLesson.hidden = note.symptom === null;
    ui.noteSymptom.textContent = note.symptom;
    ui.noteCause.textContent = note.cause;
    ui.noteRemedy.textContent = note.remedy;
    ui.applyRemedy.hidden = remedy === null;
    if (remedy) ui.applyRemedy.textContent = `Apply the remedy (${remedy})`;
  }
}

// What the gradient-norm chart's max_grad_norm line means for this run.
function clipHint(config, m) {
  const clipped = m.grad_clip_fraction == null ? '' : ` grad_clip_fraction (right axis): ${fixed(m.grad_clip_fraction * 100, 0)}% of the last 100 optimiser steps were clipped.`;
  return `max_grad_norm ${config.max_grad_norm}: a step whose gradient norm is above it is scaled down to it. The dashed line marks it, unless it lies more than ${CLIP_LINE_REACH}× above every norm plotted and so clips none of them.${clipped}`;
}

// What Step does with this config: one rollout (in the mc modes, one whole
// episode per env), then k critic steps and one actor step when
// critic_updates = k > 1, else one gradient step on L (on L_π − c2·H alone
// for REINFORCE, which trains no critic).
function stepTitle({ n_steps: steps, n_envs: envs, critic_updates: k, advantage }) {
  const rollout = advantage === 'gae' ? `Run one update: ${steps} steps in each of the ${envs} envs, then` : `Run one update: one whole episode in each of the ${envs} envs, then`;
  if (advantage === 'mc') return `${rollout} one gradient step on L_π − c2·H (the critic is not trained)`;
  return k > 1 ? `${rollout} ${k + 1} gradient steps (${k} on the critic's c1·L_V, then one on the actor's L_π − c2·H)` : `${rollout} one gradient step on L`;
}
