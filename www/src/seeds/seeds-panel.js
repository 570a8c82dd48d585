// The element's "Seeds" panel: how many seeds and how many env steps each,
// the "Run N seeds" button, the bands chart (bands.js), one set of
// bands per setting compared, and the solve summary under it, a line per
// setting; when REINFORCE is compared, pg_variance's bands and whether they
// bear the tutorial's argument out (variance-lesson.js). The runs themselves
// are seed-runs.js's.

import { SeedRuns } from './seed-runs.js';
import { drawBands, logAxis, rewardAxis } from './bands.js';
import { varianceLesson, VARIANCE_PRESET } from './variance-lesson.js';
import { setText } from '../ui/text.js';
import { bands, solveSummary } from './seed-stats.js';
import { parseSeedCount, parseSeedBudget, SEED_BUDGET } from './seed-counts.js';
import { thousands, andList } from '../ui/format.js';

const REDRAW_MS = 200;

export class SeedsPanel {
  // host: {settings(): Promise of valid settings or null, sides(settings):
  // Promise of {sides: [{label, settings}] (the comparison's, or the
  // settings alone), alone: why the comparison was left out, or null}, solve(): the
  // trainer's solveTest() or null before it has loaded, colors(), parallel(),
  // beforeRun() (the element's own run pauses), emitError(message),
  // onCount() (the count changed: the link keeps it), tryPreset(name) (the
  // element's own run starts afresh on that preset)}.
  constructor(ui, host) {
    this.ui = ui;
    this.host = host;
    this.count = 1;
    // The labels of the settings the Compare menu's choice trains, or null.
    this.compared = null;
    this.runs = null;
    this.drawn = { bandPoints: 0, seedLines: 0, sets: [], done: false, variance: null };
    // Whether a drawing is due, and when the last one was.
    this.pending = false;
    this.drawnAt = -Infinity;
    ui.seedsBudget.value = String(SEED_BUDGET.initial);
    ui.seedsCount.addEventListener('change', () => this.setCount(ui.seedsCount.value));
    // A wrong budget is said at once, not only when Run is pressed.
    ui.seedsBudget.addEventListener('change', () => setText(ui.seedsErr, parseSeedBudget(ui.seedsBudget.value).error ?? ''));
    ui.seedsRun.addEventListener('click', () => (this.running ? this.stop('stopped') : this.run().catch(() => {})));
    ui.seedsTryPreset.addEventListener('click', () => host.tryPreset(VARIANCE_PRESET));
    const resized = new ResizeObserver(() => this.redraw());
    resized.observe(ui.seedsCanvas);
    resized.observe(ui.seedsVariance);
    this.showCount();
  }

  get running() {
    return this.runs !== null && !this.runs.done && this.runs.stopped === null;
  }

  // `seeds` (the attribute, a link's key or the field) as text; null: 1.
  // A wrong one is shown and reported, and the count stays.
  setCount(text) {
    const parsed = text === null ? { value: 1 } : parseSeedCount(text);
    if (parsed.error) {
      setText(this.ui.seedsErr, parsed.error);
      this.host.emitError(parsed.error);
      return;
    }
    setText(this.ui.seedsErr, '');
    this.count = parsed.value;
    this.showCount();
    this.host.onCount();
  }

  showCount() {
    this.ui.seedsCount.value = String(this.count);
    const each = this.compared ? ' of each' : '';
    setText(this.ui.seedsRun, this.running ? 'Stop seeds' : `Run ${this.count} seed${this.count === 1 ? '' : 's'}${each}`);
  }

  // labels: the settings the next run of seeds compares, or null for the current ones alone.
  setCompared(labels) {
    this.compared = labels;
    this.ui.seedsCompared.hidden = labels === null;
    setText(this.ui.seedsCompared, labels ? `Each seed trains ${andList(labels)} (the Compare menu's choice), to the same env steps.` : '');
    this.showCount();
  }

  // Trains the seeds of the current settings to `steps` env steps each (the
  // budget field's when absent). Resolves to seedRuns once all have; rejects,
  // saying why, if the settings or the budget are wrong or a seed fails.
  async run({ steps } = {}) {
    const budget = steps === undefined ? parseSeedBudget(this.ui.seedsBudget.value) : parseSeedBudget(String(steps));
    const solve = this.host.solve();
    const settings = await this.host.settings();
    const why = budget.error
      ?? (solve === null ? 'seeds: the trainer has not loaded yet' : null)
      ?? (settings === null ? 'seeds: the settings are not valid; correct them first' : null);
    if (why) {
      setText(this.ui.seedsErr, why);
      this.host.emitError(why);
      throw new Error(why);
    }
    const { sides, alone } = await this.host.sides(settings);
    setText(this.ui.seedsErr, alone ?? '');
    this.ui.seedsBudget.value = String(budget.value);
    this.stop('a new run of seeds started');
    this.host.beforeRun();
    const runs = new SeedRuns({ sides, count: this.count, budget: budget.value, solve, onChange: () => this.redraw() });
    this.runs = runs;
    this.showCount();
    try {
      await runs.start(this.host.parallel());
    } catch (error) {
      if (this.runs === runs && runs.stopped !== 'stopped') {
        setText(this.ui.seedsErr, error.message);
        this.host.emitError(error.message);
      }
      throw error;
    } finally {
      if (this.runs === runs) this.showCount();
      this.redraw();
    }
    return this.seedRuns;
  }

