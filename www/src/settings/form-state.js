// The settings form as a state machine, free of the DOM so Node can test it:
// the settings the form holds, what is wrong with them, and how they differ
// from the run in place. Every edit goes to the validator at once; an action
// that needs the form waits for the check of the latest edit (settled()).

import { changedFields } from './fields.js';

export class FormState {
  // check(config) → Promise<{config, errors: {field | "": message}}>: the
  // validator. fields: configFields(), the order `changed` lists them in
  // (the seed last, as it is apart from the other settings).
  constructor(check, fields) {
    this.check = check;
    this.fields = [...fields.filter((f) => f.name !== 'seed'), ...fields.filter((f) => f.name === 'seed')];
    this.edits = 0;
    this.latest = Promise.resolve();
    // The form as read: {preset, ...field values, seed}; undefined where the text does not parse.
    this.settings = null;
    this.errors = {};
    // The normalised config when the form is valid, else null.
    this.config = null;
    this.run = null;
    this.changed = [];
  }

  get invalid() {
    return Object.keys(this.errors).length > 0;
  }

  // settings: the form as read; syntaxErrors: {field: message} for text that
  // did not parse. What parses goes to the validator even when some field
  // does not, so every wrong field shows its message at once. Resolves to
  // whether this edit's check is the form's state (a later edit supersedes it).
  edit(settings, syntaxErrors) {
    const edit = ++this.edits;
    this.settings = settings;
    const checkable = Object.fromEntries(Object.entries(settings).filter(([, v]) => v !== undefined));
    this.latest = Promise.resolve()
      .then(() => this.check(checkable))
      .catch((error) => ({ config: null, errors: { '': error.message } }))
      .then((result) => {
        if (edit !== this.edits) return false;
        this.errors = { ...result.errors, ...syntaxErrors };
        this.config = Object.keys(syntaxErrors).length === 0 ? result.config : null;
        this.compare();
        return true;
      });
    return this.latest;
  }

  // Resolves once the latest edit has been checked, to {settings, errors}.
  async settled() {
    let latest;
    do {
      latest = this.latest;
      await latest;
    } while (latest !== this.latest);
    return { settings: this.settings, errors: this.errors };
  }

  // A new run is in place (its full config), or none (null).
  runChanged(config) {
    this.run = config;
    this.compare();
  }

  compare() {
    this.changed = this.config && this.run ? changedFields(this.config, this.run, this.fields) : [];
  }

  // Whether `action` starts a run from the form's settings first: Reset and
  // restart (Reset, then Train) always do; anything else does when there is
  // no run yet, or when the run has not trained and the form has changed.
  takesForm(action, run) {
    return action === 'reset' || action === 'restart' || !run || (run.fresh && this.changed.length > 0);
  }

  // The status line: what stops training, or what waits for Reset. A preset
  // that does not exist is the one thing to fix, whatever else is wrong.
  status(run) {
    if (this.errors.preset) return this.errors.preset;
    if (this.invalid) return 'Fix the highlighted settings to train.';
    if (this.changed.length > 0) return `Changed settings (${this.changed.join(', ')}) apply when you press ${run?.fresh ? 'Train or ' : ''}Reset.`;
    return '';
  }

  // The hint beside the settings panel's title.
  hint() {
    return this.changed.length > 0 ? `(${this.changed.length} changed: press Reset to apply)` : '(apply on Reset)';
  }
}
