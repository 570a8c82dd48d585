// A run's comparison (comparisons.js): the choice, from the `compare`
// attribute, a link or the Compare menu; whether these settings have it;
// and the A3C run trained beside this one. Every figure with a Compare menu
// shows the same choice and verdict (compare-menu.js).

import { CompareGate, COMPARISONS, A3C_WORKERS, parseCompare, companionWorkers } from './comparisons.js';
import { andList } from '../ui/format.js';

export class RunCompare {
  constructor(run) {
    this.run = run;
    // {name} or {name: 'a3c', workers}, or null: none.
    this.choice = null;
    this.gate = null;
    // What the menus say: the last wrong text's message, the choices off
    // limits for these settings and why.
    this.error = '';
    this.verdict = { disabled: new Set(), text: '', warning: false };
  }

  // check and companion: the worker's questions, as CompareGate takes them.
  loaded(check, companion) {
    this.gate = new CompareGate(check, companion);
  }

  // `compare` (comparisons.js's parseCompare) as text; null: none. A wrong
  // one is shown and reported, and the comparison stays. Only a change of
  // the companion trained beside the run starts the run afresh.
  set(text, restart) {
    const { run } = this;
    const max = run.catalog?.fields.find((f) => f.name === 'a3c_workers')?.max ?? 64;
    const parsed = text === null ? { value: null } : parseCompare(text, max);
    if (parsed.error) {
      this.error = parsed.error;
      this.show();
      run.emitError(parsed.error);
      return;
    }
    const changed = companionWorkers(parsed.value) !== companionWorkers(this.choice);
    this.error = '';
    this.choice = parsed.value;
    this.show();
    if (run.settings) this.check();
    run.links.writeHash();
    if (restart && changed && run.run) run.act('reset');
  }

  show() {
    for (const d of this.run.displays) this.showIn(d);
  }

  showIn(display) {
    display.compareChanged(this);
  }

  // The A3C workers of the companion to train beside a run of these
  // settings (null: none), and why the chosen one is left out, if it is.
  async companion(settings) {
    const { choice } = this;
    const workers = companionWorkers(choice);
    if (workers === null) return { workers: null, alone: null };
    const alone = (await this.gate.sides(choice, settings, this.run.catalog)).reason ?? null;
    if (!alone) return { workers, alone: null };
    this.set(null, false);
    return { workers: null, alone };
  }

  // The settings "Run N seeds" trains: the comparison's sides, or the
  // settings alone, saying why, when these settings have no such comparison.
  async sides(settings) {
    const { choice } = this;
    const found = choice && (await this.gate.sides(choice, settings, this.run.catalog));
    if (!found?.sides) return { sides: [{ label: settings.preset, settings }], alone: found ? `The seeds run without the comparison: ${found.reason}.` : null };
    return { sides: found.sides, alone: null };
  }

  // A choice these settings have no form of is off limits in the menu, with
  // the reason beside it; the one chosen says so, that the next run goes
  // without it, and only that is a warning. Choices other than A3C train in
  // "Run N seeds", which the line beside the menu says.
  async check() {
    const { run } = this;
    const { settings, invalid } = run.settings.state;
    const chosen = this.choice;
    const lines = [];
    const disabled = new Set();
    let warning = false;
    let compared = null;
    // Settings that are wrong themselves say so in the form, once; no
    // comparison repeats it.
    const valid = settings && !invalid && (await this.gate.reason(settings)) === null;
    for (const option of COMPARISONS) {
      // The rule for A3C is about A3C at all, so any number of workers will do.
      const isChosen = option.name === chosen?.name;
      const choice = isChosen ? chosen : { name: option.name, workers: A3C_WORKERS };
      const found = valid ? await this.gate.sides(choice, settings, run.catalog) : null;
      const reason = found?.reason ?? null;
      if (reason !== null && !isChosen) disabled.add(option.name);
      if (reason !== null) lines.push(`${isChosen ? 'The next run goes without the comparison' : 'Not for these settings'} "${option.menu}": ${reason}.`);
      if (reason !== null && isChosen) warning = true;
      else if (isChosen && found) compared = found.sides.map((s) => s.label);
      if (isChosen && compared && companionWorkers(choice) === null) lines.push(`"Run N seeds" in the Seeds panel trains ${andList(compared)} on the same seeds.`);
    }
    this.verdict = { disabled, text: lines.join(' '), warning };
    this.show();
    run.seeds?.setCompared(compared);
  }
}
