// One training run in one worker, and every figure that shows it. The run
// owns the worker (client.js), the settings form (its DOM is the run's, put
// into whichever figure shows the settings), the actions (Train, Step,
// Reset, …, one after another) and the frame loop (frames.js), which asks
// for one batch per frame and has each figure draw from the one copy of the
// data (run-data.js). A figure is a Display (figure/display.js); the run
// draws nothing itself.
//
// host: the element whose attributes configure the run and on which its
// events fire (<a2c-run>, <a2c-figure> without `run`, <a2c-playground>).
//
// Nothing trains or draws while none of the run's figures is on screen, or
// while the tab is hidden.

import { askOnce } from './ask-once.js';
import { WorkerClient } from './client.js';
import { FrameLoop } from './frames.js';
import { SettingsForm } from '../settings/settings-form.js';
import { SEED, PRESET, SEED_ERR, SETTINGS } from '../settings/settings-markup.js';
import { RunData, VIEWS, VIEW_REDRAW_MS } from './run-data.js';
import { RunLinks } from './run-links.js';
import { RunCompare } from '../compare/run-compare.js';
import { refsOf } from '../ui/refs.js';
import { setText } from '../ui/text.js';
import { metricsObject } from './metrics.js';
import { speedRate, playPace, REAL_TIME } from '../worker/protocol.js';

export class Run {
  constructor(host) {
    this.host = host;
    this.displays = new Set();
    this.data = new RunData();
    this.links = new RunLinks(this);
    this.compare = new RunCompare(this);
    this.form = this.makeFormDom();
    this.speed = 'max';
    this.connection();
    this.onVisibility = () => this.updateSuspended();
  }

  // The form's nodes, one set per run, live wherever a figure mounts them.
  makeFormDom() {
    const box = document.createElement('div');
    box.innerHTML = SEED + PRESET + SEED_ERR + SETTINGS;
    const [seed, preset, seedErr, settings] = box.children;
    const ui = refsOf(box);
    ui.random.addEventListener('click', () => this.drawSeed());
    ui.seed.addEventListener('input', () => this.settings?.changed());
    ui.preset.addEventListener('change', () => this.choosePreset(ui.preset.value));
    return { parts: { seed, preset, seedErr, settings }, ui };
  }

  // What the run knows of its worker, reset each time it starts one.
  connection() {
    // From the worker's 'loaded': {fields, presets, notes: Map, presetsVersion, solve}.
    this.catalog = null;
    // The run in place: {config, preset, names, metrics, fresh, compare}, or
    // null before the first; compare: its companion's {workers (as asked
    // for), config, names, metrics}, or null.
    this.run = null;
    // What the worker last said of itself.
    this.trainer = { running: false, policy: null, error: null };
    // The settings form (settings/settings-form.js), once the fields are known.
    this.settings = null;
    // Train, Step, Reset and the like run one after another (act()).
    this.actions = Promise.resolve();
    this.newMetrics = false;
    // nextRunNotice: what the status line says of the next run put in place
    // (a link's note), which becomes its runNotice.
    this.own = { suspended: false, linkWarning: null, attributeWarning: null, runNotice: null, nextRunNotice: null };
  }

  connect() {
    this.connection();
    this.frames = new FrameLoop(VIEWS, {
      drawView: (id) => this.drawView(id),
      // Each display catches its own drawing's failure (Display.drawView).
      viewFailed: () => {},
      everyFrame: (now, dt) => this.everyFrame(now, dt),
      pull: () => this.client.notice('pull'),
      canPull: () => this.catalog !== null && !this.trainer.error,
      suspended: () => this.own.suspended,
    }, { redrawEveryMs: VIEW_REDRAW_MS });
    this.startWorker();
    document.addEventListener('visibilitychange', this.onVisibility);
    this.links.connect();
    this.updateSuspended();
    this.updateHidden();
    this.frames.start();
  }

  disconnect() {
    const why = 'the element was removed from the page';
    this.frames.stop();
    document.removeEventListener('visibilitychange', this.onVisibility);
    this.links.disconnect();
    this.client.stop(why);
  }

