// Drive the learner headlessly from Node with the package `make play` / `make test` build (www/pkg).
// Run: node examples/node.mjs
import { readFileSync } from 'node:fs';
import { initSync, Trainer, CartPole, Network, validateConfig } from '../www/pkg/a2c_playground.js';

initSync({ module: readFileSync(new URL('../www/pkg/a2c_playground_bg.wasm', import.meta.url)) });

// One CartPole, stepped by hand.
const env = new CartPole(0);
const obs = env.reset();
const step = env.step(1);
console.log('obs', Array.from(obs), '-> reward', step.reward, 'terminated', step.terminated);

// A network on its own: π(·|s) and V(s) for a batch of observations (N×4).
const net = new Network({ architecture: 'separate', hidden_dim: 64, activation: 'tanh', seed: 1 });
const { probs, values } = net.forward(new Float32Array([0, 0, 0.05, 0, 0, 0, -0.05, 0]));
console.log('π(left), π(right) of two states', Array.from(probs), 'V', Array.from(values));

// Training: a preset plus overrides; every metric under the tutorial's names.
const trainer = new Trainer({ preset: 'fast', seed: 3 });
const m = trainer.train(20_000);
console.log(`step ${m.global_step}, ${m.episodes} episodes, mean reward ${m.mean_reward?.toFixed(1)}, ` +
  `policy_loss ${m.policy_loss.toFixed(4)}, value_loss ${m.value_loss.toFixed(4)}, entropy ${m.entropy.toFixed(3)}`);

// Bad input throws an Error that names the field.
try {
  validateConfig({ gae_lamda: 0.9 });
} catch (e) {
  console.log('rejected:', e.message);
}

// Keep what you trained: weights as a PyTorch state_dict, or the whole run.
const copy = new Network(networkKeys(trainer.config()));
copy.loadWeights(trainer.weights());
const resumed = Trainer.fromCheckpoint(trainer.checkpoint());
console.log('same policy:', copy.forward(obs).probs[0] === trainer.forward(obs).probs[0],
  '| resumed at step', resumed.metrics().global_step);

function networkKeys(config) {
  const { architecture, hidden_dim, shared_dim, separate_dim, activation, seed } = config;
  return { architecture, hidden_dim, shared_dim, separate_dim, activation, seed };
}
