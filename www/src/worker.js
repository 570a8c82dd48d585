// The training worker: owns the wasm Trainer, so the page's main thread only
// draws. It hosts the trainer and passes on what the trainer computes; the
// messages it takes and sends are listed in lib/protocol.js. It answers at
// most one 'pull' (sent once per animation frame) with one 'batch' of
// everything new, so messages never outnumber frames.

import init, * as wasm from '../pkg/a2c_playground.js';
import { Batcher } from './lib/batch.js';
import { Pacer } from './lib/pace.js';
import { normalizeField } from './lib/fields.js';
import { normalizeNote } from './lib/notes.js';
import { CALL, REPLY, METRIC_COLUMNS, TRACE_COLUMNS, speedRate } from './lib/protocol.js';
import { PolicyPlayer } from './policy.js';
import { checkWasmSupport } from './lib/wasm-support.js';
import { wasmBytes } from './wasm-source.js';
// Updates run in slices this long before the worker yields to read messages
// (a pause must take effect promptly) and to post a batch.
const SLICE_MS = 10;
// A train request's longest stretch: few enough messages, and a prompt stop.
const TRAIN_SLICE_MS = 100;
// Window over which steps per second are measured.
const SPS_WINDOW_MS = 250;
// Watch and play run in real time: CartPole's tau = 0.02 s.
const POLICY_RATE = speedRate('1');

const batcher = new Batcher();
let main = null;
let companion = null;
let running = false;
let suspended = false;
let pullPending = false;
let pacer = new Pacer(speedRate('1'));
let timer = null;
let policy = null;
const policyPacer = new Pacer(POLICY_RATE);
let policyTimer = null;
// The wasm module's exports, once loaded (for its memory's size).
let wasmExports = null;

// One trainer and what the worker measures of it between updates.
function host(trainer) {
  const config = trainer.config();
  const names = trainer.metricNames();
  return {
    trainer,
    config,
    names,
    // Where each chart column is in metricsArray(), or -1 for sps.
    columns: METRIC_COLUMNS.map((name) => names.indexOf(name)),
    row: new Float64Array(METRIC_COLUMNS.length),
    stepAt: names.indexOf('global_step'),
    globalStep: trainer.metricsArray()[names.indexOf('global_step')],
    // NaN until a whole window has been measured: a gap, not a false zero.
    sps: { t: 0, steps: 0, value: NaN },
  };
}

// What reset and importRun answer (lib/protocol.js).
function described(run) {
  return run && { config: run.config, names: run.names, metrics: run.trainer.metricsArray() };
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
    if (message.type === CALL) answer(message);
    else if (Object.hasOwn(notices, message.type)) notices[message.type](message);
    else post({ type: 'error', message: `worker: unknown message type "${message.type}"` });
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
  post({ type: 'error', message: `${prefix}: ${messageOf(error)}` });
}

function messageOf(error) {
  return error && error.message ? error.message : String(error);
}

