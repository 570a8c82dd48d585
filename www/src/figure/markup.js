// The markup of every part of a figure, one fragment each: the playground
// (elements/template.js) lays them all out, a figure (views.js) shows one
// view's. The settings form's is settings/settings-markup.js: its nodes are
// the run's, put where a layout marks their places (data-mount). Ids are
// unique within a shadow root, so several figures on a page never clash.
// data-panel names what the charts and hide attributes can hide
// (elements/layout.js); the texts of the "What am I seeing?" disclosures are
// in explain.js.

import { explainHtml, differencesHtml } from './explain.js';
import { COMPARISONS } from '../compare/comparisons.js';
import { PLAIN_CHARTS } from '../charts/chart-specs.js';

// Train (or Pause), Step and Reset.
export const TRAIN_BUTTONS = `
<div class="group">
  <button type="button" class="primary" data-ref="train" disabled>Train</button>
  <button type="button" class="full-only" data-ref="step" disabled title="Run one update: n_steps steps in each env, then one gradient step">Step</button>
  <button type="button" data-ref="reset" disabled title="Start a fresh run with the settings shown">Reset</button>
</div>`;

// The speed menu and its max button.
export const SPEED = `
<div class="group full-only">
  <label for="speed">Speed</label>
  <select id="speed" data-ref="speed" title="Real time is 50 env steps per second (CartPole's tau = 0.02 s); max trains flat out">
    <option value="1">real time</option>
    <option value="5">×5</option>
    <option value="10">×10</option>
    <option value="100">×100</option>
    <option value="max">max</option>
  </select>
  <button type="button" data-ref="speedMax" title="Train flat out">max</button>
</div>`;

// What stops training, or waits for Reset.
export const STATUS = `
<p class="status" id="status" data-ref="status" role="status">Loading the trainer…</p>`;

// A failure of the worker, with Restart where it helps.
export const ERROR = `
<div class="error" data-ref="error" role="alert" hidden></div>`;

// The preset's note: the failure it shows, why, and the remedy.
export const NOTE = `
<div data-panel="notes"><section class="note" data-ref="note" aria-labelledby="note-title" hidden>
  <h2 id="note-title" data-ref="noteTitle"></h2>
  <p data-ref="noteSummary"></p>
  <dl data-ref="noteLesson">
    <dt>What you see</dt><dd data-ref="noteSymptom"></dd>
    <dt>Why it happens</dt><dd data-ref="noteCause"></dd>
    <dt>The remedy</dt><dd data-ref="noteRemedy"></dd>
  </dl>
  <div class="note-watch" data-ref="noteWatch" hidden>
    <div class="chart"><h3>The collapse beside grad_cosine</h3><div data-chart="coupling"></div></div>
    <p class="hint" data-ref="noteWatchHint"></p>
  </div>
  <button type="button" class="controls-only" data-ref="applyRemedy" hidden>Apply the remedy</button>
  <p class="hint notice" data-ref="remedyNote" role="status"></p>
</section></div>`;

// The run in five numbers.
export const STATS = `
<ul class="stats" aria-label="Run statistics" data-panel="stats">
  <li><span>env steps</span><b data-ref="statStep">0</b></li>
  <li><span>updates</span><b data-ref="statUpdates">0</b></li>
  <li><span>episodes</span><b data-ref="statEpisodes">0</b></li>
  <li><span>mean reward (last 100)</span><b data-ref="statMean">—</b></li>
  <li title="Env steps per second of wall-clock time while training, at the speed chosen. The metrics' fps counts only the time spent computing the updates."><span>steps/s (wall clock)</span><b data-ref="statSps">—</b></li>
</ul>`;

