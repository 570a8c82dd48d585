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
// The worker's companion request, stubbed by the answers the session gives
// (tests/all/js_api.rs checks the rule itself): each question these tests
// ask, keyed as JSON, with the companion's config or why there is none.
const A3C_FAST = { ...PRESETS.fast, a3c_workers: 3 };
const ANSWERS = new Map([
  [{ config: PRESETS.fast, workers: 3 }, { config: A3C_FAST }],
  [{ config: { ...PRESETS.fast, a3c_workers: 2 }, workers: 3 }, { config: PRESETS.fast }],
  [{ config: { preset: 'fast', critic_updates: 1, a3c_workers: 0 }, workers: 4 }, { config: { preset: 'fast', critic_updates: 1, a3c_workers: 4 } }],
  [{ config: { preset: 'x', critic_updates: 5, a3c_workers: 0 }, workers: 4 }, { reason: 'critic_updates must be 1 when a3c_workers > 0, got 5' }],
].map(([question, answer]) => [JSON.stringify(question), answer]));
async function companion(question) {
  companion.calls += 1;
  const answer = ANSWERS.get(JSON.stringify(question));
  if (answer === undefined) throw new Error(`no stubbed answer to ${JSON.stringify(question)}`);
  return answer;
}
companion.calls = 0;
const CONTEXT = { presets: PRESETS, notes: NOTES, companion };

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

test("A2C against A3C: the current settings first, then the session's companion; an A3C run against plain A2C", async () => {
  const { sides } = await comparisonSides({ name: 'a3c', workers: 3 }, PRESETS.fast, CONTEXT);
  assert.deepEqual(sides.map((s) => s.label), ['A2C', 'A3C, 3 workers']);
  assert.equal(sides[0].settings, PRESETS.fast);
  assert.equal(sides[1].settings, A3C_FAST, 'the companion as the session answers it');
  const a3c = { ...PRESETS.fast, a3c_workers: 2 };
  const swapped = (await comparisonSides({ name: 'a3c', workers: 3 }, a3c, CONTEXT)).sides;
  assert.deepEqual(swapped.map((s) => s.label), ['A3C, 2 workers', 'A2C']);
  assert.equal(swapped[1].settings, PRESETS.fast);
  // A companion the session refuses is the comparison's reason.
  const refused = await comparisonSides({ name: 'a3c', workers: 4 }, { preset: 'x', critic_updates: 5, a3c_workers: 0 }, CONTEXT);
  assert.deepEqual(refused, { reason: 'critic_updates must be 1 when a3c_workers > 0, got 5' });
});

test('the preset against its remedy: the remedy at the same seed; a preset without one says which have one', async () => {
  const current = { ...PRESETS['entropy-collapse'], seed: 7 };
  const { sides } = await comparisonSides({ name: 'remedy' }, current, CONTEXT);
  assert.deepEqual(sides.map((s) => s.label), ['entropy-collapse', 'entropy-collapse-fixed']);
  assert.deepEqual(sides[1].settings, { ...PRESETS['entropy-collapse-fixed'], seed: 7 });
  const edited = (await comparisonSides({ name: 'remedy' }, { ...current, lr: 0.5 }, CONTEXT)).sides;
  assert.equal(edited[0].label, 'entropy-collapse (edited)');
  assert.deepEqual(await comparisonSides({ name: 'remedy' }, PRESETS.fast, CONTEXT), { reason: 'fast has no remedy preset (the presets with one: entropy-collapse)' });
});

test('REINFORCE, with baseline, and A2C: the same settings with each advantage, the current one first', async () => {
  const current = { ...PRESETS.fast, seed: 3 };
  const { sides } = await comparisonSides({ name: 'reinforce' }, current, CONTEXT);
  assert.deepEqual(sides.map((s) => [s.label, s.settings.advantage]), [['A2C', 'gae'], ['REINFORCE', 'mc'], ['REINFORCE with baseline', 'mc_baseline']]);
  for (const { settings } of sides) assert.deepEqual({ ...settings, advantage: undefined }, { ...current, advantage: undefined }, 'nothing else differs');
  const fromMc = (await comparisonSides({ name: 'reinforce' }, { ...current, advantage: 'mc' }, CONTEXT)).sides;
  assert.deepEqual(fromMc.map((s) => s.label), ['REINFORCE', 'REINFORCE with baseline', 'A2C']);
});

test("the validator's reason stops a comparison, and only where it applies", async () => {
  // As the run makes it: the validator and the companion asked once per question.
  const { presets, notes } = CONTEXT;
  const gate = new CompareGate(askOnce(check), askOnce(companion));
  const a3c = { name: 'a3c', workers: 4 };
  assert.equal((await gate.sides(a3c, { preset: 'fast', critic_updates: 1, a3c_workers: 0 }, { presets, notes })).sides.length, 2);
  // The session's refusal of the companion: the same words the validator gives.
  assert.deepEqual(await gate.sides(a3c, { preset: 'x', critic_updates: 5, a3c_workers: 0 }, { presets, notes }), { reason: 'critic_updates must be 1 when a3c_workers > 0, got 5' });
  // A valid side the validator refuses is the reason, by its label.
  const odd = new CompareGate(check, async () => ({ config: { preset: 'x', critic_updates: 5, a3c_workers: 4 } }));
  assert.deepEqual(await odd.sides(a3c, PRESETS.fast, { presets, notes }), { reason: 'A3C, 4 workers: critic_updates must be 1 when a3c_workers > 0, got 5' });
  // Several refused: the first, and how many more.
  const reinforce = await gate.sides({ name: 'reinforce' }, { preset: 'x', critic_updates: 5, a3c_workers: 4 }, { presets, notes });
  assert.deepEqual(reinforce, { reason: 'A2C (and 2 more of its sides): critic_updates must be 1 when a3c_workers > 0, got 5' });
  // A request that fails (the worker stopped) says so, as the validator's does.
  const stopped = new CompareGate(check, async () => {
    throw new Error('companion: the trainer is not running (stopped)');
  });
  assert.deepEqual(await stopped.sides(a3c, PRESETS.fast, { presets, notes }), { reason: 'companion: the trainer is not running (stopped)' });
  // The same question twice is asked once.
  const calls = [check.calls, companion.calls];
  await gate.sides(a3c, { preset: 'fast', critic_updates: 1, a3c_workers: 0 }, { presets, notes });
  await gate.sides(a3c, { preset: 'x', critic_updates: 5, a3c_workers: 0 }, { presets, notes });
  assert.deepEqual([check.calls, companion.calls], calls);
  // A reason of the comparison's own comes before any question.
  assert.match((await gate.sides({ name: 'remedy' }, PRESETS.fast, { presets, notes })).reason, /^fast has no remedy/);
  assert.deepEqual([check.calls, companion.calls], calls);
});
