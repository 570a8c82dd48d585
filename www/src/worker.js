// The training worker: owns the wasm Trainer, so the page's main thread only
// draws. It answers at most one 'pull' (sent once per animation frame) with
// one 'batch' of everything new, so messages never outnumber frames.
//
// Messages in (from the element):
//   {type: 'reset', config, then, compare}   new Trainer with this config (rejected
//                                      if invalid); then: 'play' | 'step' | null;
//                                      compare: a3c_workers of a second run trained
//                                      beside it at equal env steps (null: none)
//   {type: 'play'} | {type: 'pause'} | {type: 'step'}   (step = pause + one update)
//   {type: 'speed', speed}             "1" | "10" | "100" | "max"
//   {type: 'suspend', on}              the element is off screen or its tab hidden:
//                                      nothing runs, whatever play state
//   {type: 'pull'}                     the page is ready for the next batch
//   {type: 'validate', id, config}     check form values without touching the run
//   {type: 'randomSeed'}
//   {type: 'policy', mode, greedy}     mode "watch" | "play" runs the policy in real
//                                      time with no learning; null goes back
//   {type: 'key', action}              0 | 1 | null: the arrow key held in "play"
//   {type: 'poke', direction}          ±1: push the pole (watch or play)
//   {type: 'call', id, method, arg}    a request answered by a 'reply': exportWeights,
//                                      importWeights(text), exportRun, importRun(text),
//                                      metricsCsv, forward(obs), validate(config)
// Messages out:
//   {type: 'loaded', fields, presets, notes, canCheckpoint}
//   {type: 'reset', config, metrics, compare}   a fresh run is in place (config =
//                                      trainer.config(); compare: the second run's, or null)
//   {type: 'rejected', message}        a reset's config was invalid; the old run is untouched
//   {type: 'running', running}         play state changed
//   {type: 'validated', id, errors, config}   errors: {field | "": message}
//   {type: 'seed', seed}
//   {type: 'batch', ...}               see lib/batch.js
//   {type: 'policy', mode, greedy, ended}   policy mode changed or one of its episodes ended
//   {type: 'reply', id, ok, value | message}
//   {type: 'error', message}           wasm failed to load or trapped; training stopped

import init, * as wasm from '../pkg/a2c_playground.js';
import { Batcher } from './lib/batch.js';
import { Pacer } from './lib/pace.js';
import { scatterRows, episodeRewards } from './lib/returns.js';
import { RollingMean } from './lib/stats.js';
import { MetricsLog } from './lib/csv.js';
import { fieldNamedIn, normalizeField } from './lib/fields.js';
import { speedRate, KNOWN_PRESETS, TRACE_WIDTH, TRACE_FROM_TRAINER, TRACE } from './lib/protocol.js';
import { normalizeNote } from './lib/notes.js';
import { PolicyPlayer } from './policy.js';

// Fetched as bytes and instantiated from them, so a server that sends .wasm
// with the wrong MIME type (which breaks instantiateStreaming) still works.
const WASM_URL = new URL('../pkg/a2c_playground_bg.wasm', import.meta.url);
// Updates run in slices this long before the worker yields to read messages
// (a pause must take effect promptly) and to post a batch.
const SLICE_MS = 10;
// Window over which steps per second are measured.
const SPS_WINDOW_MS = 250;
// Watch and play run in real time: CartPole's tau = 0.02 s.
const POLICY_RATE = speedRate('1');

const batcher = new Batcher();
const log = new MetricsLog();
let main = null;
let companion = null;
let fieldNames = [];
let running = false;
let suspended = false;
let pullPending = false;
let pacer = new Pacer(speedRate('1'));
let timer = null;
let policy = null;
const policyPacer = new Pacer(POLICY_RATE);
let policyTimer = null;