// Env 0's cart and pole, π's bars, Watch and Play.
export const CARTPOLE = `
<section role="group" aria-labelledby="cart-title" data-panel="cartpole">
  <h2 id="cart-title" data-ref="cartTitle">Env 0</h2>
  <canvas class="cartpole" data-ref="cartpole" tabindex="-1" role="img" aria-label="The cart and pole of environment 0, drawn from its state"></canvas>
  <div class="env-line">
    <span>episode <b data-ref="envEpisode">—</b></span>
    <span>return <b data-ref="envReturn">—</b></span>
    <span>V(s) <b data-ref="envValue">—</b></span>
    <span class="marker" data-ref="marker" aria-live="off"></span>
  </div>
  <div class="readouts">
    <span class="label">π(left)</span>
    <div class="bar-track" role="meter" aria-label="probability of pushing left" aria-valuemin="0" aria-valuemax="1" aria-valuenow="0" aria-valuetext="not known yet" data-ref="leftMeter"><div class="bar-fill" data-ref="leftBar"></div></div>
    <b data-ref="leftText">—</b>
    <span class="label">π(right)</span>
    <div class="bar-track" role="meter" aria-label="probability of pushing right" aria-valuemin="0" aria-valuemax="1" aria-valuenow="0" aria-valuetext="not known yet" data-ref="rightMeter"><div class="bar-fill" data-ref="rightBar"></div></div>
    <b data-ref="rightText">—</b>
  </div>
  <div class="policy controls-only" data-panel="policy" role="group" aria-label="Play with the policy">
    <button type="button" data-ref="watch" disabled title="Run the current policy in real time, without learning">Watch</button>
    <label class="sr-only" for="greedy">How the policy acts</label>
    <select id="greedy" data-ref="greedy" title="greedy: always the likelier action; sampled: drawn from π, as in training">
      <option value="greedy">greedy</option>
      <option value="sampled">sampled</option>
    </select>
    <button type="button" data-ref="playYourself" disabled title="Push the cart yourself: the arrow keys, or hold the push buttons">Play yourself</button>
    <select data-ref="playPace" aria-label="Pace of play">
      <option value="0.5">at half speed</option>
      <option value="1">in real time</option>
    </select>
    <button type="button" data-ref="stopPolicy" hidden>Back to training</button>
    <div class="pad" data-ref="pad" role="group" aria-label="Push by hand" hidden>
      <button type="button" data-ref="pushLeft"></button>
      <button type="button" data-ref="pushRight"></button>
    </div>
    <p class="hint" data-ref="policyHint">Watch the policy or play yourself; while either runs, click or tap beside the pole, press ← →, or hold the push buttons to push it.</p>
    <p class="score" data-ref="score" aria-live="polite"></p>
  </div>
  ${explainHtml('cartpole')}
</section>`;

// V(s) and π(right | s) over a slice of states.
export const MAPS = `
<details class="panel" data-panel="maps" data-ref="mapsPanel" open>
  <summary>What the critic and the actor have learned</summary>
  <div class="map-bar controls-only">
    <label for="map-plane">Slice</label>
    <select id="map-plane" data-ref="mapPlane">
      <option value="theta">θ × θ̇ (x, ẋ held)</option>
      <option value="x">x × ẋ (θ, θ̇ held)</option>
    </select>
    <label class="map-slider"><span data-ref="mapFixedALabel">x = 0.00</span><input type="range" data-ref="mapFixedA" min="-1" max="1" step="0.02" value="0"></label>
    <label class="map-slider"><span data-ref="mapFixedBLabel">ẋ = 0.00</span><input type="range" data-ref="mapFixedB" min="-1" max="1" step="0.02" value="0"></label>
  </div>
  <div class="maps">
    <figure class="map">
      <figcaption>V(s), the critic</figcaption>
      <div class="map-box"><canvas data-ref="mapValue" role="img" aria-label="Heatmap of the critic's V(s) over the chosen slice of states"></canvas><span class="map-marker" data-ref="mapValueMarker" hidden></span></div>
      <div class="map-legend"><b data-ref="mapValueLo">—</b><i data-ref="mapValueLegend"></i><b data-ref="mapValueHi">—</b></div>
    </figure>
    <figure class="map">
      <figcaption>π(right | s), the actor</figcaption>
      <div class="map-box"><canvas data-ref="mapPolicy" role="img" aria-label="Heatmap of the actor's probability of pushing right over the chosen slice of states"></canvas><span class="map-marker" data-ref="mapPolicyMarker" hidden></span></div>
      <div class="map-legend"><b>0 (left)</b><i data-ref="mapPolicyLegend"></i><b>1 (right)</b></div>
    </figure>
  </div>
  <p class="hint" data-ref="mapsNote">The ring marks env 0's state now (at the edge when it is outside the slice).</p>
  ${explainHtml('maps')}
</details>`;

// The critic's predicted value against the return obtained.
export const SCATTER = `
<section role="group" aria-labelledby="scatter-title" data-panel="scatter">
  <h2 id="scatter-title">Critic: predicted value vs return obtained</h2>
  <canvas class="scatter" data-ref="scatter" role="img" aria-label="Scatter of V(s_t) against the discounted return G_t over recently finished episodes"></canvas>
  <div class="legend">
    <span><i class="swatch filled"></i>pole fell (G_t exact)</span>
    <span><i class="swatch hollow"></i>time limit (G_t completed past the limit)</span>
    <span><i class="swatch ramp"></i>older → newer</span>
    <span>- - y = x</span>
  </div>
  <p class="hint">scatter explained variance <b data-ref="ev">—</b> (over all points shown)</p>
  ${explainHtml('scatter')}
</section>`;

