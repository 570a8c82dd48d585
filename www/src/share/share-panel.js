// The "Share and save" panel: a link that replays the run, and the weights,
// the whole run and the metrics as files; files loaded back are checked by
// the trainer, and one it refuses changes nothing.

import { setText } from '../ui/text.js';

// Files larger than this are refused before they are read: no weights or run
// of this playground comes near it, and a huge file would stall the tab.
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

export class SharePanel {
  // host: the element, for its export and import methods, shareLink, metrics,
  // run and emitError.
  constructor(ui, host) {
    this.ui = ui;
    this.host = host;
    ui.copyLink.addEventListener('click', () => this.copyLink());
    ui.saveWeights.addEventListener('click', () => this.save(() => host.exportWeights(), 'weights', 'json', 'application/json'));
    ui.saveRun.addEventListener('click', () => this.save(() => host.exportRun(), 'run', 'json', 'application/json'));
    ui.saveCsv.addEventListener('click', () => this.save(() => host.metricsCsv(), 'metrics', 'csv', 'text/csv'));
    ui.loadWeights.addEventListener('click', () => ui.weightsFile.click());
    ui.loadRun.addEventListener('click', () => ui.runFile.click());
    ui.weightsFile.addEventListener('change', () => this.load(ui.weightsFile, (text) => host.importWeights(text), 'weights'));
    ui.runFile.addEventListener('change', () => this.load(ui.runFile, (text) => host.importRun(text), 'run'));
  }

  // run: whether there is a run to share.
  enable(run) {
    const ui = this.ui;
    for (const b of [ui.copyLink, ui.saveWeights, ui.loadWeights, ui.saveRun, ui.loadRun, ui.saveCsv]) b.disabled = !run;
  }

  // failed: the text is an error, and looks like one.
  say(text, failed = false) {
    setText(this.ui.shareStatus, text);
    this.ui.shareStatus.classList.toggle('failed', failed);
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

  // exported(): a promise of the file's text.
  async save(exported, what, ext, type) {
    try {
      const text = await exported();
      const { run, metrics } = this.host;
      const step = metrics ? metrics.global_step : 0;
      download(text, `a2c-${run.preset}-seed${run.config.seed}-step${step}-${what}.${ext}`, type);
      this.say(`Saved the ${what} at env step ${step}.`);
    } catch (error) {
      this.say(`Could not save the ${what}: ${error.message}`, true);
    }
  }

  // imported(text): a promise that the file is in place; for a run, it
  // resolves to what a file of an older version could not restore, or null.
  async load(input, imported, what) {
    let name = 'the file';
    try {
      const file = await chosenText(input);
      name = file.name;
      const note = await imported(file.text);
      this.say(what === 'weights'
        ? `Loaded the weights from ${name}; training goes on from them with a fresh optimiser. A copied link still describes a fresh run of these settings.`
        : `Resumed the run from ${name}.${note ? ` ${note}` : ''}`);
    } catch (error) {
      const message = `Could not load ${name}: ${error.message}. Nothing was changed.`;
      this.say(message, true);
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
