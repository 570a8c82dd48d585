import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PolicyPlayer, POKE_THETA_DOT } from '../src/worker/policy.js';
import { TRACE, FLAG_TERMINATED, FLAG_TRUNCATED } from '../src/worker/protocol.js';

// A toy pole: as in CartPole, pushing the cart right swings the pole left
// (theta_dot down by 0.1) and left swings it right; it falls past ±0.2 rad.
class ToyPole {
  constructor() { this.s = [0, 0, 0, 0]; this.resets = 0; }
  reset() { this.resets += 1; this.s = [0, 0, 0.01, 0]; return Float32Array.from(this.s); }
  step(a) {
    this.s[3] += a === 1 ? -0.1 : 0.1;
    this.s[2] += 0.02 * this.s[3];
    return { obs: Float32Array.from(this.s), reward: 1, terminated: Math.abs(this.s[2]) > 0.2, truncated: false };
  }
  state() { return Float64Array.from(this.s); }
  setState(s) { this.s = Array.from(s); }
}

// CartPole-v1's time limit, as the trainer's maxEpisodeSteps() gives it.
const MAX_STEPS = 500;

// Pushes the way the pole leans (which balances the toy), and says V = 7.
const balancer = (obs) => ({ probs: obs[2] + 0.5 * obs[3] > 0 ? [0.2, 0.8] : [0.8, 0.2], values: [7] });

test('watch: the greedy agent acts, each step is one trace row of s_t, π(s_t) and V(s_t)', () => {
  const p = new PolicyPlayer({ env: new ToyPole(), agentEnv: new ToyPole(), forward: balancer, maxSteps: MAX_STEPS });
  p.start('watch', true);
  const { row, ended } = p.step();
  assert.equal(ended, null);
  assert.ok(Math.abs(row[TRACE.theta] - 0.01) < 1e-7, 'the row holds the state the action was chosen in');
  assert.ok(Math.abs(row[TRACE.p_right] - 0.8) < 1e-7);
  assert.equal(row[TRACE.value], 7);
  assert.equal(row[TRACE.ret], 1);
  assert.equal(row[TRACE.episode], 1);
  // The balancer never lets the toy fall: the episode ends at the time limit.
  let last;
  for (let t = 1; t < MAX_STEPS; t++) last = p.step();
  assert.equal(last.row[TRACE.flag], FLAG_TRUNCATED);
  assert.deepEqual(last.ended, { episode: 1, ret: MAX_STEPS, fell: false, agentRet: null });
  assert.equal(p.step().row[TRACE.episode], 2);
});

test('sampled: an action is drawn from π through random()', () => {
  const pushes = (u) => {
    const env = new ToyPole();
    const step = env.step.bind(env);
    const taken = [];
    env.step = (a) => { taken.push(a); return step(a); };
    const p = new PolicyPlayer({ env, agentEnv: new ToyPole(), forward: () => ({ probs: [0.3, 0.7], values: [0] }), maxSteps: MAX_STEPS, random: () => u });
    p.start('watch', false);
    p.step();
    return taken;
  };
  assert.deepEqual(pushes(0.69), [1]);
  assert.deepEqual(pushes(0.71), [0]);
});

test('play: the held key pushes, none held alternates, and the agent plays your start', () => {
  const env = new ToyPole();
  const p = new PolicyPlayer({ env, agentEnv: new ToyPole(), forward: balancer, maxSteps: MAX_STEPS });
  p.start('play');
  p.setKey(1);
  let result;
  do result = p.step(); while (!result.ended);
  // Always pushing right tips the toy over after a few steps.
  assert.equal(result.row[TRACE.flag], FLAG_TERMINATED);
  assert.equal(result.ended.fell, true);
  assert.ok(result.ended.ret < 20, `fell after ${result.ended.ret}`);
  assert.equal(result.ended.agentRet, MAX_STEPS, 'the agent balances from the same start');
  p.setKey(null);
  const before = env.s[3];
  p.step();
  p.step();
  assert.ok(Math.abs(env.s[3] - before) < 1e-12, 'left then right: no net push');
});

test('a poke changes theta_dot, and the next row starts from the poked state', () => {
  const env = new ToyPole();
  const p = new PolicyPlayer({ env, agentEnv: new ToyPole(), forward: balancer, maxSteps: MAX_STEPS });
  p.start('watch');
  p.step();
  const before = env.s[3];
  p.poke(-1);
  assert.ok(Math.abs(env.s[3] - (before - POKE_THETA_DOT)) < 1e-12);
  const { row } = p.step();
  assert.ok(Math.abs(row[TRACE.theta_dot] - (before - POKE_THETA_DOT)) < 1e-6);
  assert.throws(() => p.start('dance'), /policy mode must be one of "watch", "play", got "dance"/);
});
