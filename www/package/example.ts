// A typed use of the package, compiled by its test with tsc --noEmit --strict:
// if a declaration goes wrong, this stops compiling.

import 'a2c-playground';
import type { A2cPlaygroundAttributes, Metrics } from 'a2c-playground';
import init, { Trainer, CartPole, Session, configFields, frameLayout, type Config, type Frame, type FrameLayout, type LastUpdate } from 'a2c-playground/core';

// The element: found by its tag, with its metrics, methods and events.
const fig = document.querySelector('a2c-playground');
if (fig) {
  fig.addEventListener('a2c-update', (e) => {
    const m: Metrics = e.detail;
    if (m.mean_reward !== null && m.mean_reward >= 475) console.log(`solved after ${m.global_step} env steps`);
  });
  fig.addEventListener('a2c-error', (e) => console.warn(e.detail.toUpperCase()));
  fig.watch({ greedy: false });
  fig.poke(-1);
  void fig.exportWeights().then((json: string) => json.length);
  const entropy: number | null | undefined = fig.metrics?.entropy;
  console.log(entropy, fig.shareLink);
}

const attributes: A2cPlaygroundAttributes = { preset: 'seed', seed: '3', speed: '10', controls: 'minimal', entropy_coef: '0.05' };
console.log(attributes);
const made = document.createElement('a2c-playground');
made.setAttribute('preset', 'fast');
made.play();

// The core API in a page or a bundler: init() fetches the wasm next to the module.
await init();
const config: Config = new Trainer({ preset: 'fast', seed: 3 }).config();
const trainer = new Trainer({ ...config, entropy_coef: 0.02, gae_lambda: 0.95 });
const metrics: Metrics = trainer.train(2_000);
console.log(metrics.policy_loss, metrics.layer_grad_norms['shared.0']);
const last: LastUpdate | null = trainer.lastUpdate();
if (last) {
  // n_steps is null when the update learned from whole episodes (advantage "mc" or "mc_baseline").
  const samples = last.n_steps === null ? Array.from(last.episode_lengths ?? []).reduce((s, n) => s + n, 0) : last.n_steps * last.n_envs;
  console.log(last.advantages.length === samples, last.losses.clip_coef);
}
const map = trainer.stateMap({ plane: 'x', size: 8 });
console.log(map.value.length, map.x_range[0]);
console.log(configFields().map((f) => `${f.name}: ${f.doc}`));
const step = new CartPole(0).step(1);
console.log(step.reward, step.terminated);

// A run and its A3C companion as the page's worker drives them: a slice of
// updates on a clock, then one frame of what to draw.
const layout: FrameLayout = frameLayout();
const session = new Session({ preset: 'fast', seed: 3 }, 2);
const clock = () => performance.now();
session.restartSpeed(clock());
const env0Steps: number = session.advance(Infinity, 8, clock);
session.addTrace(new Float32Array(layout.trace.length));
const frame: Frame | null = session.frame();
if (frame?.metrics) {
  const sps = frame.metrics[1 + layout.metrics.indexOf('sps')];
  console.log(env0Steps, sps.at(-1), frame.trace.length / layout.trace.length, frame.compareLatest?.[0], frame.scatterEv ?? 'no scatter');
}
const { names, metrics: row, compare } = session.described();
console.log(row[names.indexOf('global_step')], compare?.config.a3c_workers, session.lastUpdate()?.losses.grad_norm);
const trained = session.train(5_000, 50, clock);
console.log(trained.rewards.length === trained.steps.length, Session.fromCheckpoint(session.checkpoint()).env0StepsPerUpdate());

// @ts-expect-error: a misspelt field is refused.
new Trainer({ gae_lamda: 0.9 });
// @ts-expect-error: a companion is a number of A3C workers, not settings.
new Session({ preset: 'fast' }, { a3c_workers: 2 });
// @ts-expect-error: attribute values are checked where the element has a fixed list.
const wrong: A2cPlaygroundAttributes = { controls: 'some' };
console.log(wrong);
