// Throughput of full training (rollout + update) in wasm under Node, through
// the JS API the page uses: `new Trainer(config)` and `.train(env_steps)`.
//
//   node bench/wasm_throughput.mjs [--presets seed,sb3,fast] [--seconds 3]
//        [--runs 3] [--warmup 0.5] [--overrides '{"lr": 0.001}']
//
// Needs the Node build: wasm-pack build --release --target nodejs --out-dir target/pkg-node
// (`make bench` makes it). Prints one JSON object on stdout, preset name →
// [{steps, wall, user_cpu}] in seconds, which src/bin/bench.rs tabulates; progress goes to stderr.
import { createRequire } from 'node:module';
import { parseArgs } from 'node:util';
import { performance } from 'node:perf_hooks';

const { values: opts } = parseArgs({
  options: {
    presets: { type: 'string', default: 'seed,sb3,fast' },
    seconds: { type: 'string', default: '3' },
    runs: { type: 'string', default: '3' },
    warmup: { type: 'string', default: '0.5' },
    overrides: { type: 'string', default: '{}' },
  },
});
const seconds = Number(opts.seconds);
const runs = Number(opts.runs);
const warmup = Number(opts.warmup);
const overrides = JSON.parse(opts.overrides);

const require = createRequire(import.meta.url);
const { Trainer } = require('../target/pkg-node/a2c_playground.js');

// user_cpu is Node's whole-process user time, so it includes V8's own
// threads; with training on one thread it is close to the training's.
function timeRun(preset, seed) {
  const trainer = new Trainer({ ...overrides, preset, seed });
  const { n_envs, n_steps } = trainer.config();
  // Updates between clock reads, as natively: the clock stays out of the timing.
  const chunk = n_envs * n_steps * 16;
  const warmEnd = performance.now() + warmup * 1000;
  while (performance.now() < warmEnd) trainer.update();
  const stepsStart = trainer.metrics().global_step;
  const cpuStart = process.cpuUsage();
  const start = performance.now();
  while (performance.now() - start < seconds * 1000) trainer.train(chunk);
  const wall = (performance.now() - start) / 1000;
  const user_cpu = process.cpuUsage(cpuStart).user / 1e6;
  const steps = trainer.metrics().global_step - stepsStart;
  trainer.free();
  return { steps, wall, user_cpu };
}

const results = {};
for (const preset of opts.presets.split(',')) {
  results[preset] = [];
  for (let run = 0; run < runs; run++) {
    const r = timeRun(preset, run);
    results[preset].push(r);
    console.error(`wasm ${preset} run ${run}: ${Math.round(r.steps / r.wall)} steps/s`);
  }
}
console.log(JSON.stringify(results));
