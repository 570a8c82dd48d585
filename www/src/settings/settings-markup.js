// The settings form's markup: the seed, the preset and what is wrong with
// the seed, for a figure's bar, and the settings panel. The run makes one set
// of these nodes (run/run.js) and puts each where a figure's markup marks its
// place (data-mount), so every figure of a run shows the one form.

// The seed field.
export const SEED = `
<div class="group full-only">
  <label for="seed">Seed</label>
  <input id="seed" data-ref="seed" type="text" inputmode="numeric" autocomplete="off" spellcheck="false" aria-describedby="seed-err">
  <button type="button" data-ref="random" disabled title="Draw a fresh random seed">random</button>
</div>`;

// The preset menu.
export const PRESET = `
<div class="group full-only">
  <label for="preset">Preset</label>
  <select id="preset" data-ref="preset" aria-describedby="status" title="A named set of settings: fast (quick to learn), seed (the tutorial's), sb3 (Stable-Baselines3's A2C defaults), and the tutorial's failure modes with their remedies">
    <option value="fast">fast</option>
  </select>
</div>`;

// What is wrong with the seed.
export const SEED_ERR = `
<span class="err form-error" id="seed-err" data-ref="seedErr" aria-live="polite"></span>`;

// One control per config field.
export const SETTINGS = `
<details class="settings" data-ref="settings" data-panel="settings">
  <summary>Settings <span class="hint" data-ref="settingsHint">(apply on Reset)</span></summary>
  <div class="fields" data-ref="fields"></div>
  <p class="form-error" data-ref="formErr" aria-live="polite"></p>
</details>`;
