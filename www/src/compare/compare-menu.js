// The Compare menu: the run's comparison (run-compare.js) as a choice, its
// A3C workers, and why a choice is off limits for these settings.

import { companionWorkers } from './comparisons.js';

export class CompareMenu {
  constructor(ui, run) {
    this.ui = ui;
    const choose = () => run.compare.set(ui.compareChoice.value === 'a3c' ? ui.compareWorkers.value : ui.compareChoice.value, true);
    ui.compareChoice.addEventListener('change', choose);
    ui.compareWorkers.addEventListener('change', () => ui.compareChoice.value === 'a3c' && choose());
  }

  // compare: the run's RunCompare. While its last text was wrong, the menu
  // keeps what was typed beside the message.
  show({ choice, error, verdict }) {
    const ui = this.ui;
    ui.compareErr.textContent = error;
    if (!error) {
      ui.compareChoice.value = choice?.name ?? 'none';
      // The workers are the companion's: a choice that trains none has none to set.
      const workers = companionWorkers(choice);
      if (workers !== null) ui.compareWorkers.value = String(workers);
      ui.compareWorkers.disabled = choice !== null && workers === null;
      // What the workers do is said once they do it: beside A3C alone.
      ui.compareWorkersHint.hidden = workers === null;
    }
    for (const option of ui.compareChoice.options) option.disabled = verdict.disabled.has(option.value);
    ui.compareBlocked.textContent = verdict.text;
    ui.compareBlocked.classList.toggle('notice', verdict.warning);
  }
}
