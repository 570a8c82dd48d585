// The training worker: owns the wasm Session (the run, the companion it is
// compared with, and the frame of what the page draws), so the page's main
// thread only draws. It paces the session and passes on what it computes;
// the messages it takes and sends are listed in protocol.js. It answers
// at most one 'pull' (sent once per animation frame) with one 'batch', the
// session's frame, so messages never outnumber frames.

import init, * as wasm from '../../pkg/a2c_playground.js';
import { Pacer } from './pace.js';
import { normalizeField, normalizeNote } from './catalog.js';
import { CALL, REPLY, checkFrameLayout, speedRate, transferables } from './protocol.js';
import { PolicyRunner } from './policy-runner.js';
import { checkWasmSupport, explainLoadError } from './wasm-support.js';
import { wasmBytes } from './wasm-source.js';
// Updates run in slices this long before the worker yields to read messages
// (a pause must take effect promptly) and to post a batch.
const SLICE_MS = 10;
// A train request's longest stretch: few enough messages, and a prompt stop.
const TRAIN_SLICE_MS = 100;
// The session's clock: it measures steps per second and ends slices on it.
const now = () => performance.now();
const post = (message, transfer = []) => self.postMessage(message, transfer);

let session = null;
let running = false;
let suspended = false;
let pullPending = false;
let pacer = new Pacer(speedRate('1'));
let timer = null;
const policy = new PolicyRunner({ post, fail, flush });
// The wasm module's exports, once loaded (for its memory's size).
let wasmExports = null;

// A zero-delay wake-up that, unlike setTimeout(0), is not clamped to 4 ms.
const wake = new MessageChannel();
wake.port1.onmessage = tick;

const queue = [];
let loaded = false;

self.onmessage = (event) => (loaded ? handleOrReport(event.data) : queue.push(event.data));

function handleOrReport(message) {
  try {
    if (message.type === CALL) answer(message);
    else if (Object.hasOwn(notices, message.type)) notices[message.type](message);
    else post({ type: 'error', message: `worker: unknown message type "${message.type}"` });
  } catch (error) {
    fail(`The worker could not handle "${message.type}"`, error);
  }
}

function fail(prefix, error) {
  running = false;
  clearTimeout(timer);
  policy.stop();
  post({ type: 'error', message: `${prefix}: ${messageOf(error)}` });
}

const messageOf = (error) => (error && error.message ? error.message : String(error));

async function load() {
  try {
    checkWasmSupport();
    wasmExports = await init({ module_or_path: await wasmBytes() });
    checkFrameLayout(wasm.frameLayout());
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
  // An invalid config throws, and the old run stays.
  reset: ({ config, compare }) => startRun(new wasm.Session(config, compare)),
  // All or nothing: a file that does not load leaves the run as it was.
  importRun: (text) => startRun(wasm.Session.fromCheckpoint(fileText(text, 'run'))),
  step: () => {
    need('step');
    policy.stop();
    setRunning(false);
    if (!guarded(() => session.step())) throw new Error('step: the trainer crashed');
    flush();
  },
  play: () => {
    need('play');
    policy.stop();
    setRunning(true);
  },
  validate: (config) => wasm.checkConfig(config),
  // Settings that have no companion are an answer, not a failed request,
  // so the page asks about them once (run/ask-once.js asks a failure again).
  companion: ({ config, workers }) => {
    try {
      return { config: wasm.companionConfig(config, workers) };
    } catch (error) {
      if (error instanceof WebAssembly.RuntimeError) throw error;
      return { reason: messageOf(error) };
    }
  },
  randomSeed: () => wasm.randomSeed(),
  forward: (obs) => need('forward').forward(obs),
  exportWeights: () => need('exportWeights').weights(),
  // All or nothing, as importRun.
  importWeights: (text) => need('importWeights').loadWeights(fileText(text, 'weights')),
  exportRun: () => need('exportRun').checkpoint(),
  metricsCsv: () => need('metricsCsv').metricsCsv(),
  debugMemory: () => ({ wasmBytes: wasmExports.memory.buffer.byteLength }),
  lastUpdate: () => need('lastUpdate').lastUpdate(),
  stateMap: (spec) => need('stateMap').stateMap(spec),
  train: (steps) => {
    const run = need('train');
    setRunning(false);
    policy.stop();
    return run.train(steps, TRAIN_SLICE_MS, now);
  },
};

function need(method) {
  if (!session) throw new Error(`${method}: there is no run yet`);
  return session;
}

function fileText(arg, what) {
  if (typeof arg !== 'string') throw new Error(`${what}: expected the text of a JSON file`);
  return arg;
}

// The new session in place of the old; what reset and importRun answer.
function startRun(fresh) {
  setRunning(false);
  policy.reset();
  session?.free();
  session = fresh;
  // A loaded run has a frame at once (its charts, env 0): sent after this
  // answer, so the page has put the run in place before it draws it.
  queueMicrotask(flush);
  return session.described();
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
  const t = now();
  pacer.restart(t);
  policy.restartClock(t);
  session?.restartSpeed(t);
}

function schedule() {
  clearTimeout(timer);
  if (!running || suspended) return;
  const wait = pacer.wait(now());
  if (wait <= 0) wake.port2.postMessage(null);
  else timer = setTimeout(tick, wait);
}

// One slice of the updates due, paced by env 0's steps.
function tick() {
  if (!running || suspended) return;
  const due = pacer.due(now(), session.env0StepsPerUpdate());
  if (!guarded(() => pacer.consume(session.advance(due, SLICE_MS, now)))) return;
  flush();
  schedule();
}

// Runs fn; a throw from wasm stops training and is reported. Returns success.
function guarded(fn) {
  try {
    fn();
    return true;
  } catch (error) {
    session = null;
    fail('Training stopped because the trainer crashed (press Restart to start again)', error);
    return false;
  }
}

function flush() {
  if (!pullPending || !session) return;
  const frame = session.frame();
  if (!frame) return;
  pullPending = false;
  post({ type: 'batch', ...frame }, transferables(frame));
}

// --- notices -----------------------------------------------------------------

const notices = {
  pause: () => setRunning(false),
  speed: ({ speed }) => {
    pacer = new Pacer(speedRate(speed));
    pacer.restart(now());
    schedule();
  },
  suspend: ({ on }) => {
    suspended = on;
    if (!suspended) restartClocks();
    schedule();
    policy.suspend(on);
  },
  pull: () => {
    pullPending = true;
    flush();
  },
  // The page checks the pace (playPace) before it asks.
  policy: ({ mode, greedy, pace = 1 }) => {
    if (mode === null) policy.stop();
    else if (session) {
      setRunning(false);
      policy.start(session, mode, greedy, pace);
    }
  },
  key: ({ action }) => policy.setKey(action),
  poke: ({ direction }) => policy.poke(direction),
  crash: () => setTimeout(() => { throw new Error('the crash a test asked for'); }),
};

load();