async function load() {
  try {
    checkWasmSupport();
    wasmExports = await init({ module_or_path: await wasmBytes() });
    const columns = wasm.traceColumns().join(',');
    if (columns !== TRACE_COLUMNS.join(',')) throw new Error(`the trainer's trace columns (${columns}) are not the page's (${TRACE_COLUMNS.join(',')})`);
    post({
      type: 'loaded',
      fields: wasm.configFields().map(normalizeField),
      presets: Object.fromEntries(wasm.presetNames().map((name) => [name, wasm.presetConfig(name)])),
      notes: wasm.presetNotes().map(normalizeNote),
      presetsVersion: wasm.presetsVersion(),
      solve: wasm.solveTest(),
    });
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
  if (typeof WebAssembly === 'object' && error instanceof WebAssembly.CompileError && /unsafe-eval|Content Security Policy|CSP/i.test(error.message)) {
    return new Error(`this page's Content-Security-Policy does not let WebAssembly run; it needs script-src 'wasm-unsafe-eval' (${error.message})`);
  }
  return error;
}

// --- requests ----------------------------------------------------------------

function answer({ id, method, arg }) {
  try {
    if (!Object.hasOwn(requests, method)) throw new Error(`unknown request "${method}"`);
    post({ type: REPLY, id, ok: true, value: requests[method](arg) });
  } catch (error) {
    if (error instanceof WebAssembly.RuntimeError) fail(`The trainer crashed in ${method}`, error);
    post({ type: REPLY, id, ok: false, message: messageOf(error) });
  }
}

const requests = {
  reset: ({ config, compare }) => startRun(config, compare),
  importRun: (text) => {
    // All or nothing: a file that does not load leaves the run as it was.
    replaceRun(wasm.Trainer.fromCheckpoint(fileText(text, 'run')), null);
    return { ...described(main), compare: null };
  },
  step: () => {
    need('step');
    stopPolicy();
    setRunning(false);
    if (!guarded(runUpdate)) throw new Error('step: the trainer crashed');
    flush();
  },
  play: () => {
    need('play');
    stopPolicy();
    setRunning(true);
  },
  validate: (config) => wasm.checkConfig(config),
  randomSeed: () => wasm.randomSeed(),
  forward: (obs) => need('forward').trainer.forward(obs),
  exportWeights: () => need('exportWeights').trainer.weights(),
  importWeights: (text) => {
    // All or nothing, as importRun.
    need('importWeights').trainer.loadWeights(fileText(text, 'weights'));
  },
  exportRun: () => need('exportRun').trainer.checkpoint(),
  metricsCsv: () => need('metricsCsv').trainer.metricsCsv(),
  debugMemory: () => ({ wasmBytes: wasmExports.memory.buffer.byteLength }),
  lastUpdate: () => need('lastUpdate').trainer.lastUpdate(),
  stateMap: (spec) => need('stateMap').trainer.stateMap(spec),
  train: (steps) => train(need('train'), steps),
};

function need(method) {
  if (!main) throw new Error(`${method}: there is no run yet`);
  return main;
}

function fileText(arg, what) {
  if (typeof arg !== 'string') throw new Error(`${what}: expected the text of a JSON file`);
  return arg;
}

// The second run of a comparison: the same settings as A3C with `workers`
// workers, or as plain A2C when the main run is itself A3C.
function companionConfig(config, workers) {
  return { ...config, a3c_workers: (config.a3c_workers ?? 0) > 0 ? 0 : workers };
}

// A new run with this config (an invalid one throws, and the old run stays).
function startRun(config, compare) {
  let fresh;
  let second = null;
  try {
    fresh = new wasm.Trainer(config);
    if (compare != null) second = new wasm.Trainer(companionConfig(config, compare));
  } catch (error) {
    fresh?.free();
    if (error instanceof WebAssembly.RuntimeError) fail('The trainer crashed while starting', error);
    throw error;
  }
  replaceRun(fresh, second);
  return { ...described(main), compare: described(companion) };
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
  main = host(trainer);
  companion = second && host(second);
  batcher.clear();
}

// --- training ----------------------------------------------------------------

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
  if (main) main.sps = { t: now, steps: main.globalStep, value: NaN };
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
  let due = pacer.due(start, env0StepsPerUpdate());
  while (due > 0 && running && performance.now() - start < SLICE_MS) {
    if (!guarded(runUpdate)) return;
    pacer.consume(env0StepsPerUpdate());
    due -= 1;
  }
  flush();
  schedule();
}