// One trainer and what the worker tracks about it between updates.
function track(trainer) {
  const config = trainer.config();
  const metrics = trainer.metrics();
  const mean100 = new RollingMean(100);
  for (const r of trainer.episodeRewards().subarray(-100)) mean100.push(r);
  return {
    trainer,
    config,
    metrics,
    mean100,
    episodesSeen: metrics.episodes,
    env0Episode: 1,
    env0Return: 0,
    // NaN until a whole window has been measured: a gap, not a false zero.
    sps: { t: 0, steps: metrics.global_step, value: NaN },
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
  stopPolicy();
  const detail = error && error.message ? error.message : String(error);
  post({ type: 'error', message: `${prefix}: ${detail}` });
}

async function load() {
  try {
    if (typeof WebAssembly !== 'object') {
      throw new Error('this browser does not run WebAssembly (it is missing or switched off), and the trainer is WebAssembly. A current Chrome, Edge, Firefox or Safari runs it');
    }
    const response = await fetch(WASM_URL);
    if (!response.ok) throw new Error(`${WASM_URL.pathname} answered HTTP ${response.status}`);
    await init({ module_or_path: await response.arrayBuffer() });
    const fields = wasm.configFields().map(normalizeField);
    fieldNames = fields.map((f) => f.name);
    const notes = typeof wasm.presetNotes === 'function' ? wasm.presetNotes().map(normalizeNote) : [];
    const names = [...new Set([...KNOWN_PRESETS, ...notes.flatMap((n) => [n.name, n.remedy_preset]).filter(Boolean)])];
    const presets = {};
    // A name this build of the trainer does not know is left out of the menu.
    for (const name of names) {
      try {
        presets[name] = wasm.presetConfig(name);
      } catch {
        continue;
      }
    }
    const canCheckpoint = typeof wasm.Trainer.fromCheckpoint === 'function' && typeof wasm.Trainer.prototype.checkpoint === 'function';
    post({ type: 'loaded', fields, presets, notes, canCheckpoint });
  } catch (error) {
    fail('The training code (WebAssembly) could not be loaded', explainLoadError(error));
    return;
  }
  loaded = true;
  for (const message of queue.splice(0)) handleOrReport(message);
}

// A page whose Content-Security-Policy forbids compiling wasm gets a
// CompileError whose text is about eval; say what the host must allow.
function explainLoadError(error) {
  if (error instanceof WebAssembly.CompileError && /unsafe-eval|Content Security Policy/i.test(error.message)) {
    return new Error(`this page's Content-Security-Policy does not let WebAssembly run; it needs script-src 'wasm-unsafe-eval' (${error.message})`);
  }
  return error;
}

function handle(message) {
  switch (message.type) {
    case 'reset':
      if (reset(message.config, message.compare) && message.then) handle({ type: message.then });
      break;
    case 'play':
      stopPolicy();
      setRunning(main !== null);
      break;
    case 'pause':
      setRunning(false);
      break;
    case 'step':
      stopPolicy();
      setRunning(false);
      if (main) guarded(runUpdate);
      flush();
      break;
    case 'speed':
      pacer = new Pacer(speedRate(message.speed));
      pacer.restart(performance.now());
      schedule();
      break;
    case 'suspend':
      suspended = message.on;
      if (!suspended) restartClocks();
      schedule();
      schedulePolicy();
      break;
    case 'pull':
      pullPending = true;
      flush();
      break;
    case 'validate':
      post({ type: 'validated', id: message.id, ...validate(message.config) });
      break;
    case 'randomSeed':
      post({ type: 'seed', seed: wasm.randomSeed() });
      break;
    case 'policy':
      if (message.mode === null) stopPolicy();
      else startPolicy(message.mode, message.greedy);
      break;
    case 'key':
      policy?.setKey(message.action);
      break;
    case 'poke':
      if (policy?.mode) policy.poke(message.direction);
      break;
    case 'call':
      answer(message);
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
      wasm.validateConfig({ ...base, [name]: config[name] });
    } catch (error) {
      errors[name] = error.message;
    }
  }
  if (Object.keys(errors).length > 0) return { errors, config: null };
  try {
    return { errors, config: wasm.validateConfig(config) };
  } catch (error) {
    errors[fieldNamedIn(error.message, fieldNames) ?? ''] = error.message;
    return { errors, config: null };
  }
}

