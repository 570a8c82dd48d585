// The bar of controls: Train (Pause while training), Step, Reset and the
// speed, and the status line under it.

import { setText } from '../ui/text.js';

export class ControlsPart {
  constructor(ui, run) {
    this.ui = ui;
    ui.train.addEventListener('click', () => (run.trainer.running ? run.act('pause') : run.act('play')));
    ui.step.addEventListener('click', () => run.act('step'));
    ui.reset.addEventListener('click', () => run.act('reset'));
    ui.speed.addEventListener('change', () => run.setSpeed(ui.speed.value));
    ui.speedMax.addEventListener('click', () => run.setSpeed('max'));
  }

  // state: the run's controlState. Text is written only when it changes,
  // which costs no layout otherwise (this runs on every batch).
  refresh({ running, blocked, invalid, speed, status, presetFailed }) {
    const ui = this.ui;
    setText(ui.train, running ? 'Pause' : 'Train');
    ui.train.disabled = blocked || (!running && invalid);
    ui.step.disabled = blocked || invalid;
    ui.reset.disabled = blocked || invalid;
    if (ui.speed.value !== speed) ui.speed.value = speed;
    ui.speedMax.hidden = speed === 'max';
    if (status === null || !ui.status) return;
    setText(ui.status, status);
    ui.status.classList.toggle('notice', status !== '');
    ui.status.classList.toggle('failed', presetFailed);
  }
}