// The diagnostics, in pieces: the playground's Diagnostics panel holds
// them all, a figure's view one or two.
export const EV_READOUT = '<li><span>batch explained variance</span><b data-ref="diagEv">—</b></li>';
export const COSINE_READOUT = '<li><span>grad_cosine</span><b data-ref="diagCosine">—</b></li>';
export const COEF_READOUT = '<li><span>entropy_coef</span><b data-ref="diagCoef">—</b></li>';
export const EV_COSINE = `
<div class="chart"><h3>Batch explained variance and gradient cosine</h3><div data-chart="ev_cosine"></div></div>
<p class="hint" data-ref="cosineHint">grad_cosine compares the policy part's gradient with the value part's on the parameters they share: near 1 they pull the same way, near −1 against each other.</p>`;
export const ENTROPY_COEF = `
<div class="chart"><h3>Entropy coefficient</h3><div data-chart="entropy_coef"></div></div>
<p class="hint" data-ref="schedule"></p>`;
export const PG_VARIANCE = `
<div class="chart"><h3>Policy gradient variance (log scale)</h3><div data-chart="pg_variance"></div></div>
<p class="hint">pg_variance: the batch split by env into 4 equal parts, the policy-loss gradient g_k of each, (1/3)·Σ‖g_k − ḡ‖², every diagnostics_every updates (none when n_envs is not a multiple of 4). The spread of the gradient estimate: REINFORCE's raw returns make it large, a critic's baseline shrinks it.</p>`;
// A chart that only metric rows name (charts/chart-specs.js), with its doc.
export const plainChart = (spec) => `
<div class="chart"><h3>${spec.yLabel}</h3><div data-chart="${spec.id}"></div></div>
<p class="hint">${spec.id}: ${spec.doc}</p>`;
export const PLAIN = PLAIN_CHARTS.map(plainChart).join('');
export const LAYERS = `
<h3 data-ref="layersTitle">Gradient norm of each layer (last update, log scale)</h3>
<div class="layers" data-ref="layers"></div>`;
export const DIAGNOSTICS = `
<section role="group" aria-labelledby="diag-title" data-panel="diagnostics">
  <h2 id="diag-title">Diagnostics</h2>
  <ul class="stats diag">${EV_READOUT}${COSINE_READOUT}${COEF_READOUT}</ul>
  ${EV_COSINE}${ENTROPY_COEF}${PG_VARIANCE}${PLAIN}${LAYERS}
  ${explainHtml('diagnostics')}
</section>`;

// The training charts, each with its text alternative and its explanation.
export const CHART_REWARD = `
<div class="chart" data-panel="reward"><h3>Episode reward</h3><div data-chart="reward"></div>${explainHtml('reward')}</div>`;

export const CHART_LOSSES = `
<div class="chart" data-panel="losses"><h3>Losses</h3><div data-chart="losses"></div>${explainHtml('losses')}</div>`;

export const CHART_ENTROPY = `
<div class="chart" data-panel="entropy"><h3>Policy entropy</h3><div data-chart="entropy"></div>${explainHtml('entropy')}</div>`;

export const CHART_GRAD_NORM = `
<div class="chart" data-panel="grad_norm"><h3>Gradient norm (before clipping)</h3><div data-chart="grad_norm"></div><p class="hint" data-ref="clipHint"></p>${explainHtml('grad_norm')}</div>`;

export const CHART_SPS = `
<div class="chart" data-panel="sps"><h3>Env steps per second</h3><div data-chart="sps"></div>${explainHtml('sps')}</div>`;

// Reward bands over seeds, and "Run N seeds".
export const SEEDS = `
<div class="chart" data-panel="seeds">
  <h3 data-ref="seedsTitle">Reward over seeds</h3>
  <div class="compare-bar controls-only">
    <label for="seeds-count">Seeds</label>
    <input type="text" inputmode="numeric" id="seeds-count" data-ref="seedsCount" aria-describedby="seeds-err">
    <label for="seeds-budget">env steps each</label>
    <input type="text" inputmode="numeric" id="seeds-budget" class="wide" data-ref="seedsBudget" aria-describedby="seeds-err">
    <button type="button" data-ref="seedsRun"></button>
    <span class="err" id="seeds-err" data-ref="seedsErr" aria-live="polite"></span>
  </div>
  <p class="hint" data-ref="seedsCompared" aria-live="polite" hidden></p>
  <canvas class="bands" data-ref="seedsCanvas" role="img" aria-label="The median, interquartile and min–max bands of the seeds' mean reward against env steps, each seed a thin line"></canvas>
  <p class="hint seeds-summary" data-ref="seedsSummary" aria-live="polite"></p>
  <h3 data-ref="seedsVarianceTitle" hidden>pg_variance over seeds (log scale): lower is a steadier gradient</h3>
  <canvas class="bands" data-ref="seedsVariance" role="img" aria-label="The median and interquartile bands of each setting's pg_variance over seeds against env steps, on a log scale, each seed a thin line" hidden></canvas>
  <p class="hint" data-ref="seedsVerdict" aria-live="polite" hidden></p>
  <button type="button" data-ref="seedsTryPreset" hidden></button>
  ${explainHtml('seeds')}
</div>`;

