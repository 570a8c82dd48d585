// trainer.lastUpdate() holds what the update computed: recomputing the TD
// errors, GAE per env, the returns, the normalisation and the loss from its
// arrays in plain JavaScript gives the trainer's own numbers. Runs against the
// wasm package in www/pkg (built by `make dist`).
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { initSync, Trainer } from '../pkg/a2c_playground.js';

initSync({ module: readFileSync(new URL('../pkg/a2c_playground_bg.wasm', import.meta.url)) });

function close(got, want, what) {
  assert.ok(Math.abs(got - want) <= 1e-5 * Math.max(1, Math.abs(want)), `${what}: got ${got}, want ${want}`);
}

// Updates, recomputing every batch, until batches with a termination and with
// a time-out have both been checked.
function checkUntilBoth(trainer, maxSteps) {
  const config = trainer.config();
  let terminated = false;
  let truncated = false;
  while (!(terminated && truncated)) {
    assert.ok(trainer.metrics().global_step < maxSteps, `no time-out and termination within ${maxSteps} steps`);
    trainer.update();
    const u = trainer.lastUpdate();
    checkShapes(u);
    recompute(u, config, trainer.metrics().entropy_coef);
    assert.deepEqual(u.value_step_losses, []);
    assert.equal(u.gamma, config.gamma);
    terminated ||= u.terminated.includes(1);
    truncated ||= u.truncated.includes(1);
  }
}

// GAE in float32 arithmetic as the trainer does it (Math.fround after every
// operation): with values in the hundreds, δ = r + γ·V' − V cancels, and
// float64 would differ from float32 by more than the tolerance.
function recompute(u, config, entropyCoef) {
  const f = Math.fround;
  const n = u.n_steps * u.n_envs;
  const gamma = f(u.gamma);
  const gammaLambda = f(gamma * f(u.gae_lambda));
  const adv = new Float32Array(n);
  for (let i = n - 1; i >= 0; i--) {
    const noBootstrap = u.terminated[i] === 1 || (u.truncated[i] === 1 && !config.bootstrap_truncated);
    const delta = noBootstrap ? f(u.rewards[i] - u.values[i]) : f(f(u.rewards[i] + f(gamma * u.next_values[i])) - u.values[i]);
    close(u.deltas[i], delta, `deltas[${i}]`);
    const done = u.terminated[i] === 1 || u.truncated[i] === 1;
    const next = done || i + u.n_envs >= n ? 0 : adv[i + u.n_envs];
    adv[i] = f(delta + f(gammaLambda * next));
    close(u.advantages[i], adv[i], `advantages[${i}]`);
    close(u.returns[i], f(adv[i] + u.values[i]), `returns[${i}]`);
  }
  const a = Array.from(u.advantages);
  const mean = a.reduce((s, x) => s + x, 0) / n;
  const std = Math.sqrt(a.reduce((s, x) => s + (x - mean) ** 2, 0) / (n - 1));
  a.forEach((x, i) => {
    const want = config.normalize_advantage ? (x - mean) / (std + 1e-8) : x;
    close(u.normalized_advantages[i], want, `normalized_advantages[${i}]`);
  });
  const meanOf = (f) => { let s = 0; for (let i = 0; i < n; i++) s += f(i); return s / n; };
  const policyLoss = -meanOf((i) => u.normalized_advantages[i] * u.log_probs[i]);
  const valueLoss = meanOf((i) => (u.values[i] - u.returns[i]) ** 2);
  const entropy = meanOf((i) => u.entropies[i]);
  const L = u.losses;
  close(L.policy_loss, policyLoss, 'policy_loss');
  close(L.value_loss, valueLoss, 'value_loss');
  close(L.entropy, entropy, 'entropy');
  close(L.value_term, config.value_coef * valueLoss, 'value_term');
  close(L.entropy_term, -entropyCoef * entropy, 'entropy_term');
  close(L.total_loss, policyLoss + config.value_coef * valueLoss - entropyCoef * entropy, 'total_loss');
  close(L.clip_coef, Math.min(1, config.max_grad_norm / (L.grad_norm + 1e-6)), 'clip_coef');
}

function checkShapes(u) {
  const n = u.n_steps * u.n_envs;
  for (const key of ['actions', 'rewards', 'terminated', 'truncated', 'values', 'next_values', 'deltas',
    'advantages', 'normalized_advantages', 'returns', 'log_probs', 'entropies']) {
    assert.ok(u[key] instanceof Float32Array, key);
    assert.equal(u[key].length, n, key);
  }
  assert.equal(u.obs.length, 4 * n);
  assert.equal(u.episode_lengths, null);
  assert.ok(u.log_probs.every((x) => x <= 0));
  assert.ok(u.entropies.every((h) => h >= 0 && h <= Math.LN2 + 1e-6));
  // Within an episode, V(s_{t+1}) is the next step's V(s_t).
  for (let i = 0; i + u.n_envs < n; i++) {
    if (!u.terminated[i] && !u.truncated[i]) assert.equal(u.next_values[i], u.values[i + u.n_envs], `next_values[${i}]`);
  }
}

const CASES = [
  { name: 'fast', config: { preset: 'fast', seed: 1 } },
  { name: 'fast, time-outs not bootstrapped', config: { preset: 'fast', seed: 2, bootstrap_truncated: false } },
  { name: 'sb3', config: { preset: 'sb3', seed: 1 } },
  { name: 'seed', config: { preset: 'seed', seed: 0 } },
];

