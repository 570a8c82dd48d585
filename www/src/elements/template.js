// The playground: every part of figure/markup.js, laid out as one page. The
// form's parts (seed, preset, settings) are the run's own nodes, put in the
// places marked data-mount (run/run.js).

import {
  TRAIN_BUTTONS, SPEED, STATUS, ERROR, NOTE, STATS, CARTPOLE, MAPS, SCATTER, DIAGNOSTICS,
  CHART_REWARD, SEEDS, CHART_LOSSES, CHART_ENTROPY, CHART_GRAD_NORM, CHART_SPS, COMPARE, UPDATE, SHARE, DIFFERENCES,
} from '../figure/markup.js';

export const TEMPLATE = `
<div class="bar" role="toolbar" aria-label="Training controls" data-panel="controls">
  ${TRAIN_BUTTONS}${SPEED}
  <i data-mount="seed" hidden></i><i data-mount="preset" hidden></i><i data-mount="seedErr" hidden></i>
</div>
${STATUS}${ERROR}${NOTE}${STATS}
<div class="grid">
  <div class="left">${CARTPOLE}${MAPS}${SCATTER}${DIAGNOSTICS}</div>
  <section class="charts" role="group" aria-label="Training curves">
    ${CHART_REWARD}${SEEDS}${CHART_LOSSES}${CHART_ENTROPY}${CHART_GRAD_NORM}${CHART_SPS}${COMPARE}
  </section>
</div>
${UPDATE}${SHARE}
<i data-mount="settings" hidden></i>
${DIFFERENCES}`;
