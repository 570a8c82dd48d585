import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CompareGate, COMPARISONS, parseCompare, compareText, comparisonSides, A3C_WORKERS } from '../src/compare/comparisons.js';
import { askOnce } from '../src/run/ask-once.js';

// The validator's rule that ties A3C to one critic step, as the trainer words it.
function check(config) {
  check.calls += 1;
  const errors = config.a3c_workers > 0 && config.critic_updates > 1
    ? { critic_updates: `critic_updates must be 1 when a3c_workers > 0, got ${config.critic_updates}` }
    : {};
  return Promise.resolve({ config: null, errors });
}
check.calls = 0;

const PRESETS = {
  fast: { preset: 'fast', seed: 0, lr: 0.001, critic_updates: 1, a3c_workers: 0 },
  'entropy-collapse': { preset: 'entropy-collapse', seed: 0, lr: 0.01, critic_updates: 1, a3c_workers: 0 },
  'entropy-collapse-fixed': { preset: 'entropy-collapse-fixed', seed: 0, lr: 0.002, critic_updates: 1, a3c_workers: 0 },
};
const NOTES = new Map([
  ['fast', { name: 'fast', remedy_preset: null }],
  ['entropy-collapse', { name: 'entropy-collapse', remedy_preset: 'entropy-collapse-fixed' }],
  ['entropy-collapse-fixed', { name: 'entropy-collapse-fixed', remedy_preset: null }],
]);
const CONTEXT = { presets: PRESETS, notes: NOTES };

test('compare text: a number is A3C with that many workers, the names are the choices, a wrong one says what is accepted', () => {
  assert.deepEqual(parseCompare('4', 64), { value: { name: 'a3c', workers: 4 } });
  assert.deepEqual(parseCompare(' 12 ', 64), { value: { name: 'a3c', workers: 12 } });
  assert.deepEqual(parseCompare('a3c', 64), { value: { name: 'a3c', workers: A3C_WORKERS } });
  assert.deepEqual(parseCompare('remedy', 64), { value: { name: 'remedy' } });
  for (const none of ['', '0', 'none', ' ']) assert.deepEqual(parseCompare(none, 64), { value: null });
  for (const wrong of ['nosuch', '65', '-1', '2.5', 'A3C']) {
    const { error } = parseCompare(wrong, 64);
    assert.match(error, /^compare: expected one of "a3c", "remedy", "reinforce" .*from 1 to 64.*got "/, wrong);
    assert.ok(error.endsWith(`got "${wrong}"`), error);
  }
  // Every choice named in the message is one the parser takes.
  for (const { name } of COMPARISONS) assert.ok(parseCompare(name, 64).value, name);
});

test('compare text round-trips: A3C as its number of workers, as old links say it', () => {
  assert.equal(compareText({ name: 'a3c', workers: 3 }), '3');
  assert.equal(compareText({ name: 'remedy' }), 'remedy');
  assert.equal(compareText(null), null);
  for (const text of ['3', 'remedy']) assert.equal(compareText(parseCompare(text, 64).value), text);
});

test('A2C against A3C: the current settings first; an A3C run against plain A2C', () => {
  const { sides } = comparisonSides({ name: 'a3c', workers: 3 }, PRESETS.fast, CONTEXT);
  assert.deepEqual(sides.map((s) => s.label), ['A2C', 'A3C, 3 workers']);
  assert.equal(sides[0].settings, PRESETS.fast);
  assert.deepEqual(sides[1].settings, { ...PRESETS.fast, a3c_workers: 3 });
  const a3c = { ...PRESETS.fast, a3c_workers: 2 };
  const swapped = comparisonSides({ name: 'a3c', workers: 3 }, a3c, CONTEXT).sides;
  assert.deepEqual(swapped.map((s) => s.label), ['A3C, 2 workers', 'A2C']);
  assert.equal(swapped[1].settings.a3c_workers, 0);
});

test('the preset against its remedy: the remedy at the same seed; a preset without one says which have one', () => {
  const current = { ...PRESETS['entropy-collapse'], seed: 7 };
  const { sides } = comparisonSides({ name: 'remedy' }, current, CONTEXT);
  assert.deepEqual(sides.map((s) => s.label), ['entropy-collapse', 'entropy-collapse-fixed']);
  assert.deepEqual(sides[1].settings, { ...PRESETS['entropy-collapse-fixed'], seed: 7 });
  const edited = comparisonSides({ name: 'remedy' }, { ...current, lr: 0.5 }, CONTEXT).sides;
  assert.equal(edited[0].label, 'entropy-collapse (edited)');
  assert.deepEqual(comparisonSides({ name: 'remedy' }, PRESETS.fast, CONTEXT), { reason: 'fast has no remedy preset (the presets with one: entropy-collapse)' });
});

test('REINFORCE, with baseline, and A2C: the same settings with each advantage, the current one first', () => {
  const current = { ...PRESETS.fast, seed: 3 };
  const { sides } = comparisonSides({ name: 'reinforce' }, current, CONTEXT);
  assert.deepEqual(sides.map((s) => [s.label, s.settings.advantage]), [['A2C', 'gae'], ['REINFORCE', 'mc'], ['REINFORCE with baseline', 'mc_baseline']]);
  for (const { settings } of sides) assert.deepEqual({ ...settings, advantage: undefined }, { ...current, advantage: undefined }, 'nothing else differs');
  const fromMc = comparisonSides({ name: 'reinforce' }, { ...current, advantage: 'mc' }, CONTEXT).sides;
  assert.deepEqual(fromMc.map((s) => s.label), ['REINFORCE', 'REINFORCE with baseline', 'A2C']);
});

test("the validator's reason stops a comparison, and only where it applies", async () => {
  // As the run makes it: the validator asked once per config.
  const gate = new CompareGate(askOnce(check));
  const a3c = { name: 'a3c', workers: 4 };
  assert.equal((await gate.sides(a3c, { preset: 'fast', critic_updates: 1, a3c_workers: 0 }, CONTEXT)).sides.length, 2);
  assert.deepEqual(await gate.sides(a3c, { preset: 'x', critic_updates: 5, a3c_workers: 0 }, CONTEXT), { reason: 'critic_updates must be 1 when a3c_workers > 0, got 5' });
  // The same question twice is asked once.
  const calls = check.calls;
  await gate.sides(a3c, { preset: 'x', critic_updates: 5, a3c_workers: 0 }, CONTEXT);
  assert.equal(check.calls, calls);
  // A reason of the comparison's own comes before any question.
  assert.match((await gate.sides({ name: 'remedy' }, PRESETS.fast, CONTEXT)).reason, /^fast has no remedy/);
  assert.equal(check.calls, calls);
});