  // --- figures ----------------------------------------------------------------

  attach(display) {
    this.displays.add(display);
    this.mountForm(display);
    display.runChanged();
    if (this.catalog) display.loaded();
    this.compare.showIn(display);
    this.links.seedsShown(display);
    if (this.trainer.error) display.failed(this.trainer.error, () => this.restart());
    display.refresh(this.controlState);
    this.updateSuspended();
    this.updateHidden();
    this.frames?.invalidate();
  }

  detach(display) {
    this.displays.delete(display);
    this.updateSuspended();
    this.updateHidden();
  }

  // A figure that shows the settings gets the form's nodes (the last to ask).
  mountForm(display) {
    for (const place of display.root.querySelectorAll('[data-mount]')) place.replaceWith(this.form.parts[place.dataset.mount]);
  }

  // The figures on screen; the view ids one of them draws.
  get shown() {
    return [...this.displays].filter((d) => d.onScreen);
  }

  // The first figure's seeds panel: "Run N seeds" is the run's, drawn there.
  get seeds() {
    for (const d of this.displays) if (d.seeds) return d.seeds;
    return null;
  }

  // Off screen or in a hidden tab, nothing runs: no training, no drawing.
  updateSuspended() {
    const on = !(this.shown.length > 0 && document.visibilityState === 'visible');
    if (on === this.own.suspended || !this.client) return;
    this.own.suspended = on;
    this.client.notice('suspend', { on });
  }

  // Views no figure on screen shows are not drawn.
  updateHidden() {
    const shown = this.shown;
    this.frames?.setHidden(new Set(VIEWS.filter((id) => !shown.some((d) => d.draws(id)))));
  }

  drawView(id) {
    for (const d of this.shown) if (d.draws(id)) d.drawView(id);
  }

  everyFrame(now, dt) {
    const step = this.data.advance(dt);
    for (const d of this.shown) d.frame(now, step);
    if (!this.newMetrics) return;
    this.newMetrics = false;
    for (const d of this.displays) d.update();
    this.emit('a2c-update', this.run.metrics);
  }

  // --- the worker -------------------------------------------------------------

  startWorker() {
    this.clearRun();
    this.client = new WorkerClient((message) => this.onPush(message));
    this.client.start();
    this.setSpeed(this.host.getAttribute('speed') ?? 'max');
  }

  // A fresh worker after one failed: it loads again and starts a run from
  // the attributes, as on connecting.
  restart() {
    this.client.stop('the worker was restarted');
    this.connection();
    this.frames.arrived();
    for (const d of this.displays) d.restarting();
    this.startWorker();
    this.updateSuspended();
    this.refresh();
  }

  onPush(m) {
    switch (m.type) {
      case 'loaded':
        this.onLoaded(m);
        break;
      case 'batch':
        this.onBatch(m);
        break;
      case 'running':
        this.trainer.running = m.running;
        break;
      case 'policy':
        this.onPolicy(m);
        break;
      case 'error':
        this.showError(m.message);
        break;
    }
    this.refresh();
  }

  onLoaded({ fields, presets, notes, presetsVersion, solve }) {
    this.catalog = { fields, presets, notes: new Map(notes.map((n) => [n.name, n])), presetsVersion, solve };
    // One request per settings checked, however many parts ask; likewise per companion asked for.
    this.check = askOnce((config) => this.client.request('validate', config));
    this.compare.loaded(this.check, askOnce((question) => this.client.request('companion', question)));
    this.settings = new SettingsForm(this.form.ui, this.catalog, this.check, {
      onVerdict: () => {
        this.refresh();
        this.compare.check();
      },
      onPreset: () => this.showNote(),
    });
    for (const d of this.displays) d.loaded();
    this.links.start(this.host.hasAttribute('autoplay') ? 'play' : 'start');
  }

