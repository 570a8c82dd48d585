// The comparisons the page offers: each choice turns the current settings
// into the labelled settings trained side by side, on the same seeds and to
// the same env steps. The first side is the current settings (the element's
// own run, whose seeds seedRuns keeps), so an entry lists it first. A choice is {name} or, for
// A3C, {name: 'a3c', workers}; the `compare` attribute and the link's hash
// key write it as text (compareText) and read it back (parseCompare).
// DOM-free, so Node tests it.

// A3C's workers when the choice names none (compare="a3c"), and the control's first value.
export const A3C_WORKERS = 4;

// name: the attribute's value; menu: the control's option; sides(current,
// context) → [{label, settings}] or {reason} when these settings have no such
// comparison, or a promise of either. context: {workers, companion, presets:
// {name: config}, notes: Map of worker/catalog.js's shapes}, where
// companion({config, workers}) is a promise of the worker's `companion`
// answer: {config} of the companion, or {reason}: why there is none.
export const COMPARISONS = [
  {
    name: 'a3c',
    menu: 'A2C against A3C',
    // The run and its companion, whose config the session makes; a
    // refused one says why (settings that have no A3C form).
    sides: async (current, { workers, companion }) => {
      const answer = await companion({ config: current, workers }).catch((error) => ({ reason: error.message }));
      if (!answer.config) return answer;
      return [current, answer.config].map((settings) => side(isA3c(settings) ? `A3C, ${settings.a3c_workers} workers` : 'A2C', settings));
    },
  },
  {
    name: 'remedy',
    menu: 'this preset against its remedy',
    sides: (current, { presets, notes }) => {
      const remedy = notes.get(current.preset)?.remedy_preset;
      if (!remedy || !presets[remedy]) {
        const failures = [...notes.values()].filter((n) => n.remedy_preset).map((n) => n.name);
        return { reason: `${current.preset} has no remedy preset (the presets with one: ${failures.join(', ')})` };
      }
      const edited = Object.entries(presets[current.preset] ?? {}).some(([k, v]) => k !== 'seed' && k !== 'preset' && current[k] !== v);
      return [side(edited ? `${current.preset} (edited)` : current.preset, current), side(remedy, { ...presets[remedy], preset: remedy, seed: current.seed })];
    },
  },
  {
    name: 'reinforce',
    menu: 'REINFORCE, with baseline, and A2C',
    // The tutorial's opening argument: the same settings with each advantage,
    // the current one first.
    sides: (current) => {
      const own = current.advantage ?? 'gae';
      return [own, ...Object.keys(ADVANTAGES).filter((a) => a !== own)].map((a) => side(ADVANTAGES[a], { ...current, advantage: a }));
    },
  },
];

// The `advantage` config key's values, by the names the tutorial gives them.
const ADVANTAGES = { mc: 'REINFORCE', mc_baseline: 'REINFORCE with baseline', gae: 'A2C' };

function side(label, settings) {
  return { label, settings };
}

// Only the A3C comparison trains a companion: a second run beside the run
// itself, at equal env steps; every other comparison trains its sides in
// "Run N seeds". Which settings the companion has is the session's rule
// (companionConfig in src/wasm.rs), asked of the worker, never decided here.

// The A3C workers of the companion a choice trains beside the run, or null for none.
export function companionWorkers(choice) {
  return choice?.name === 'a3c' ? choice.workers : null;
}

// A run's and its companion's (configs, episodes, metrics) as [A2C's, A3C's],
// for a run of `config`.
export function a2cThenA3c(config, own, companion) {
  return isA3c(config) ? [companion, own] : [own, companion];
}

function isA3c(settings) {
  return (settings.a3c_workers ?? 0) > 0;
}

const NONE = ['', '0', 'none'];

// The `compare` text (an attribute, a link's key, the control) as a choice:
// {value: choice | null (no comparison)} or {error} naming what is accepted.
// A number keeps its old meaning, A3C with that many workers.
export function parseCompare(text, maxWorkers) {
  const word = String(text).trim();
  if (NONE.includes(word)) return { value: null };
  if (/^\d+$/.test(word) && Number(word) >= 1 && Number(word) <= maxWorkers) return { value: { name: 'a3c', workers: Number(word) } };
  if (word === 'a3c') return { value: { name: 'a3c', workers: A3C_WORKERS } };
  if (COMPARISONS.some((c) => c.name === word)) return { value: { name: word } };
  const names = COMPARISONS.map((c) => `"${c.name}"`).join(', ');
  return { error: `compare: expected one of ${names} (A3C with ${A3C_WORKERS} workers), a number of A3C workers from 1 to ${maxWorkers}, or "none", 0 or empty for no comparison; got "${text}"` };
}

// A choice as the text parseCompare reads: A3C as its number of workers, as links have always said it.
export function compareText(choice) {
  if (choice === null) return null;
  return choice.name === 'a3c' ? String(choice.workers) : choice.name;
}

// A promise of the choice's sides for these settings: {sides} or {reason}.
export async function comparisonSides(choice, current, context) {
  const entry = COMPARISONS.find((c) => c.name === choice.name);
  const sides = await entry.sides(current, { ...context, workers: choice.workers ?? A3C_WORKERS });
  return Array.isArray(sides) ? { sides } : sides;
}

// Whether the sides of a comparison can be trained. The session has the
// last word, through its validator and its companion rule (some settings,
// such as several critic steps per update, have no A3C form), so the reason
// it gives is the one the page shows.
export class CompareGate {
  // check(config) → Promise<{errors: {field | "": message}}>: the validator;
  // companion({config, workers}) → Promise<{config} | {reason}>: the
  // companion's config or why there is none. The worker answers each
  // question once (run/ask-once.js), so asking again costs nothing.
  constructor(check, companion) {
    this.check = check;
    this.companion = companion;
  }

  // Resolves to {sides} when every side is valid, else to {reason}: the
  // first side the validator refuses, by its label (the others are most
  // often refused for the same setting, and the line stays short).
  async sides(choice, current, context) {
    const found = await comparisonSides(choice, current, { ...context, companion: this.companion });
    if (found.reason) return found;
    const reasons = await Promise.all(found.sides.map(({ settings }) => this.reason(settings)));
    const first = reasons.findIndex((r) => r !== null);
    if (first < 0) return found;
    const others = reasons.filter((r) => r !== null).length - 1;
    const more = others > 0 ? ` (and ${others} more of its sides)` : '';
    return { reason: `${found.sides[first].label}${more}: ${reasons[first]}` };
  }

  reason(settings) {
    return this.check(settings).then(
      ({ errors }) => (Object.keys(errors).length === 0 ? null : [...new Set(Object.values(errors))].join('; ')),
      (error) => error.message,
    );
  }
}
