import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CLAIMS } from '../src/figure/claims.js';
import { EXPLAIN, DIFFERENCES } from '../src/figure/explain.js';

// Numbers that define the task, or quote the tutorial, rather than measure this playground.
const DEFINITIONS = new Map([
  [500, "CartPole-v1's time limit"],
  [475, "CartPole-v1's solved threshold"],
  [100, "the solve test's window and the clip record's length"],
  [50, 'real time: env steps per second'],
  [0.02, "CartPole's τ, in seconds"],
  [0.69, 'ln 2'],
  [2, 'ln 2'],
  [1, 'a bound (explained variance, cosine, probability)'],
  [0, 'zero'],
  [1e5, "the tutorial's promise: about 500 within 100,000–200,000 steps"],
  [2e5, "the tutorial's promise"],
  [4, 'the parts of a batch pg_variance compares'],
  [0.01, "the policy head's orthogonal gain, the tutorial's"],
]);

// Every number in `text` (45,384, 0.83, 2.5e-3), but not the digits of a name (c1, L_π).
function numbers(text) {
  return [...text.matchAll(/(?<![\p{L}\p{N}_])\d{1,3}(?:,\d{3})+(?!\d)|(?<![\p{L}\p{N}_])\d+(?:\.\d+)?(?:e-?\d+)?/gu)].map((m) => Number(m[0].replaceAll(',', '')));
}

test('the numbers finder reads the ways texts write numbers', () => {
  assert.deepEqual(numbers('c1 0.25, 45,384 steps, lr 2.5e-3, 64×64 tanh, seeds 0–9, L_π, 1,2'), [0.25, 45384, 2.5e-3, 64, 64, 0, 9, 1, 2]);
});

test('every number in the explanations and the differences is a claim of make bench or a definition', () => {
  const citable = new Set([...Object.values(CLAIMS).map((t) => Number(t.replaceAll(',', ''))), ...DEFINITIONS.keys()]);
  const texts = [...Object.entries(EXPLAIN), ...DIFFERENCES.flatMap((d, i) => [[`difference ${i} title`, d.title], [`difference ${i}`, d.text]])];
  const bad = texts.flatMap(([where, text]) => numbers(text).filter((n) => !citable.has(n)).map((n) => `${where}: ${n}`));
  assert.deepEqual(bad, []);
});
