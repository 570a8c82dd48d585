// The settings as the page shows them: the seed and the preset in the bar,
// one control per config field in the settings panel, and their error
// messages. What they say goes to the form's state machine (form-state.js);
// its verdict is shown here when the validator has spoken.

import { SettingsPanel } from './settings-panel.js';
import { FormState } from './form-state.js';
import { parseFieldValue } from './fields.js';
import { configFromPairs } from './pairs.js';
import { mootFields } from './moot.js';

// The preset a figure starts from when its settings name none.
const DEFAULT_PRESET = 'fast';

export class SettingsForm {
  // catalog: the worker's {fields, presets}; check(config): the validator.
  // onVerdict(): the form's state has changed; onPreset(): the preset shown
  // has changed.
  constructor(ui, { fields, presets }, check, { onVerdict, onPreset }) {
    this.ui = ui;
    this.fields = fields;
    this.presets = presets;
    this.onVerdict = onVerdict;
    this.onPreset = onPreset;
    this.state = new FormState(check, fields);
    this.seedField = fields.find((f) => f.name === 'seed');
    // A preset name given by an attribute, a URL parameter or a link that
    // names no preset. The fields keep a real preset's values (the menu's),
    // so the check reports the name once, not every field as empty.
    this.unknownPreset = null;
    ui.preset.replaceChildren(...Object.keys(presets).map((name) => new Option(name, name)));
    this.panel = new SettingsPanel(ui.fields, fields, 'field', () => this.changed());
  }

  // The preset the form's settings name (perhaps one that does not exist).
  get preset() {
    return this.unknownPreset ?? this.ui.preset.value;
  }

  // The form as read goes to the state machine, which has the validator
  // check it; the verdict is shown when it comes.
  async changed() {
    const { values, errors } = this.panel.read();
    this.panel.setMoot(mootFields(values, this.fields));
    const seed = parseFieldValue(this.seedField, this.ui.seed.value);
    if ('error' in seed) errors.seed = seed.error;
    const edit = this.state.edit({ preset: this.preset, ...values, seed: seed.value }, errors);
    this.onVerdict();
    if (await edit) this.showVerdict();
  }

  showVerdict() {
    const { errors, changed } = this.state;
    const ui = this.ui;
    const names = this.panel.names;
    this.panel.showErrors(errors);
    ui.seedErr.textContent = errors.seed ?? '';
    // The status line says what is wrong with the preset (form-state.js).
    ui.preset.setAttribute('aria-invalid', String('preset' in errors));
    const shown = new Set([...names, 'seed', 'preset']);
    ui.formErr.textContent = Object.entries(errors).filter(([k]) => !shown.has(k)).map(([, v]) => v).join('\n');
    if (Object.keys(errors).some((k) => names.includes(k))) ui.settings.open = true;
    this.panel.markChanged(changed);
    this.onVerdict();
  }

  // A message the trainer gave for the form's settings as a whole.
  showRejection(message) {
    this.ui.formErr.textContent = message;
    this.ui.settings.open = true;
  }

  // A preset replaces every field shown except the seed. Returns the error
  // message if there is no such preset, else null.
  choosePreset(name) {
    if (!Object.hasOwn(this.presets, name)) return `preset must be one of ${Object.keys(this.presets).map((p) => `"${p}"`).join(', ')}, got "${name}"`;
    this.unknownPreset = null;
    this.ui.preset.value = name;
    this.panel.setValues(this.presets[name]);
    this.onPreset();
    this.changed();
    return null;
  }

  // The run's own config: nothing is pending.
  showConfig(config) {
    this.ui.seed.value = String(config.seed);
    this.panel.setValues(config);
    this.onPreset();
    this.changed();
  }

  // Settings as name → text pairs (attributes, URL parameters, a link's
  // hash) into the form, where they apply like the user's edits. present:
  // the pairs given; removed: the names whose setting goes back to the
  // preset's. base: the pairs describe a whole run (a preset plus changes),
  // so fields they do not name take the preset's value. Returns the config
  // they give, for the validator's messages about them.
  applyPairs(present, removed, base) {
    const config = configFromPairs(present, this.fields);
    let seedText = present.find(([name]) => name === 'seed')?.[1];
    const presetName = config.preset ?? (base ? DEFAULT_PRESET : this.preset);
    const preset = Object.hasOwn(this.presets, presetName) ? this.presets[presetName] : undefined;
    if (base || 'preset' in config) {
      this.unknownPreset = preset ? null : presetName;
      if (preset) this.ui.preset.value = presetName;
      const shown = preset ?? this.presets[this.ui.preset.value];
      this.panel.setValues(shown);
      seedText ??= String(shown.seed);
    }
    const formPreset = this.presets[this.ui.preset.value];
    for (const name of removed) {
      if (name === 'seed') seedText = String(formPreset.seed);
      else if (name in formPreset) this.panel.setValues({ [name]: formPreset[name] });
    }
    if (seedText !== undefined) this.ui.seed.value = seedText;
    this.panel.setValues(Object.fromEntries(Object.entries(config).filter(([name]) => name !== 'preset' && name !== 'seed')));
    this.onPreset();
    this.changed();
    const given = { ...config, preset: presetName };
    if (seedText !== undefined) given.seed = parseFieldValue(this.seedField, seedText).value ?? seedText;
    return given;
  }

  // Fields the host page chose to hide (the hide attribute).
  setHidden(names) {
    this.panel.setHidden(names);
  }
}