  stop(why) {
    this.runs?.stop(why);
    this.showCount();
  }

  // [{seed, metrics}] of the first setting (the current one), in seed
  // order, or null before any run of seeds.
  get seedRuns() {
    return this.runs && seedsOf(this.runs.runs);
  }

  // [{label, settings, runs: [{seed, metrics}]}], a setting each, when the
  // last run of seeds compared settings; else null.
  get compareSeedRuns() {
    const sets = this.runs?.sets;
    if (!sets || sets.length < 2) return null;
    return sets.map(({ label, settings, runs }) => ({ label, settings: { ...settings }, runs: seedsOf(runs) }));
  }

  // At most one drawing per REDRAW_MS, in an animation frame, however many
  // seeds report: drawing on every frame took a tenth of a core from the seeds.
  redraw() {
    if (this.pending) return;
    this.pending = true;
    setTimeout(() => requestAnimationFrame(() => {
      this.pending = false;
      this.drawnAt = performance.now();
      this.draw();
    }), Math.max(0, this.drawnAt + REDRAW_MS - performance.now()));
  }

  draw() {
    const { runs, ui } = this;
    if (!runs) return;
    const sets = bandSets(runs, (r) => r.curve);
    const labels = sets.map((set) => set.label);
    setText(ui.seedsTitle, `${runs.solve.window}-episode mean reward over seeds${sets.length > 1 ? `: ${labels.join(' against ')}` : ''}`);
    // What was drawn, and whether from finished runs: the drawing trails
    // the runs by an animation frame.
    const colors = this.host.colors();
    this.drawn = { ...drawBands(ui.seedsCanvas, { sets, budget: runs.budget, axis: rewardAxis(runs.solve.reward) }, colors), sets: labels, done: runs.done, variance: null };
    const lines = sets.map(({ label, curves }) => summaryText(solveSummary(curves, runs.solve.reward), runs, curves));
    setText(ui.seedsSummary, sets.length === 1 ? lines[0] : lines.map((line, i) => `${labels[i]}: ${line}`).join('\n'));
    this.drawVariance(colors);
  }

  // pg_variance's bands and the verdict, when REINFORCE is compared.
  drawVariance(colors) {
    const { runs, ui } = this;
    const lesson = varianceLesson(runs.sets);
    for (const el of [ui.seedsVarianceTitle, ui.seedsVariance, ui.seedsVerdict]) el.hidden = lesson === null;
    const offer = lesson !== null && !lesson.holds && runs.sets[0].settings.preset !== VARIANCE_PRESET;
    ui.seedsTryPreset.hidden = !offer;
    if (lesson === null) return;
    const sets = bandSets(runs, (r) => r.variance);
    const drawn = drawBands(ui.seedsVariance, { sets, budget: runs.budget, axis: logAxis(sets) }, colors);
    const offered = offer ? ` The ${VARIANCE_PRESET} preset's settings show it.` : '';
    setText(ui.seedsVerdict, `${runs.done ? '' : 'So far: '}${lesson.text}${offered}`);
    setText(ui.seedsTryPreset, `Try the ${VARIANCE_PRESET} preset`);
    this.drawn.variance = { bandPoints: drawn.bandPoints, holds: lesson.holds, offered: offer, verdict: ui.seedsVerdict.textContent };
  }

  get debugState() {
    return { count: this.count, running: this.running, ...this.drawn, summary: this.ui.seedsSummary.textContent };
  }
}

// Each setting's seeds as drawBands() takes them: the curve `pick` reads of
// each seed's run, and the bands over them.
function bandSets(runs, pick) {
  return runs.sets.map(({ label, runs: seeds }) => {
    const curves = seeds.map(pick);
    return { label, curves, rows: bands(curves, runs.budget) };
  });
}

function seedsOf(runs) {
  return runs.map(({ seed, metrics }) => ({ seed, metrics }));
}

function summaryText({ seeds, solved, median, min, max }, { budget, solve, done }, curves) {
  const trained = Math.min(...curves.map((c) => c.step));
  const so = done ? '' : ` (so far: every seed has trained at least ${thousands(trained)})`;
  const rule = `a ${solve.window}-episode mean of ${solve.reward}`;
  if (solved === 0) return `No seed of ${seeds} reached ${rule} within ${thousands(budget)} env steps${so}.`;
  const mid = median === null ? `the median seed did not reach it within ${thousands(budget)}` : `median ${thousands(median)} env steps to reach it`;
  return `${solved} of ${seeds} seeds reached ${rule}; ${mid}; the solved ones took ${thousands(min)} to ${thousands(max)} env steps${so}.`;
}
