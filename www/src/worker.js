// The training worker: owns the wasm Trainer, so the page's main thread only
// draws. It answers at most one 'pull' (sent once per animation frame) with
// one 'batch' of everything new, so messages never outnumber frames.
//
// Messages in (from the element):
//   {type: 'start', config, then}      first run, once wasm has loaded
//   {type: 'reset', config, then}      new Trainer with this config (rejected if
//                                      invalid); then: 'play' | 'step' | null
//   {type: 'play'} | {type: 'pause'} | {type: 'step'}   (step = pause + one update)
//   {type: 'speed', speed}             "1" | "10" | "100" | "max"
//   {type: 'pull'}                     the page is ready for the next batch
//   {type: 'validate', id, config}     check form values without touching the run
//   {type: 'randomSeed', id}
// Messages out:
//   {type: 'loaded', fields, presets}  configFields() and presetConfig() of each preset
//   {type: 'reset', config, metrics}   a fresh run is in place (config = trainer.config())
//   {type: 'rejected', message}        a reset's config was invalid; the old run is untouched
//   {type: 'running', running}         play state changed
//   {type: 'validated', id, errors, config}   errors: {field | "": message}
//   {type: 'seed', id, seed}
//   {type: 'batch', ...}               see lib/batch.js
//   {type: 'error', message}           wasm failed to load or trapped; training stopped

import init, { Trainer, configFields, presetConfig, validateConfig, randomSeed } from '../pkg/a2c_playground.js';
import { Batcher } from './lib/batch.js';
import { Pacer } from './lib/pace.js';
import { scatterRows, episodeRewards } from './lib/returns.js';
import { RollingMean } from './lib/stats.js';
import { fieldNamedIn, normalizeField } from './lib/fields.js';
import { speedRate, PRESETS, TRACE_WIDTH, TRACE_FROM_TRAINER, TRACE } from './lib/protocol.js';

// Updates run in slices this long before the worker yields to read messages
// (a pause must take effect promptly) and to post a batch.
const SLICE_MS = 10;
// Window over which steps per second are measured.
const SPS_WINDOW_MS = 250;
const LEARNER_METRICS = ['policy_loss', 'value_loss', 'entropy', 'grad_norm', 'total_loss', 'global_step', 'updates', 'episodes', 'mean_reward', 'mean_length', 'fps'];

const batcher = new Batcher();
const mean100 = new RollingMean(100);
let trainer = null;
let fieldNames = [];
let running = false;
let pullPending = false;
let pacer = new Pacer(speedRate('1'));
let timer = null;
let run = freshRunState();

function freshRunState() {
  return {
    episodesSeen: 0,
    env0Episode: 1,
    env0Return: 0,
    gamma: trainer ? trainer.config().gamma : 0.99,
    nSteps: trainer ? trainer.config().n_steps : 1,
    globalStep: 0,
    // NaN until a whole window has been measured: a gap, not a false zero.
    sps: { t: 0, steps: 0, value: NaN },
  };
}

// A zero-delay wake-up that, unlike setTimeout(0), is not clamped to 4 ms.
const wake = new MessageChannel();
wake.port1.onmessage = tick;

const queue = [];
let loaded = false;

self.onmessage = (event) => {
  if (loaded) handleOrReport(event.data);
  else queue.push(event.data);
};

function handleOrReport(message) {
  try {
    handle(message);
  } catch (error) {
    fail(`The worker could not handle "${message.type}"`, error);
  }
}

function post(message, transfer = []) {
  self.postMessage(message, transfer);
}

function fail(prefix, error) {
  running = false;
  clearTimeout(timer);
  const detail = error && error.message ? error.message : String(error);
  post({ type: 'error', message: `${prefix}: ${detail}` });
}

async function load() {
  try {
    await init();
    const fields = configFields().map(normalizeField);
    fieldNames = fields.map((f) => f.name);
    const presets = Object.fromEntries(PRESETS.map((p) => [p, presetConfig(p)]));
    post({ type: 'loaded', fields, presets });
  } catch (error) {
    fail('The training code (WebAssembly) could not be loaded', error);
    return;
  }
  loaded = true;
  for (const message of queue.splice(0)) handleOrReport(message);
}

function handle(message) {
  switch (message.type) {
    case 'start':
    case 'reset':
      if (reset(message.config) && message.then) handle({ type: message.then });
      break;
    case 'play':
      setRunning(trainer !== null);
      break;
    case 'pause':
      setRunning(false);
      break;
    case 'step':
      setRunning(false);
      if (trainer) guarded(runUpdate);
      flush();
      break;
    case 'speed':
      pacer = new Pacer(speedRate(message.speed));
      pacer.restart(performance.now());
      schedule();
      break;
    case 'pull':
      pullPending = true;
      flush();
      break;
    case 'validate':
      post({ type: 'validated', id: message.id, ...validate(message.config) });
      break;
    case 'randomSeed':
      post({ type: 'seed', id: message.id, seed: randomSeed() });
      break;
    default:
      post({ type: 'error', message: `worker: unknown message type "${message.type}"` });
  }
}