// The second run of a comparison: the same settings as A3C with `workers`
// workers, or as plain A2C when the main run is itself A3C.
function companionConfig(config, workers) {
  return { ...config, a3c_workers: (config.a3c_workers ?? 0) > 0 ? 0 : workers };
}

// Returns whether the new run is in place.
function reset(config, compare = null) {
  let fresh;
  let second = null;
  try {
    fresh = new wasm.Trainer(config);
    if (compare != null) second = new wasm.Trainer(companionConfig(config, compare));
  } catch (error) {
    fresh?.free();
    if (error instanceof WebAssembly.RuntimeError) fail('The trainer crashed while starting', error);
    else post({ type: 'rejected', message: error.message });
    return false;
  }
  replaceRun(fresh, second);
  return true;
}

function replaceRun(trainer, second) {
  setRunning(false);
  stopPolicy();
  // Watch and play restart from the new run's seed.
  policy?.env.free();
  policy?.agentEnv.free();
  policy = null;
  main?.trainer.free();
  companion?.trainer.free();
  main = track(trainer);
  companion = second && track(second);
  batcher.clear();
  log.clear();
  post({ type: 'reset', config: main.config, metrics: main.metrics, compare: companion && companion.config });
}

function setRunning(on) {
  if (on === running) return;
  running = on;
  post({ type: 'running', running });
  if (running) restartClocks();
  schedule();
}

// After a pause or a suspension: no burst to catch up, and the paused time
// does not count against steps per second.
function restartClocks() {
  const now = performance.now();
  pacer.restart(now);
  policyPacer.restart(now);
  if (main) main.sps = { t: now, steps: main.metrics.global_step, value: NaN };
}

function schedule() {
  clearTimeout(timer);
  if (!running || suspended) return;
  const wait = pacer.wait(performance.now());
  if (wait <= 0) wake.port2.postMessage(null);
  else timer = setTimeout(tick, wait);
}

function tick() {
  if (!running || suspended) return;
  const start = performance.now();
  let due = pacer.due(start, main.config.n_steps);
  while (due > 0 && running && performance.now() - start < SLICE_MS) {
    if (!guarded(runUpdate)) return;
    pacer.consume(main.config.n_steps);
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
    main = null;
    companion = null;
    fail('Training stopped because the trainer crashed (press Reset to start again)', error);
    return false;
  }
}

// One update of the main run, and of the compared run until it has caught up
// in env steps, so both curves stand at equal env steps.
function runUpdate() {
  const metrics = main.trainer.update();
  main.metrics = metrics;
  recordTrace(main, main.trainer.env0Trace());
  recordEpisodes(main, (step, reward, mean) => batcher.addEpisode(step, reward, mean), true);
  batcher.addMetrics(metrics, measureSps(main));
  log.push(metrics);
  while (companion && companion.metrics.global_step < metrics.global_step) {
    companion.metrics = companion.trainer.update();
    recordEpisodes(companion, (step, reward, mean) => batcher.addCompareEpisode(step, reward, mean), false);
    batcher.addCompareMetrics(companion.metrics);
  }
}

