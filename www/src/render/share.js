// The "Share and save" panel: a link that replays the run, and the weights,
// the whole run and the metrics as files; files loaded back are checked by
// the trainer, and one it refuses changes nothing.

import { setText } from './text.js';

// Files larger than this are refused before they are read: no weights or run
// of this playground comes near it, and a huge file would stall the tab.
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

export class SharePanel {
  // host: the element, for call(method, arg), shareLink, state and emitError.
  constructor(ui, host) {
    this.ui = ui;
    this.host = host;
    ui.copyLink.addEventListener('click', () => this.copyLink());
    ui.saveWeights.addEventListener('click', () => this.save('exportWeights', 'weights', 'json', 'application/json'));
    ui.saveRun.addEventListener('click', () => this.save('exportRun', 'run', 'json', 'application/json'));
    ui.saveCsv.addEventListener('click', () => this.save('metricsCsv', 'metrics', 'csv', 'text/csv'));
    ui.loadWeights.addEventListener('click', () => ui.weightsFile.click());
    ui.loadRun.addEventListener('click', () => ui.runFile.click());
    ui.weightsFile.addEventListener('change', () => this.load(ui.weightsFile, 'importWeights', 'weights'));
    ui.runFile.addEventListener('change', () => this.load(ui.runFile, 'importRun', 'run'));
  }

  // run: whether there is a run to share; canCheckpoint: whether the trainer saves whole runs.
  enable(run, canCheckpoint) {
    const ui = this.ui;
    for (const b of [ui.copyLink, ui.saveWeights, ui.loadWeights, ui.saveCsv]) b.disabled = !run;
    for (const b of [ui.saveRun, ui.loadRun]) {
      b.disabled = !run || !canCheckpoint;
      if (!canCheckpoint) b.title = 'This build of the trainer cannot save or load whole runs yet';
    }
  }

  say(text) {
    setText(this.ui.shareStatus, text);
  }

  copyLink() {
    const link = this.host.shareLink;
    if (!link) return;
    const ui = this.ui;
    ui.link.hidden = false;
    ui.link.value = link;
    ui.link.select();
    if (!navigator.clipboard) {
      this.say('Copy the link above: this page may not use the clipboard.');
      return;
    }
    navigator.clipboard.writeText(link).then(
      () => this.say('Link copied: it reproduces this run (settings and seed) bit for bit.'),
      () => this.say('Copy the link above: the browser did not allow copying.'),
    );
  }

  async save(method, what, ext, type) {
    const s = this.host.state;
    try {
      const text = await this.host.call(method);
      const step = s.metrics ? s.metrics.global_step : 0;
      download(text, `a2c-${s.runPreset}-seed${s.runConfig.seed}-step${step}-${what}.${ext}`, type);
      this.say(`Saved the ${what} at env step ${step}.`);
    } catch (error) {
      this.say(`Could not save the ${what}: ${error.message}`);
    }
  }

  async load(input, method, what) {
    let name = 'the file';
    try {
      const file = await chosenText(input);
      name = file.name;
      await this.host.call(method, file.text);
      this.say(what === 'weights'
        ? `Loaded the weights from ${name}; training goes on from them with a fresh optimiser. A copied link still describes a fresh run of these settings.`
        : `Resumed the run from ${name}.`);
    } catch (error) {
      const message = `Could not load ${name}: ${error.message}. Nothing was changed.`;
      this.say(message);
      this.host.emitError(message);
    }
  }
}

function download(text, filename, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.click();
  // The click has started the download by the next task.
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

// The text of the file chosen in `input`, or an Error saying why not.
async function chosenText(input) {
  const file = input.files[0];
  input.value = '';
  if (!file) throw new Error('no file was chosen');
  if (file.size > MAX_FILE_BYTES) throw new Error(`${file.name} is ${(file.size / 1e6).toFixed(0)} MB, larger than any file this playground saves`);
  return { name: file.name, text: await file.text() };
}