// Errors per field: each field is checked alone on its preset (so every
// wrong field is reported at once), then the whole config for rules that
// tie fields together.
function validate(config) {
  const errors = {};
  const base = config.preset === undefined ? {} : { preset: config.preset };
  for (const name of Object.keys(config)) {
    if (name === 'preset') continue;
    try {
      validateConfig({ ...base, [name]: config[name] });
    } catch (error) {
      errors[name] = error.message;
    }
  }
  if (Object.keys(errors).length > 0) return { errors, config: null };
  try {
    return { errors, config: validateConfig(config) };
  } catch (error) {
    errors[fieldNamedIn(error.message, fieldNames) ?? ''] = error.message;
    return { errors, config: null };
  }
}

// Returns whether the new run is in place.
function reset(config) {
  let fresh;
  try {
    fresh = new Trainer(config);
  } catch (error) {
    if (error instanceof WebAssembly.RuntimeError) fail('The trainer crashed while starting', error);
    else post({ type: 'rejected', message: error.message });
    return false;
  }
  setRunning(false);
  if (trainer) trainer.free();
  trainer = fresh;
  batcher.clear();
  mean100.clear();
  run = freshRunState();
  post({ type: 'reset', config: trainer.config(), metrics: plain(trainer.metrics()) });
  return true;
}

function setRunning(on) {
  if (on === running) return;
  running = on;
  post({ type: 'running', running });
  if (running) {
    pacer.restart(performance.now());
    // A pause is not counted: the window starts again when training does.
    run.sps = { t: performance.now(), steps: run.globalStep, value: NaN };
    schedule();
  } else {
    clearTimeout(timer);
  }
}

function schedule() {
  clearTimeout(timer);
  if (!running) return;
  const wait = pacer.wait(performance.now());
  if (wait <= 0) wake.port2.postMessage(null);
  else timer = setTimeout(tick, wait);
}

function tick() {
  if (!running) return;
  const start = performance.now();
  let due = pacer.due(start, run.nSteps);
  while (due > 0 && running && performance.now() - start < SLICE_MS) {
    if (!guarded(runUpdate)) return;
    pacer.consume(run.nSteps);
    due -= 1;
  }
  flush();
  schedule();
}

// Runs fn; a throw from wasm stops training and is reported. Returns success.
function guarded(fn) {
  try {
    fn();
    return true;
  } catch (error) {
    trainer = null;
    fail('Training stopped because the trainer crashed (press Reset to start again)', error);
    return false;
  }
}

function runUpdate() {
  const metrics = plain(trainer.update());
  recordTrace(trainer.env0Trace());
  recordEpisodes(metrics);
  batcher.addMetrics(metrics, measureSps(metrics.global_step));
}

function recordTrace(trace) {
  const steps = trace.length / TRACE_FROM_TRAINER;
  const rows = new Float32Array(steps * TRACE_WIDTH);
  for (let t = 0; t < steps; t++) {
    rows.set(trace.subarray(t * TRACE_FROM_TRAINER, (t + 1) * TRACE_FROM_TRAINER), t * TRACE_WIDTH);
    // CartPole pays 1 for every step, the last one included.
    run.env0Return += 1;
    rows[t * TRACE_WIDTH + TRACE.episode] = run.env0Episode;
    rows[t * TRACE_WIDTH + TRACE.ret] = run.env0Return;
    if (trace[t * TRACE_FROM_TRAINER + TRACE.flag] !== 0) {
      run.env0Episode += 1;
      run.env0Return = 0;
    }
  }
  batcher.addTrace(rows);
}

function recordEpisodes(metrics) {
  const taken = trainer.takeEpisodes();
  const finished = metrics.episodes - run.episodesSeen;
  if (finished <= 0) return;
  let rewards = episodeRewards(taken);
  // takeEpisodes keeps at most 64 episodes between calls; should more finish
  // in one update, the rewards come from the full list instead.
  if (rewards.length !== finished) rewards = Float64Array.from(trainer.episodeRewards().subarray(run.episodesSeen));
  for (const reward of rewards) batcher.addEpisode(metrics.global_step, reward, mean100.push(reward));
  const firstTaken = metrics.episodes - taken.lengths.length + 1;
  batcher.addScatter(scatterRows(taken, run.gamma, firstTaken));
  run.episodesSeen = metrics.episodes;
}

// Env steps per second of wall-clock training time; a single Step has none.
function measureSps(globalStep) {
  run.globalStep = globalStep;
  if (!running) return NaN;
  const s = run.sps;
  const now = performance.now();
  if (now - s.t >= SPS_WINDOW_MS) {
    s.value = ((globalStep - s.steps) * 1000) / (now - s.t);
    s.t = now;
    s.steps = globalStep;
  }
  return s.value;
}

function flush() {
  if (!pullPending || !batcher.hasData()) return;
  pullPending = false;
  const { message, transfer } = batcher.take();
  post(message, transfer);
}

// The learner's metrics as a plain object, whichever way wasm-bindgen built it.
function plain(metrics) {
  const out = { ...metrics };
  for (const name of LEARNER_METRICS) if (name in metrics) out[name] = metrics[name];
  return out;
}

load();