function recordTrace(run, trace) {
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

// New episodes' rewards go to add(step, reward, mean100); the main run's
// also feed the value-vs-return scatter.
function recordEpisodes(run, add, scatter) {
  const { metrics, trainer } = run;
  const taken = trainer.takeEpisodes();
  const finished = metrics.episodes - run.episodesSeen;
  if (finished <= 0) return;
  let rewards = episodeRewards(taken);
  // takeEpisodes keeps at most 64 episodes between calls; should more finish
  // in one update, the rewards come from the full list instead.
  if (rewards.length !== finished) rewards = Float64Array.from(trainer.episodeRewards().subarray(run.episodesSeen));
  for (const reward of rewards) add(metrics.global_step, reward, run.mean100.push(reward));
  if (scatter) batcher.addScatter(scatterRows(taken, run.config.gamma, metrics.episodes - taken.lengths.length + 1));
  run.episodesSeen = metrics.episodes;
}

// Env steps per second of wall-clock training time; a single Step has none.
function measureSps(run) {
  if (!running) return NaN;
  const s = run.sps;
  const now = performance.now();
  const step = run.metrics.global_step;
  if (now - s.t >= SPS_WINDOW_MS) {
    s.value = ((step - s.steps) * 1000) / (now - s.t);
    s.t = now;
    s.steps = step;
  }
  return s.value;
}

function flush() {
  if (!pullPending || !batcher.hasData()) return;
  pullPending = false;
  const { message, transfer } = batcher.take();
  post(message, transfer);
}

// --- watch and play ----------------------------------------------------------

function startPolicy(mode, greedy) {
  if (!main) return;
  setRunning(false);
  // A fresh env per session, seeded from the run so a session can be replayed.
  const seed = main.config.seed;
  policy ??= new PolicyPlayer({
    env: new wasm.CartPole(seed),
    agentEnv: new wasm.CartPole(seed),
    forward: (obs) => main.trainer.forward(obs),
  });
  policy.start(mode, greedy);
  policyPacer.restart(performance.now());
  post({ type: 'policy', mode, greedy, ended: null });
  schedulePolicy();
}

function stopPolicy() {
  clearTimeout(policyTimer);
  if (!policy?.mode) return;
  policy.mode = null;
  post({ type: 'policy', mode: null, greedy: policy.greedy, ended: null });
}

function schedulePolicy() {
  clearTimeout(policyTimer);
  if (!policy?.mode || suspended) return;
  policyTimer = setTimeout(policyTick, policyPacer.wait(performance.now()));
}

function policyTick() {
  if (!policy?.mode || suspended || !main) return;
  let due = policyPacer.due(performance.now(), 1);
  try {
    while (due-- > 0) {
      const { row, ended } = policy.step();
      batcher.addTrace(row);
      policyPacer.consume(1);
      if (ended) post({ type: 'policy', mode: policy.mode, greedy: policy.greedy, ended });
    }
  } catch (error) {
    fail('The policy could not be run', error);
    return;
  }
  flush();
  schedulePolicy();
}

// --- requests ----------------------------------------------------------------

function answer({ id, method, arg }) {
  try {
    const value = call(method, arg);
    post({ type: 'reply', id, ok: true, value });
  } catch (error) {
    if (error instanceof WebAssembly.RuntimeError) fail(`The trainer crashed in ${method}`, error);
    post({ type: 'reply', id, ok: false, message: error && error.message ? error.message : String(error) });
  }
}

function call(method, arg) {
  if (method === 'validate') return validate(arg);
  if (!main) throw new Error(`${method}: there is no run yet`);
  switch (method) {
    case 'exportWeights':
      return main.trainer.weights();
    case 'importWeights':
      // All or nothing: a file that does not fit leaves the run as it was.
      main.trainer.loadWeights(text(arg, 'weights'));
      return undefined;
    case 'exportRun':
      if (typeof main.trainer.checkpoint !== 'function') throw new Error('exportRun: this build of the trainer cannot save checkpoints');
      return main.trainer.checkpoint();
    case 'importRun': {
      if (typeof wasm.Trainer.fromCheckpoint !== 'function') throw new Error('importRun: this build of the trainer cannot load checkpoints');
      replaceRun(wasm.Trainer.fromCheckpoint(text(arg, 'run')), null);
      return undefined;
    }
    case 'metricsCsv':
      return log.toCsv();
    case 'forward':
      return main.trainer.forward(arg);
    default:
      throw new Error(`unknown request "${method}"`);
  }
}

function text(arg, what) {
  if (typeof arg !== 'string') throw new Error(`${what}: expected the text of a JSON file`);
  return arg;
}

load();