  onBatch(batch) {
    this.frames.arrived();
    this.data.take(batch);
    const run = this.run;
    if (!run) return;
    if (batch.compareLatest && run.compare) run.compare.metrics = metricsObject(run.compare.names, batch.compareLatest);
    if (batch.latest) {
      run.fresh = false;
      run.metrics = metricsObject(run.names, batch.latest);
      this.newMetrics = true;
      this.frames.invalidate();
    }
  }

  onPolicy(m) {
    if (m.mode !== this.trainer.policy) {
      this.trainer.policy = m.mode;
      this.data.player.clear();
    }
    // Watch and play are drawn at their pace whatever the training speed.
    this.data.player.setRate(m.mode ? REAL_TIME * m.pace : speedRate(this.speed));
    for (const d of this.displays) d.policy(m);
  }

  // A run the worker has put in place (reset or importRun answered): its
  // preset's name and the A3C workers of the run beside it, as asked for.
  showRun({ config, names, metrics, compare }, preset, workers) {
    this.run = {
      config,
      preset,
      names,
      metrics: metricsObject(names, metrics),
      fresh: true,
      compare: compare && { workers, config: compare.config, names: compare.names, metrics: null },
    };
    this.own.linkWarning = null;
    this.own.runNotice = this.own.nextRunNotice;
    this.own.nextRunNotice = null;
    this.clearRun();
    this.settings.state.runChanged(config);
    this.settings.showConfig(config);
    this.links.writeHash();
    this.refresh();
    this.emit('a2c-run', { ...config });
  }

  clearRun() {
    this.data.clear();
    for (const d of this.displays) d.runChanged();
    this.frames?.invalidate();
  }

  // --- what the elements' scripting reaches ---------------------------------------

  get metrics() {
    return this.run?.metrics ?? null;
  }

  get config() {
    return this.run ? { ...this.run.config } : null;
  }

  get shareLink() {
    return this.links.shareLink;
  }

  // A promise of the worker's answer (worker/protocol.js's requests).
  request(method, arg) {
    return this.client.request(method, arg);
  }

  exportWeights() {
    return this.request('exportWeights');
  }

  importWeights(json) {
    return this.request('importWeights', json);
  }

  exportRun() {
    return this.request('exportRun');
  }

  metricsCsv() {
    return this.request('metricsCsv');
  }

  watch({ greedy = true } = {}) {
    this.client.notice('policy', { mode: 'watch', greedy, pace: 1 });
  }

  // pace: a fraction of real time (PLAY_PACES); a wrong one is refused,
  // saying which are accepted. Returns whether play starts.
  playYourself({ pace = 0.5 } = {}) {
    try {
      playPace(pace);
    } catch (error) {
      this.emitError(error.message);
      return false;
    }
    this.client.notice('policy', { mode: 'play', greedy: true, pace });
    return true;
  }

  stopPolicy() {
    this.client.notice('policy', { mode: null });
  }

  // Pushes the pole while the policy is watched or played: +1 to the right.
  poke(direction) {
    this.client.notice('poke', { direction: Math.sign(direction) });
  }

  // --- actions ----------------------------------------------------------------

  // Runs task() after every action asked for before it; resolves or rejects as it does.
  queue(task) {
    const done = this.actions.then(task);
    this.actions = done.catch(() => {});
    return done;
  }

  // Train ('play'), Pause, Step, Reset, 'restart' (Reset, then Train) and
  // 'start' (a first run, unless an action has already made one), one after
  // another. Each but Pause waits for the form's check and is refused while
  // the form is invalid; a run that has not started yet takes the form's
  // settings first.
  act(action) {
    this.queue(() => this.perform(action)).catch((error) => {
      if (!this.trainer.error) this.emitError(error.message);
    });
  }

  async perform(action) {
    if (!this.catalog || this.trainer.error) return;
    if (action === 'pause') {
      this.client.notice('pause');
      return;
    }
    if (action === 'play' && this.trainer.running) return;
    const { settings, errors } = await this.settings.state.settled();
    if (Object.keys(errors).length > 0 || settings === null) return;
    if (action === 'start' && this.run) return;
    if (this.settings.state.takesForm(action, this.run)) await this.startRun(settings, action);
    if (action === 'play' || action === 'restart' || action === 'step') {
      this.run.fresh = false;
      await this.client.request(action === 'step' ? 'step' : 'play');
    }
  }