// Whole updates, without drawing, until the run has `steps` env steps or
// TRAIN_SLICE_MS have passed (so a caller that stops it waits no longer):
// {latest: metricsArray(), steps, rewards}, each episode finished on the way
// with the env step of its update. One run of a page's several seeds.
function train(run, steps) {
  if (!Number.isSafeInteger(steps) || steps < 1) throw new Error(`train: expected a whole number of env steps, at least 1, got ${steps}`);
  setRunning(false);
  stopPolicy();
  const start = performance.now();
  const at = [];
  const rewards = [];
  let latest = null;
  while (run.globalStep < steps && performance.now() - start < TRAIN_SLICE_MS) {
    latest = update(run);
    const finished = run.trainer.takeFinished();
    for (const reward of finished.rewards) {
      at.push(finished.global_step);
      rewards.push(reward);
    }
  }
  return { latest: latest ?? run.trainer.metricsArray(), steps: Float64Array.from(at), rewards: Float64Array.from(rewards) };
}

// Runs fn; a throw from wasm stops training and is reported. Returns success.
function guarded(fn) {
  try {
    fn();
    return true;
  } catch (error) {
    main = null;
    companion = null;
    fail('Training stopped because the trainer crashed (press Restart to start again)', error);
    return false;
  }
}

// One update of the main run, and of the compared run until it has caught up
// in env steps, so both curves stand at equal env steps.
// Env 0's steps per update: n_steps; in the mc modes a whole episode, whose
// length the last update's trace gives (n_steps before the first).
function env0StepsPerUpdate() {
  return main.config.advantage === 'gae' ? main.config.n_steps : main.env0Steps ?? main.config.n_steps;
}

function runUpdate() {
  const latest = update(main);
  const trace = main.trainer.pageTrace();
  main.env0Steps = trace.length / TRACE_COLUMNS.length;
  batcher.addTrace(trace);
  batcher.addEpisodes(main.trainer.takeFinished());
  const sps = measureSps(main);
  batcher.addMetrics(main.globalStep, chartRow(main, latest, sps), latest, sps);
  while (companion && companion.globalStep < main.globalStep) {
    const compareLatest = update(companion);
    batcher.addCompare(companion.trainer.takeFinished(), compareLatest);
  }
}

// One update; returns its metricsArray().
function update(run) {
  const latest = run.trainer.updateArray();
  run.globalStep = latest[run.stepAt];
  return latest;
}

// The chart columns (METRIC_COLUMNS) of one update: the trainer's metrics,
// and sps, which only the worker measures.
function chartRow(run, latest, sps) {
  const { row, columns } = run;
  for (let j = 0; j < columns.length; j++) row[j] = columns[j] < 0 ? sps : latest[columns[j]];
  return row;
}

// Env steps per second of wall-clock training time; a single Step has none.
function measureSps(run) {
  if (!running) return NaN;
  const s = run.sps;
  const now = performance.now();
  if (now - s.t >= SPS_WINDOW_MS) {
    s.value = ((run.globalStep - s.steps) * 1000) / (now - s.t);
    s.t = now;
    s.steps = run.globalStep;
  }
  return s.value;
}

function flush() {
  if (!pullPending || !batcher.hasData()) return;
  pullPending = false;
  const { message, transfer } = batcher.take();
  post(message, transfer);
}

// --- notices -----------------------------------------------------------------

const notices = {
  pause: () => setRunning(false),
  speed: ({ speed }) => {
    pacer = new Pacer(speedRate(speed));
    pacer.restart(performance.now());
    schedule();
  },
  suspend: ({ on }) => {
    suspended = on;
    if (!suspended) restartClocks();
    schedule();
    schedulePolicy();
  },
  pull: () => {
    pullPending = true;
    flush();
  },
  policy: ({ mode, greedy }) => {
    if (mode === null) stopPolicy();
    else startPolicy(mode, greedy);
  },
  key: ({ action }) => policy?.setKey(action),
  poke: ({ direction }) => {
    if (policy?.mode) policy.poke(direction);
  },
  crash: () => {
    setTimeout(() => {
      throw new Error('the crash a test asked for');
    });
  },
};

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
    maxSteps: wasm.maxEpisodeSteps(),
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

load();