// The Compare menu: which settings train side by side.
export const COMPARE_MENU = `
<div class="compare-bar controls-only">
  <label for="compare-choice">Compare</label>
  <select id="compare-choice" data-ref="compareChoice" aria-describedby="compare-err compare-blocked">
    <option value="none">nothing</option>
    ${COMPARISONS.map((c) => `<option value="${c.name}">${c.menu}</option>`).join('')}
  </select>
  <label for="compare-workers">A3C workers</label>
  <input type="text" inputmode="numeric" id="compare-workers" data-ref="compareWorkers" value="4" aria-describedby="compare-err">
  <span data-ref="compareWorkersHint" hidden>(A3C trains beside this run; a change starts both afresh)</span>
  <span class="err" id="compare-err" data-ref="compareErr" aria-live="polite"></span>
  <span class="hint blocked" id="compare-blocked" data-ref="compareBlocked" aria-live="polite"></span>
</div>`;

// A3C beside the run, and the Compare menu.
export const COMPARE = `
<div class="chart" data-panel="compare">
  <h3>Compare at equal env steps</h3>
  ${COMPARE_MENU}
  <div data-chart="compare"></div>
  <p class="hint" data-ref="compareNow"></p>
  <p class="hint" data-ref="compareHint">A3C's workers each compute a gradient on parameters copied when they started, so each gradient is up to workers − 1 updates stale; A2C's are always fresh.</p>
  ${explainHtml('compare')}
</div>`;

// "Inside one update": the last batch, row by row, and its loss.
export const UPDATE = `
<details class="panel inside" data-panel="update" data-ref="updatePanel">
  <summary>Inside one update</summary>
  <div class="update-bar">
    <label class="controls-only" for="update-env">Show</label>
    <select id="update-env" class="controls-only" data-ref="updateEnv"><option value="all">all envs</option></select>
    <span class="hint" data-ref="updateSummary"></span>
  </div>
  <p class="hint scroll-cue" data-ref="updateScrollCue" hidden>The table is wider than the panel: scroll it sideways for δ_t, Â_t, R_t and log π →</p>
  <div class="table-scroll" tabindex="0" role="region" aria-label="The last update's batch, one row per step" data-ref="updateScroll">
    <table class="update"><thead data-ref="updateHead"></thead><tbody data-ref="updateBody"></tbody></table>
  </div>
  <p class="loss" data-ref="updateLoss"></p>
  ${explainHtml('update')}
</details>`;

// Links, weights, runs and metrics to and from files.
export const SHARE = `
<details class="share" data-panel="share">
  <summary>Share and save</summary>
  <div class="share-bar">
    <button type="button" data-ref="copyLink" disabled title="A link that reproduces this run bit for bit: its settings and seed">Copy link</button>
    <button type="button" data-ref="saveWeights" disabled title="The network's weights as PyTorch-state_dict-shaped JSON">Save weights</button>
    <button type="button" data-ref="loadWeights" disabled title="Load weights saved from a run with the same network settings">Load weights…</button>
    <button type="button" data-ref="saveRun" disabled title="Settings, seed, step count and every state needed to resume exactly">Save run</button>
    <button type="button" data-ref="loadRun" disabled title="Resume a saved run exactly where it was saved">Load run…</button>
    <button type="button" data-ref="saveCsv" disabled title="Every update's metrics, one column per metric">Metrics CSV</button>
    <input type="file" accept=".json,application/json" data-ref="weightsFile" hidden>
    <input type="file" accept=".json,application/json" data-ref="runFile" hidden>
  </div>
  <label class="sr-only" for="link">Link to this run</label>
  <input type="text" id="link" class="link" data-ref="link" readonly hidden>
  <p class="hint" data-ref="shareStatus" role="status"></p>
</details>`;

// Where this playground departs from the tutorial.
export const DIFFERENCES = `
<details class="differences" data-panel="differences">
  <summary>Differences from the tutorial</summary>
  <dl>${differencesHtml()}</dl>
</details>`;