for (const c of CASES) {
  test(`lastUpdate() recomputes in JavaScript: ${c.name}`, () => {
    const trainer = new Trainer(c.config);
    assert.equal(trainer.lastUpdate(), null);
    checkUntilBoth(trainer, 200_000);
  });
}

// Whole episodes (the mc modes): each env's episode in turn, G_t summed back
// from its end in float32, Â_t = G_t − V(s_t), the critic's target G_t.
function recomputeEpisodes(u, config) {
  const f = Math.fround;
  assert.equal(u.n_steps, null);
  assert.ok(u.episode_lengths instanceof Uint32Array);
  assert.equal(u.episode_lengths.length, u.n_envs);
  const n = u.episode_lengths.reduce((s, len) => s + len, 0);
  assert.equal(u.rewards.length, n);
  assert.equal(u.obs.length, 4 * n);
  const gamma = f(u.gamma);
  let end = 0;
  for (const len of u.episode_lengths) {
    const start = end;
    end += len;
    // Every episode ends at its last step, and only there.
    for (let i = start; i < end; i++) assert.equal(u.terminated[i] + u.truncated[i] > 0, i === end - 1, `episode end at ${i}`);
    let g = 0;
    for (let i = end - 1; i >= start; i--) {
      g = f(u.rewards[i] + f(gamma * g));
      close(u.returns[i], g, `returns[${i}]`);
      close(u.advantages[i], config.advantage === 'mc' ? g : f(g - u.values[i]), `advantages[${i}]`);
    }
  }
  const meanOf = (fn) => { let s = 0; for (let i = 0; i < n; i++) s += fn(i); return s / n; };
  close(u.losses.policy_loss, -meanOf((i) => u.normalized_advantages[i] * u.log_probs[i]), 'policy_loss');
  close(u.losses.value_loss, meanOf((i) => (u.values[i] - u.returns[i]) ** 2), 'value_loss');
}

for (const advantage of ['mc_baseline', 'mc']) {
  test(`lastUpdate() recomputes in JavaScript: whole episodes, advantage ${advantage}`, () => {
    const trainer = new Trainer({ preset: 'reinforce', advantage, seed: 4 });
    const config = trainer.config();
    for (let k = 0; k < 3; k++) {
      trainer.update();
      recomputeEpisodes(trainer.lastUpdate(), config);
    }
    assert.equal(trainer.lastUpdate().value_step_losses.length, advantage === 'mc' ? 0 : config.critic_updates);
  });
}

test('lastUpdate() is null after updateFromBatch and reset, and lists each critic step', () => {
  const trainer = new Trainer({ preset: 'critic-too-slow-fixed', seed: 3 });
  trainer.update();
  const u = trainer.lastUpdate();
  assert.equal(u.value_step_losses.length, 5);
  assert.equal(u.value_step_losses[0], u.losses.value_loss);
  trainer.updateFromBatch({ obs: [0, 0, 0, 0], actions: [1], advantages: [1], returns: [1] });
  assert.equal(trainer.lastUpdate(), null);
  trainer.update();
  assert.notEqual(trainer.lastUpdate(), null);
  trainer.reset();
  assert.equal(trainer.lastUpdate(), null);
});

test('lastUpdate() with A3C describes the batch whose gradient was applied last', () => {
  const trainer = new Trainer({ preset: 'sb3', seed: 2, a3c_workers: 2 });
  for (let k = 0; k < 3; k++) trainer.update();
  const u = trainer.lastUpdate();
  const m = trainer.metrics();
  assert.equal(u.losses.total_loss, m.total_loss);
  assert.equal(u.losses.grad_norm, m.grad_norm);
});

test('stateMap() gives V and π(right) over the grid, and rejects a bad spec by field', () => {
  const trainer = new Trainer({ preset: 'fast', seed: 1 });
  const map = trainer.stateMap({ size: 3 });
  assert.equal(map.plane, 'theta');
  assert.equal(map.size, 3);
  assert.equal(map.value.length, 9);
  assert.ok(Math.abs(map.x_range[1] - 12 * Math.PI / 180) < 1e-12);
  assert.deepEqual(map.y_range, [-2, 2]);
  // Row 0 is the low end of θ̇, column 2 the high end of θ: one forward pass of that state.
  const one = trainer.forward([0, 0, map.x_range[1], map.y_range[0]]);
  assert.equal(map.value[2], one.values[0]);
  assert.equal(map.p_right[2], one.probs[1]);
  const x = trainer.stateMap({ plane: 'x', fixed: [0.05, 0], size: 2 });
  assert.deepEqual(x.x_range, [-2.4, 2.4]);
  assert.equal(x.value[3], trainer.forward([2.4, 2, 0.05, 0]).values[0]);
  for (const [spec, field] of [[{ plane: 'y' }, 'plane'], [{ fixed: [1] }, 'fixed'], [{ size: 1 }, 'size'],
    [{ size: 129 }, 'size'], [{ size: 2.5 }, 'size'], [{ sizes: 3 }, 'sizes'], ['theta', 'spec']]) {
    assert.throws(() => trainer.stateMap(spec), (e) => e instanceof Error && e.message.includes(field), JSON.stringify(spec));
  }
  assert.equal(trainer.stateMap().size, 64);
});
