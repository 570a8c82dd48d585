// The static markup of one <a2c-playground>. Ids are unique within its
// shadow root, so several elements on a page never clash.

export const TEMPLATE = `
<div class="bar" role="toolbar" aria-label="Training controls">
  <div class="group">
    <button type="button" class="primary" data-ref="train" disabled>Train</button>
    <button type="button" data-ref="step" disabled title="Run one update: n_steps steps in each env, then one gradient step">Step</button>
    <button type="button" data-ref="reset" disabled title="Start a fresh run with the settings shown">Reset</button>
  </div>
  <div class="group">
    <label for="speed">Speed</label>
    <select id="speed" data-ref="speed" title="Real time is 50 env steps per second (CartPole's tau = 0.02 s); max trains flat out">
      <option value="1">real time</option>
      <option value="10">×10</option>
      <option value="100">×100</option>
      <option value="max">max</option>
    </select>
  </div>
  <div class="group">
    <label for="seed">Seed</label>
    <input id="seed" data-ref="seed" type="text" inputmode="numeric" autocomplete="off" spellcheck="false" aria-describedby="seed-err">
    <button type="button" data-ref="random" disabled title="Draw a fresh random seed">random</button>
  </div>
  <div class="group">
    <label for="preset">Preset</label>
    <select id="preset" data-ref="preset" aria-describedby="preset-err" title="A named set of settings: fast (quick to learn), seed (the tutorial's), sb3 (Stable-Baselines3's A2C defaults)">
      <option value="fast">fast</option>
      <option value="seed">seed</option>
      <option value="sb3">sb3</option>
    </select>
  </div>
  <span class="err form-error" id="seed-err" data-ref="seedErr" aria-live="polite"></span>
  <span class="err form-error" id="preset-err" data-ref="presetErr" aria-live="polite"></span>
</div>
<p class="status" data-ref="status" role="status">Loading the trainer…</p>
<div class="error" data-ref="error" role="alert" hidden></div>
<ul class="stats" aria-label="Run statistics">
  <li><span>env steps</span><b data-ref="statStep">0</b></li>
  <li><span>updates</span><b data-ref="statUpdates">0</b></li>
  <li><span>episodes</span><b data-ref="statEpisodes">0</b></li>
  <li><span>mean reward (last 100)</span><b data-ref="statMean">—</b></li>
  <li><span>steps/s</span><b data-ref="statSps">—</b></li>
</ul>
<div class="grid">
  <div class="left">
    <section aria-labelledby="cart-title">
      <h2 id="cart-title">Env 0</h2>
      <canvas class="cartpole" data-ref="cartpole" role="img" aria-label="The cart and pole of environment 0, drawn from its state"></canvas>
      <div class="env-line">
        <span>episode <b data-ref="envEpisode">—</b></span>
        <span>return <b data-ref="envReturn">—</b></span>
        <span>V(s) <b data-ref="envValue">—</b></span>
        <span class="marker" data-ref="marker" aria-live="off"></span>
      </div>
      <div class="readouts">
        <span class="label">π(left)</span>
        <div class="bar-track" role="meter" aria-label="probability of pushing left" aria-valuemin="0" aria-valuemax="1" data-ref="leftMeter"><div class="bar-fill" data-ref="leftBar"></div></div>
        <b data-ref="leftText">—</b>
        <span class="label">π(right)</span>
        <div class="bar-track" role="meter" aria-label="probability of pushing right" aria-valuemin="0" aria-valuemax="1" data-ref="rightMeter"><div class="bar-fill" data-ref="rightBar"></div></div>
        <b data-ref="rightText">—</b>
      </div>
    </section>
    <section aria-labelledby="scatter-title">
      <h2 id="scatter-title">Critic: predicted value vs return obtained</h2>
      <canvas class="scatter" data-ref="scatter" role="img" aria-label="Scatter of V(s_t) against the discounted return G_t over recently finished episodes"></canvas>
      <div class="legend">
        <span><i class="swatch filled"></i>pole fell</span>
        <span><i class="swatch hollow"></i>time limit (return censored)</span>
        <span><i class="swatch ramp"></i>older → newer</span>
        <span>- - y = x</span>
      </div>
      <p class="hint">explained variance <b data-ref="ev">—</b> (pole-fell episodes <b data-ref="evFell">—</b>)</p>
    </section>
  </div>
  <section class="charts" aria-label="Training curves">
    <div class="chart"><h3>Episode reward</h3><div data-chart="reward"></div></div>
    <div class="chart"><h3>Losses</h3><div data-chart="losses"></div></div>
    <div class="chart"><h3>Policy entropy</h3><div data-chart="entropy"></div></div>
    <div class="chart"><h3>Gradient norm (before clipping)</h3><div data-chart="grad_norm"></div></div>
    <div class="chart"><h3>Env steps per second</h3><div data-chart="sps"></div></div>
  </section>
</div>
<details class="settings" data-ref="settings">
  <summary>Settings <span class="hint" data-ref="settingsHint">(apply on Reset)</span></summary>
  <div class="fields" data-ref="fields"></div>
  <p class="form-error" data-ref="formErr" aria-live="polite"></p>
</details>
`;