  // A fresh run of the form's settings; one the trainer refuses changes
  // nothing. Settings that have no A3C form start alone, and the page says
  // so where the run was asked for (the status line, or beside the remedy).
  async startRun(settings, action) {
    const { workers, alone } = await this.compare.companion(settings);
    let run;
    try {
      run = await this.client.request('reset', { config: settings, compare: workers });
    } catch (error) {
      this.settings.showRejection(error.message);
      throw error;
    }
    this.showRun(run, settings.preset, workers);
    if (alone) {
      this.own.runNotice = `${settings.preset} runs without the A3C comparison: ${alone}.`;
      if (action === 'restart') for (const d of this.displays) d.remedyNotice(this.own.runNotice);
      this.refresh();
    }
  }

  // Resolves once the saved run is in place, after any action asked for
  // before, to its loadNote (see worker/protocol.js).
  importRun(json) {
    return this.queue(async () => {
      const run = await this.client.request('importRun', json);
      this.showRun(run, this.form.ui.preset.value, null);
      return run.loadNote;
    });
  }

  setSpeed(speed) {
    let rate;
    try {
      rate = speedRate(speed);
    } catch (error) {
      this.emitError(error.message);
      return;
    }
    this.speed = String(speed);
    if (!this.trainer.policy) this.data.player.setRate(rate);
    this.client.notice('speed', { speed: this.speed });
    this.refresh();
  }

  async drawSeed() {
    try {
      this.form.ui.seed.value = String(await this.client.request('randomSeed'));
    } catch (error) {
      this.emitError(error.message);
      return;
    }
    this.settings.changed();
  }

  // A preset replaces every field shown except the seed. Returns whether it did.
  choosePreset(name) {
    const error = this.settings.choosePreset(name);
    if (error) this.emitError(error);
    return error === null;
  }

  // The preset's remedy, trained at once.
  applyRemedy() {
    const note = this.catalog.notes.get(this.form.ui.preset.value);
    if (note?.remedy_preset && this.choosePreset(note.remedy_preset)) this.act('restart');
  }

  // The failure mode (or remedy) the chosen preset demonstrates.
  showNote() {
    const { notes, presets } = this.catalog;
    const note = notes.get(this.settings.preset);
    const remedy = note?.remedy_preset && presets[note.remedy_preset] ? note.remedy_preset : null;
    for (const d of this.displays) d.showNote(note, remedy, presets[note?.failure_preset]);
    this.frames.invalidate();
  }

  // What the controls show: whether they can act, and the status line.
  get controlState() {
    const { run, trainer } = this;
    const form = this.settings?.state;
    const blocked = !this.catalog || Boolean(trainer.error);
    return {
      running: trainer.running,
      blocked,
      invalid: Boolean(form?.invalid),
      noRun: blocked || !run,
      policy: trainer.policy,
      speed: this.speed,
      status: blocked ? null : this.own.linkWarning ?? (form.status(run) || (this.own.attributeWarning ?? this.own.runNotice ?? '')),
      presetFailed: Boolean(form?.errors.preset),
    };
  }

  // Called on every batch: each figure writes only what changed.
  refresh() {
    const state = this.controlState;
    this.form.ui.random.disabled = state.blocked;
    if (!state.blocked) setText(this.form.ui.settingsHint, this.settings.state.hint());
    for (const d of this.displays) d.refresh(state);
  }

  showError(message) {
    this.trainer.error = message;
    this.trainer.running = false;
    // Starting afresh helps where the worker had loaded and then failed.
    const restart = this.catalog ? () => this.restart() : null;
    for (const d of this.displays) d.failed(message, restart);
    this.refresh();
    this.emitError(message);
  }

  emit(type, detail) {
    this.host.dispatchEvent(new CustomEvent(type, { detail, bubbles: true }));
  }

  emitError(message) {
    this.emit('a2c-error', message);
  }
}
