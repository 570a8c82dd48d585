import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CompareGate } from '../src/lib/compare.js';

// The validator's rule that ties A3C to one critic step, as the trainer words it.
function check(config) {
  check.calls += 1;
  const errors = config.a3c_workers > 0 && config.critic_updates > 1
    ? { critic_updates: `critic_updates must be 1 when a3c_workers > 0, got ${config.critic_updates}` }
    : {};
  return Promise.resolve({ config: null, errors });
}
check.calls = 0;

test("the validator's reason stops a comparison, and only where it applies", async () => {
  const gate = new CompareGate(check);
  assert.equal(await gate.reason({ preset: 'fast', critic_updates: 1, a3c_workers: 0 }, 4), null);
  assert.equal(await gate.reason({ preset: 'x', critic_updates: 5, a3c_workers: 0 }, 4), 'critic_updates must be 1 when a3c_workers > 0, got 5');
  // An A3C run is compared with A2C: nothing to ask.
  const calls = check.calls;
  assert.equal(await gate.reason({ critic_updates: 1, a3c_workers: 3 }, 4), null);
  assert.equal(check.calls, calls);
  // The same question twice is asked once.
  await gate.reason({ preset: 'x', critic_updates: 5, a3c_workers: 0 }, 2);
  await gate.reason({ preset: 'x', critic_updates: 5, a3c_workers: 0 }, 2);
  assert.equal(check.calls, calls + 1);
});
