// Fuzzes the wasm package through its real JS API, in Node: every export
// that takes data, called with JS values of every type, random and broken
// from valid ones. No call may trap or panic; every rejection is a JS Error
// naming the field or argument; a rejected call leaves the object as it was
// (its checkpoint() or state() unchanged, a Session's frames too); an
// accepted config is the config used. Run: node www/test/fuzz/wasm.mjs [--cases 20000] [--seed 0] [--only NAME]
import { readFileSync } from 'node:fs';
import {
  initSync, Trainer, Network, CartPole, Session, validateConfig, checkConfig, configFields, presetConfig, presetNames, frameLayout,
} from '../../pkg/a2c_playground.js';
import { jsonText, setOwn } from './gen.js';
import { Broken, clip, fuzz, options, rejectedNaming } from './run.js';

initSync({ module: readFileSync(new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url)) });

// The panic hook prints before a trap: count what it prints.
let panics = 0;
const consoleError = console.error;
console.error = (...args) => {
  if (String(args[0]).includes('panicked')) panics += 1;
  consoleError(...args);
};
const takePanics = () => {
  const n = panics;
  panics = 0;
  return n;
};

const FIELDS = configFields();
const CONFIG_NAMES = [...FIELDS.map((f) => f.name), 'preset'];
const NETWORK_NAMES = FIELDS.filter((f) => f.network).map((f) => f.name);
const WIDTHS = ['hidden_dim', 'shared_dim', 'separate_dim'];

// Small runs of each architecture and option, so a case costs little.
const SMALL = [
  { preset: 'sb3', hidden_dim: 8, n_envs: 2, n_steps: 4 },
  { architecture: 'shared', hidden_dim: 8, n_envs: 3, n_steps: 3, seed: 5 },
  { architecture: 'hybrid', shared_dim: 6, separate_dim: 5, n_envs: 2, n_steps: 4, a3c_workers: 2, target_tau: 0.1, optimizer: 'rmsprop' },
  { preset: 'reinforce-baseline', hidden_dim: 8, n_envs: 2 },
];
const networkPart = (config) => Object.fromEntries(NETWORK_NAMES.map((k) => [k, config[k]]));
const RUNS = SMALL.map((c) => {
  const t = new Trainer(c);
  for (let i = 0; i < 3; i++) t.update();
  const run = { config: t.config(), weights: t.weights(), checkpoint: t.checkpoint() };
  t.free();
  return run;
});
const PRESETS = presetNames().map((name) => presetConfig(name));

function attempt(call) {
  try {
    return { value: call() };
  } catch (error) {
    return { error };
  }
}

// Like the input for a key: the same text, number (-0 is 0) or value.
function sameValue(a, b) {
  return Object.is(a, b) || a === b;
}

// A settings object: any value now and then, else a valid config (its full
// values, its preset alone, or nothing) changed in one to three keys.
function settingsInput(g, names, bases) {
  if (g.chance(0.15)) return { input: g.chance(0.5) ? g.object(names) : g.value(2), changed: [] };
  const full = g.pick(bases);
  const input = {};
  if (g.below(4) > 0) for (const k of names) if (k in full) setOwn(input, k, full[k]);
  const changed = [];
  if (names.includes('preset') && g.chance(0.3)) {
    input.preset = g.pick(presetNames());
    changed.push('preset');
  }
  for (let i = 1 + g.below(3); i > 0; i--) {
    const keys = Object.keys(input);
    let key;
    const kind = g.below(4);
    if (kind === 0 && keys.length > 0) {
      key = g.pick(keys);
      delete input[key];
    } else if (kind === 1) {
      key = g.key(names);
      setOwn(input, key, g.value(2));
    } else {
      key = g.pick(names);
      setOwn(input, key, g.valueLike(full[key] ?? 'fast'));
    }
    changed.push(key);
  }
  return { input, changed };
}

// A rejection of settings names the key changed (when one was), else one of
// the input's keys; an input that is no object is called by `what`.
function rejectedSettings(error, input, changed, what) {
  const isObject = typeof input === 'object' && input !== null && !Array.isArray(input);
  if (!isObject) return rejectedNaming(error, [what]);
  const keys = Object.keys(input);
  const [only] = changed;
  if (changed.length === 1 && only !== 'preset' && keys.includes(only)) return rejectedNaming(error, [only]);
  return rejectedNaming(error, keys.length > 0 ? keys : [what]);
}

// What was accepted is what is used: every given field has the given value.
function acceptedAsGiven(input, config) {
  if (typeof input !== 'object' || input === null) return 'accepted';
  for (const [k, v] of Object.entries(input)) {
    if (k === 'preset' || v === undefined) continue;
    if (!sameValue(config[k], v)) throw new Broken(`accepted ${k}: ${clip(describe(v))} but uses ${clip(describe(config[k]))}`);
  }
  return 'accepted';
}

function describe(v) {
  try {
    if (typeof v === 'number') return Object.is(v, -0) ? '-0' : String(v);
    return typeof v === 'bigint' || typeof v === 'symbol' || typeof v === 'function' ? String(v) : JSON.stringify(v) ?? String(v);
  } catch {
    return String(v);
  }
}

function validate(g) {
  const { input, changed } = settingsInput(g, CONFIG_NAMES, PRESETS);
  const r = attempt(() => validateConfig(input));
  if (r.error) return rejectedSettings(r.error, input, changed, 'config');
  const again = attempt(() => validateConfig(r.value));
  if (again.error || JSON.stringify(again.value) !== JSON.stringify(r.value)) throw new Broken('an accepted config does not validate to itself');
  return acceptedAsGiven(input, r.value);
}

function check(g) {
  const { input } = settingsInput(g, CONFIG_NAMES, PRESETS);
  const r = attempt(() => checkConfig(input));
  if (r.error) throw new Broken(`checkConfig threw: ${clip(r.error?.message ?? r.error)}`);
  const { config, errors } = r.value;
  const valid = attempt(() => validateConfig(input));
  if ((config === null) !== Boolean(valid.error) || (config !== null && JSON.stringify(config) !== JSON.stringify(valid.value))) {
    throw new Broken('checkConfig and validateConfig disagree');
  }
  if ((config === null) === (Object.keys(errors).length === 0)) throw new Broken('checkConfig: config and errors both set or both empty');
  const given = typeof input === 'object' && input !== null ? Object.keys(input) : [];
  for (const [field, message] of Object.entries(errors)) {
    if ((field !== '' && !given.includes(field)) || !message) throw new Broken(`checkConfig: an error under "${field}", no given field, or empty`);
  }
  return config === null ? 'rejected' : 'accepted';
}

// Settings for a constructor: small widths and batches, so a case stays cheap.
function small(g, names) {
  const { input, changed } = settingsInput(g, names, SMALL);
  if (typeof input === 'object' && input !== null) {
    for (const k of Object.keys(input)) {
      const big = WIDTHS.includes(k) ? 64 : ['n_envs', 'n_steps'].includes(k) ? 16 : k === 'a3c_workers' ? 4 : Infinity;
      if (typeof input[k] === 'number' && input[k] > big) input[k] = g.pick([0, 1, 2, 7, 9, -1, 8.5, big + 1]);
    }
    if (!Object.keys(input).some((k) => WIDTHS.includes(k) || k === 'preset')) setOwn(input, 'hidden_dim', 8);
    else for (const k of WIDTHS) if (!(k in input)) setOwn(input, k, 8);
  }
  return { input, changed };
}

function newNetwork(g) {
  const { input, changed } = small(g, NETWORK_NAMES);
  const r = attempt(() => new Network(input));
  if (r.error) return rejectedSettings(r.error, input, changed, 'config');
  r.value.free();
  return 'accepted';
}

function newTrainer(g) {
  const { input, changed } = small(g, CONFIG_NAMES);
  const r = attempt(() => new Trainer(input));
  if (r.error) return rejectedSettings(r.error, input, changed, 'config');
  try {
    return acceptedAsGiven(input, r.value.config());
  } finally {
    r.value.free();
  }
}

// Valid weights with one or two parts broken, sometimes as broken text or no text.
function weightsInput(g, valid) {
  if (g.chance(0.05)) return g.value(2);
  let w = JSON.parse(valid);
  for (let i = 1 + g.below(2); i > 0; i--) {
    if (g.chance(0.05)) w = g.value(2);
    if (typeof w !== 'object' || w === null || Array.isArray(w) || ArrayBuffer.isView(w)) break;
    const names = Object.keys(w);
    if (names.length === 0) break;
    const name = g.pick(names);
    switch (g.below(7)) {
      case 0: delete w[name]; break;
      case 1: setOwn(w, g.key(names), w[name]); break;
      case 2: w[name] = g.value(2); break;
      default: {
        const entry = w[name];
        const part = g.chance(0.4) ? 'shape' : 'data';
        if (typeof entry !== 'object' || entry === null || !Array.isArray(entry[part])) break;
        const list = entry[part];
        const j = g.below(list.length);
        switch (g.below(5)) {
          case 0: list.length = j; break;
          case 1: list.push(g.number()); break;
          case 2: list[j] = g.number(); break;
          case 3: list[j] = g.value(1); break;
          default: entry[part] = g.value(1);
        }
      }
    }
  }
  const text = jsonText(w);
  return g.chance(0.15) ? g.mutateText(text) : text;
}

function networkWeights(g) {
  const k = g.below(RUNS.length);
  const net = new Network(networkPart(RUNS[k].config));
  try {
    net.loadWeights(RUNS[k].weights);
    const before = net.weights();
    const input = weightsInput(g, RUNS[k].weights);
    const r = attempt(() => net.loadWeights(input));
    if (r.error) {
      if (net.weights() !== before) throw new Broken('a rejected loadWeights changed the network');
      return rejectedNaming(r.error, ['weights']);
    }
    net.forward(new Float32Array(4));
    return 'accepted';
  } finally {
    net.free();
  }
}

// A trainer of one of the small runs, resumed from its checkpoint.
function withTrainer(g, body) {
  const k = g.below(RUNS.length);
  const t = Trainer.fromCheckpoint(RUNS[k].checkpoint);
  try {
    return body(t, RUNS[k]);
  } finally {
    t.free();
  }
}

// Calls `call`; a rejection must name one of `names` and leave t's checkpoint as it was.
function unchangedOnRejection(t, call, names) {
  const before = t.checkpoint();
  const r = attempt(call);
  if (!r.error) return r;
  if (t.checkpoint() !== before) throw new Broken(`a rejected call changed the trainer: ${clip(r.error?.message)}`);
  return { rejected: rejectedNaming(r.error, names) };
}

function trainerWeights(g) {
  return withTrainer(g, (t, run) => {
    const input = weightsInput(g, run.weights);
    const r = unchangedOnRejection(t, () => t.loadWeights(input), ['weights']);
    if (r.rejected) return r.rejected;
    const u = attempt(() => t.update());
    if (u.error) rejectedNaming(u.error, ['diverged']);
    return 'accepted';
  });
}

const BASE64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=';

// A checkpoint with one or two parts changed, or no text at all.
function checkpointInput(g) {
  if (g.chance(0.05)) return g.value(2);
  const c = JSON.parse(g.pick(RUNS).checkpoint);
  for (let i = 1 + g.below(2); i > 0; i--) {
    switch (g.below(9)) {
      case 0: c.format = g.valueLike(''); break;
      case 1: c.version = g.pick([1, 1.0, 2, 0, '1', null]); break;
      case 2: c[g.pick(['global_step', 'updates', 'episodes'])] = g.number(); break;
      case 3: if (typeof c.config === 'object' && c.config) setOwn(c.config, g.key(CONFIG_NAMES), g.valueLike(c.config.n_envs)); break;
      case 4: case 5: case 6: {
        if (typeof c.state !== 'string') break;
        const s = [...c.state];
        const j = g.below(s.length);
        switch (g.below(4)) {
          case 0: s[j] = g.pick(BASE64); break;
          case 1: s.length = j - (j % 4); break;
          case 2: s.push(...'A'.repeat(4 * (1 + g.below(3)))); break;
          default: s.splice(j, 0, g.pick(BASE64));
        }
        c.state = s.join('');
        break;
      }
      case 7: c.state = JSON.parse(g.pick(RUNS).checkpoint).state; break;
      default: {
        const key = g.pick(['format', 'version', 'config', 'global_step', 'state', '__proto__']);
        if (g.chance(0.5)) delete c[key];
        else setOwn(c, key, g.value(2));
      }
    }
  }
  const text = jsonText(c);
  return g.chance(0.1) ? g.mutateText(text) : text;
}

function fromCheckpoint(g) {
  const input = checkpointInput(g);
  const r = attempt(() => Trainer.fromCheckpoint(input));
  if (r.error) return rejectedNaming(r.error, ['checkpoint']);
  const t = r.value;
  try {
    const u = attempt(() => t.update());
    if (u.error) rejectedNaming(u.error, ['diverged']);
    const again = attempt(() => Trainer.fromCheckpoint(t.checkpoint()));
    if (again.error) throw new Broken(`the checkpoint of a loaded checkpoint does not load: ${clip(again.error.message)}`);
    again.value.free();
    return 'accepted';
  } finally {
    t.free();
  }
}

// A number for a batch or a state: mostly ordinary, now and then an edge.
const entry = (g, edge, scale) => (g.chance(edge) ? g.number() : (g.below(2001) / 1000 - 1) * scale);
// n, or now and then a few more or fewer.
const length = (g, n) => (g.chance(0.05) ? Math.max(0, n + g.below(3) - 1 - g.below(2)) : n);

// Numbers as an array, a typed array, rows of four, or any value.
function numbersAs(g, xs) {
  switch (g.below(8)) {
    case 0: return Float32Array.from(xs);
    case 1: return Float64Array.from(xs);
    case 2: return Int32Array.from(xs.map((x) => (Number.isFinite(x) ? Math.trunc(x) : 0)));
    case 3: return Array.from({ length: Math.ceil(xs.length / 4) }, (_, i) => xs.slice(4 * i, 4 * i + 4));
    case 4: return g.chance(0.5) ? g.value(2) : xs.map((x) => (g.chance(0.05) ? g.value(0) : x));
    default: return xs;
  }
}

function updateFromBatch(g) {
  return withTrainer(g, (t) => {
    const b = g.chance(0.03) ? 0 : 1 + g.below(8);
    const floats = (n, scale) => Array.from({ length: length(g, n) }, () => entry(g, 0.02, scale));
    let batch = {
      obs: numbersAs(g, floats(4 * b, 0.2)),
      actions: numbersAs(g, Array.from({ length: length(g, b) }, () => (g.chance(0.02) ? g.pick([2, -1, 0.5, NaN]) : g.below(2)))),
      advantages: numbersAs(g, floats(b, 2)),
      returns: numbersAs(g, floats(b, 50)),
    };
    if (g.chance(0.05)) delete batch[g.pick(Object.keys(batch))];
    if (g.chance(0.05)) setOwn(batch, g.pick(['__proto__', 'constructor', 'extra']), g.value(1));
    if (g.chance(0.03)) batch = g.value(2);
    const r = unchangedOnRejection(t, () => t.updateFromBatch(batch), ['obs', 'actions', 'advantages', 'returns', 'batch']);
    return r.rejected ?? 'accepted';
  });
}

// Whole numbers that take no time to train for, and values that are no whole number.
const ENV_STEPS = [0, 1, 5, 20, -1, -0, 1.5, NaN, Infinity, 2 ** 53, '10', null, undefined, {}, [], 10n, true];

function trainerCalls(g) {
  return withTrainer(g, (t) => {
    switch (g.below(3)) {
      case 0: {
        const steps = g.chance(0.8) ? g.pick(ENV_STEPS) : g.value(1);
        if (typeof steps === 'number' && steps > 100 && steps <= 2 ** 53 - 1) return 'accepted';
        const r = unchangedOnRejection(t, () => t.train(steps), ['env_steps']);
        return r.rejected ?? 'accepted';
      }
      case 1: {
        const i = g.chance(0.5) ? g.below(5) : g.value(1);
        const r = unchangedOnRejection(t, () => t.envState(i), ['env index']);
        if (r.rejected) return r.rejected;
        if (r.value.length !== 4) throw new Broken('envState gave no 4 numbers');
        return 'accepted';
      }
      default: {
        const obs = numbersAs(g, Array.from({ length: length(g, 4 * g.below(4)) }, () => entry(g, 0.02, 3)));
        const r = unchangedOnRejection(t, () => t.forward(obs), ['obs']);
        return r.rejected ?? 'accepted';
      }
    }
  });
}

const NETWORK = new Network(networkPart(RUNS[0].config));

function networkForward(g) {
  const n = g.below(5);
  const obs = numbersAs(g, Array.from({ length: length(g, 4 * n) }, () => entry(g, 0.02, 3)));
  const r = attempt(() => NETWORK.forward(obs));
  if (r.error) return rejectedNaming(r.error, ['obs']);
  if (r.value.values.length * 2 !== r.value.probs.length) throw new Broken('forward: probs are not two per value');
  return 'accepted';
}

// The state's bits, so a NaN compares as itself.
const bits = (state) => Array.from(new Uint32Array(Float64Array.from(state).buffer)).join(',');

function cartpole(g) {
  const seed = g.chance(0.2) ? g.value(1) : g.below(1000);
  const made = attempt(() => new CartPole(seed));
  if (made.error) return rejectedNaming(made.error, ['seed']);
  const env = made.value;
  try {
    const state = (edge) => numbersAs(g, Array.from({ length: length(g, 4) }, () => entry(g, edge, 3)));
    if (g.chance(0.5)) env.reset();
    else if (g.chance(0.5)) attempt(() => env.setState(state(0)));
    for (let i = g.below(40); i > 0; i--) attempt(() => env.step(g.below(2)));
    const before = bits(env.state());
    const setting = g.chance(0.5);
    const r = setting
      ? attempt(() => env.setState(state(0.1)))
      : attempt(() => env.step(g.chance(0.8) ? g.below(2) : g.value(1)));
    if (!r.error) return 'accepted';
    if (bits(env.state()) !== before) throw new Broken(`a rejected ${setting ? 'setState' : 'step'} changed the env`);
    return rejectedNaming(r.error, ['state', 'action', 'step']);
  } finally {
    env.free();
  }
}

function preset(g) {
  const name = g.chance(0.7) ? g.key(presetNames()) : g.value(1);
  const r = attempt(() => presetConfig(name));
  if (r.error) return rejectedNaming(r.error, ['preset']);
  if (JSON.stringify(validateConfig(r.value)) !== JSON.stringify(r.value)) throw new Broken('a preset does not validate to itself');
  return 'accepted';
}

// --- Session: the page's run, its companion and its frames -------------------

const LAYOUT = frameLayout();
const TRACE_WIDTH = LAYOUT.trace.length;
// A scatter row: [G_t, V(s_t), completed, episode].
const SCATTER_WIDTH = 4;
const FRAME_KEYS = ['metrics', 'episodes', 'compare', 'scatter', 'scatterEv', 'trace', 'latest', 'compareLatest', 'sps'];
const MAX_WORKERS = FIELDS.find((f) => f.name === 'a3c_workers').max;
// The small runs as the page's worker makes them, with an A3C companion or none.
const SESSIONS = [[SMALL[0], 2], [SMALL[1], null], [SMALL[2], 3], [SMALL[3], null]];

// A companion's A3C workers: none, numbers of them, and what is neither.
const COMPARE = [null, undefined, 1, 2, MAX_WORKERS, 0, -0, -1, 1.5, NaN, Infinity, -Infinity, MAX_WORKERS + 1, 2 ** 53, '2', true, {}, [2], 2n];
const validCompare = (c) => c === null || c === undefined || (Number.isInteger(c) && c >= 1 && c <= MAX_WORKERS);

function newSession(g) {
  const { input, changed } = g.chance(0.3) ? { input: { ...g.pick(SMALL) }, changed: [] } : small(g, CONFIG_NAMES);
  const compare = g.chance(0.4) ? g.pick([null, 1, 2, 3]) : g.chance(0.8) ? g.pick(COMPARE) : g.value(1);
  const r = attempt(() => new Session(input, compare));
  const valid = attempt(() => validateConfig(input));
  if (r.error) {
    // A config that is wrong on its own is refused as validateConfig refuses
    // it; any other refusal is about the companion.
    if (!valid.error) return rejectedNaming(r.error, ['compare']);
    const rejected = rejectedSettings(r.error, input, changed, 'config');
    if (r.error.message !== valid.error.message) throw new Broken(`refused otherwise than validateConfig: ${clip(r.error.message)}`);
    return rejected;
  }
  const s = r.value;
  try {
    if (valid.error) throw new Broken(`accepted a config validateConfig refuses: ${clip(valid.error.message)}`);
    if (!validCompare(compare)) throw new Broken(`accepted compare: ${clip(describe(compare))}`);
    const { config, compare: companion } = s.described();
    acceptedAsGiven(input, config);
    if ((companion === null) !== (compare == null)) throw new Broken('a companion without compare, or none with it');
    // The companion is A3C with the workers asked for, or plain A2C beside an A3C run.
    const workers = config.a3c_workers > 0 ? 0 : compare;
    if (companion !== null && companion.config.a3c_workers !== workers) throw new Broken(`the companion has ${companion.config.a3c_workers} A3C workers, not ${workers}`);
    return 'accepted';
  } finally {
    s.free();
  }
}

// Trace rows as a policy run on its own gives them (the numbers are not checked).
const traceRows = (g, n) => Array.from({ length: n * TRACE_WIDTH }, () => entry(g, 0.02, 3));

// Two sessions made alike (one of the small runs, a few updates, trace
// rows and frames in), for a case to do something to the first and compare
// it with the second.
function withSessions(g, body) {
  const [config, compare] = g.pick(SESSIONS);
  const ops = Array.from({ length: g.below(5) }, () => g.pick(['step', 'step', 'frame', 'trace']));
  const rows = traceRows(g, 1 + g.below(3));
  const make = () => {
    const s = new Session(config, compare);
    for (const op of ops) {
      if (op === 'step') s.step();
      else if (op === 'frame') s.frame();
      else s.addTrace(rows);
    }
    return s;
  };
  const a = make();
  const b = make();
  try {
    return body(a, b);
  } finally {
    a.free();
    b.free();
  }
}

// A value as text: every number as itself (NaN, -0), a typed array as an array.
const canonical = (v) => JSON.stringify(v, (_, x) => {
  if (ArrayBuffer.isView(x)) return Array.from(x);
  if (typeof x === 'number') return Object.is(x, -0) ? '-0' : String(x);
  return x;
});

// What a session tells of its runs: both runs' configs and metrics, the main
// run's checkpoint and its log.
const runsOf = (s) => canonical([s.described(), s.checkpoint(), s.metricsCsv()]);

// A metrics row without fps, which measures the machine, not the run.
function withoutFps(row, names) {
  if (row) row[names.indexOf('fps')] = 0;
  return row;
}

// The frame after one more update on a clock of its own: what the session
// had waiting to draw, and its speed.
function drawn(s) {
  let t = 0;
  s.advance(1, Infinity, () => (t += 1000));
  const frame = s.frame();
  const { names, compare } = s.described();
  withoutFps(frame.latest, names);
  withoutFps(frame.compareLatest, compare?.names);
  return canonical(frame);
}

// Calls `call` on a; a rejection must name one of `names` and leave a as
// its twin b: the same runs, and the same frame to draw.
function unchangedSession(a, b, call, names) {
  const before = runsOf(a);
  const r = attempt(call);
  if (!r.error) return r;
  const rejected = rejectedNaming(r.error, names);
  if (runsOf(a) !== before || drawn(a) !== drawn(b)) throw new Broken(`a rejected call changed the session: ${clip(r.error.message)}`);
  return { rejected };
}

// A metric of a session's main run.
function metricOf(s, name) {
  const { names, metrics } = s.described();
  return metrics[names.indexOf(name)];
}

// Every update the session has done in the last `done` is drawn, and its
// companion stands at as many env steps: a call that failed midway stopped
// after a whole update.
function whole(s, done) {
  const { names, metrics, compare } = s.described();
  const step = metrics[names.indexOf('global_step')];
  if (compare && compare.metrics[compare.names.indexOf('global_step')] < step) throw new Broken('the companion has not caught up with the run');
  if (done === 0) return;
  const frame = s.frame();
  const drawnRow = frame?.latest ? canonical(withoutFps(frame.latest, names)) : 'none';
  if (drawnRow !== canonical(withoutFps(metrics, names)) || frame.metrics?.[0].at(-1) !== step) throw new Broken(`the frame lacks the last of ${done} updates`);
}

// advance's due and budget_ms, and train's budget_ms: numbers they take, then values they must refuse.
const DUE = [[0, -0, 1, 2, 3, Infinity, 2 ** 64], [-1, 1.5, 0.5, NaN, -Infinity, '2', null, undefined, {}, [1], true, 2n]];
const BUDGET = [[0, -0, 1, 5, 30, Infinity], [-1, -Infinity, NaN, '5', null, undefined, {}, [5], false]];
const validDue = (d) => d === Infinity || (Number.isInteger(d) && d >= 0);
const validMs = (t) => typeof t === 'number' && t >= 0;
// Mostly a value taken, else one refused or any value.
const goodOrBad = (g, [good, bad]) => (g.chance(0.6) ? g.pick(good) : g.chance(0.8) ? g.pick(bad) : g.value(1));

// A clock: `now` ticking `step` ms a reading, from its `failsAt`-th reading
// on returning no finite number or throwing; else (unless `ticking` is
// asked for) any value, which may be a function.
function clockInput(g, ticking) {
  if (!ticking && g.chance(0.1)) {
    const now = g.value(1);
    return { now, failsAt: typeof now === 'function' ? Infinity : 1 };
  }
  const step = g.pick([0.5, 1, 4, 100, 300]);
  const failsAt = g.chance(0.3) ? 1 + g.below(6) : Infinity;
  const throws = g.chance(0.2);
  const bad = g.pick([NaN, Infinity, -Infinity, '5', undefined, null, {}, 10n]);
  let t = g.below(1000);
  let calls = 0;
  const now = () => {
    calls += 1;
    if (calls < failsAt) return (t += step);
    if (throws) throw new Error('the clock is gone');
    return bad;
  };
  return { now, failsAt, throws, failed: () => calls >= failsAt };
}

// A call of advance or train: its due (or env steps) and budget, with a clock
// that ends a call of no limit; whether the arguments are bad.
function timedCall(g, counts, validCount) {
  const count = goodOrBad(g, counts);
  let budget = goodOrBad(g, BUDGET);
  const endless = typeof count === 'number' && count > 8;
  if (endless && validMs(budget) && budget > 30) budget = 30;
  const clock = clockInput(g, endless);
  return { count, budget, clock, bad: !validCount(count) || !validMs(budget) || typeof clock.now !== 'function' };
}

// Calls a.advance or a.train (`method`) on a timedCall. A rejection names
// one of `names` (and what a clock threw); with bad arguments, or a clock
// failing before the first update, it changed nothing, and after one,
// midway(done) holds. Answers {rejected}, or {value, done, count}.
function timed(g, a, b, method, [counts, validCount], names, midway) {
  const call = timedCall(g, counts, validCount);
  const updates = metricOf(a, 'updates');
  const r = attempt(() => a[method](call.count, call.budget, call.clock.now));
  const done = metricOf(a, 'updates') - updates;
  const args = () => [call.count, call.budget, call.clock.now].map((x) => clip(describe(x))).join(', ');
  if (!r.error) {
    if (call.bad) throw new Broken(`accepted ${method}(${args()})`);
    return { value: r.value, done, count: call.count };
  }
  const rejected = rejectedNaming(r.error, names);
  if (call.clock.throws && call.clock.failed() && !r.error.message.includes('the clock is gone')) throw new Broken(`the error hides what the clock threw: ${clip(r.error.message)}`);
  // Readings 1 and 2 are the start and the first budget check.
  if (call.bad || call.clock.failsAt <= 2) {
    if (done !== 0 || drawn(a) !== drawn(b)) throw new Broken(`a rejected ${method}(${args()}) changed the session: ${clip(r.error.message)}`);
  } else midway(done);
  return { rejected };
}

function sessionAdvance(g) {
  return withSessions(g, (a, b) => {
    const r = timed(g, a, b, 'advance', [DUE, validDue], ['due', 'budget_ms', 'now'], (done) => whole(a, done));
    if (r.rejected) return r.rejected;
    if (r.done > r.count) throw new Broken(`${r.done} updates, when ${r.count} were due`);
    // In the mc modes env 0's episodes, and so its steps per update, vary.
    const perUpdate = a.described().config.advantage === 'gae' ? a.env0StepsPerUpdate() : null;
    if (perUpdate !== null ? r.value !== r.done * perUpdate : !(Number.isInteger(r.value) && r.value >= r.done)) throw new Broken(`advance answered ${r.value} env-0 steps for ${r.done} updates`);
    whole(a, r.done);
    return 'accepted';
  });
}

// train's env steps: whole numbers from 1, and what is none.
const TRAIN_STEPS = [[1, 10, 50, 2 ** 53 - 1], [0, -0, -1, 1.5, NaN, Infinity, 2 ** 53, '10', null, undefined, {}, [10], 10n, true]];
const validTrainSteps = (n) => Number.isInteger(n) && n >= 1 && n <= 2 ** 53 - 1;
// restartSpeed's now_ms: a reading of a clock (any finite number), and what is none.
const NOW_MS = [[0, -0, 5, 1e6, -1], [Infinity, -Infinity, NaN, '5', null, undefined, {}, [1], 5n]];

function sessionTrain(g) {
  return withSessions(g, (a, b) => {
    if (g.chance(0.4)) {
      const t = goodOrBad(g, NOW_MS);
      const r = unchangedSession(a, b, () => a.restartSpeed(t), ['now_ms']);
      if (!r.rejected && !Number.isFinite(t)) throw new Broken(`accepted restartSpeed(${clip(describe(t))})`);
      return r.rejected ?? 'accepted';
    }
    // Undrawn: a train that failed midway leaves the run's own updates, nothing to draw.
    const r = timed(g, a, b, 'train', [TRAIN_STEPS, validTrainSteps], ['env_steps', 'budget_ms', 'now'], () => {});
    if (r.rejected) return r.rejected;
    const { latest, steps, rewards } = r.value;
    const { names, metrics } = a.described();
    if (canonical(withoutFps(latest, names)) !== canonical(withoutFps(metrics, names))) throw new Broken('train: latest is not the run\'s metrics');
    if (steps.length !== rewards.length) throw new Broken('train: not one env step per finished episode');
    return 'accepted';
  });
}

// Trace rows that are whole, cut short, past the frame's bound, nested or of other values.
function sessionTrace(g) {
  return withSessions(g, (a, b) => {
    const n = g.pick([0, 1, 2, 5, LAYOUT.bounds.trace + 3]);
    const numbers = traceRows(g, n);
    if (g.chance(0.3)) numbers.length = Math.max(0, numbers.length + g.below(TRACE_WIDTH) - Math.floor(TRACE_WIDTH / 2));
    let rows;
    if (g.chance(0.2)) rows = Array.from({ length: Math.ceil(numbers.length / TRACE_WIDTH) }, (_, i) => numbers.slice(i * TRACE_WIDTH, (i + 1) * TRACE_WIDTH));
    else rows = g.chance(0.1) ? g.value(2) : numbersAs(g, numbers);
    const r = unchangedSession(a, b, () => a.addTrace(rows), ['rows']);
    if (r.rejected) return r.rejected;
    const given = Float32Array.from(typeof rows === 'object' && rows !== null && !ArrayBuffer.isView(rows) ? rows.flat() : rows);
    if (given.length % TRACE_WIDTH !== 0) throw new Broken(`accepted ${given.length} numbers, no whole number of ${TRACE_WIDTH}-wide rows`);
    const trace = a.frame()?.trace ?? new Float32Array(0);
    const kept = Math.min(given.length, LAYOUT.bounds.trace * TRACE_WIDTH);
    if (canonical(trace.subarray(trace.length - kept)) !== canonical(given.subarray(given.length - kept))) throw new Broken('the next frame does not end with the rows added');
    return 'accepted';
  });
}

// A frame's parts: each of the documented shape, within its bound, and the
// latest row the run's own metrics.
function checkFrame(frame, s) {
  if (frame === null) return;
  const { names, metrics, compare } = s.described();
  if (Object.keys(frame).join() !== FRAME_KEYS.join()) throw new Broken(`a frame has the keys ${Object.keys(frame)}`);
  const { series, scatter, trace } = LAYOUT.bounds;
  for (const [key, columns] of [['metrics', LAYOUT.metrics], ['episodes', LAYOUT.episodes], ['compare', LAYOUT.episodes]]) {
    const cols = frame[key];
    if (cols === null) continue;
    const alike = Array.isArray(cols) && cols.length === 1 + columns.length && cols.every((c) => c instanceof Float64Array && c.length === cols[0].length);
    if (!alike || cols[0].length > series + 2) throw new Broken(`frame.${key} is not ${1 + columns.length} columns of at most ${series + 2} alike`);
  }
  for (const [key, width, most] of [['scatter', SCATTER_WIDTH, scatter], ['trace', TRACE_WIDTH, trace]]) {
    const rows = frame[key];
    if (rows === null && key === 'scatter') continue;
    if (!(rows instanceof Float32Array) || rows.length % width !== 0 || rows.length > most * width) throw new Broken(`frame.${key} is not at most ${most} rows of ${width}`);
  }
  if ((frame.scatter === null) !== (frame.scatterEv === null)) throw new Broken('frame.scatterEv without the scatter, or none with it');
  if (compare === null && (frame.compare !== null || frame.compareLatest !== null)) throw new Broken('a companion\'s part in the frame of a session without one');
  for (const [row, run] of [[frame.latest, { names, metrics }], [frame.compareLatest, compare]]) {
    if (row !== null && !(row instanceof Float64Array && row.length === run.names.length)) throw new Broken('a latest row is not a metricsArray()');
  }
  if (frame.latest !== null && canonical(withoutFps(frame.latest, names)) !== canonical(withoutFps(metrics, names))) throw new Broken('frame.latest is not the run\'s metrics');
  if (typeof frame.sps !== 'number') throw new Broken('frame.sps is no number');
}

// Frames taken between updates, trace rows and other frames.
function sessionFrames(g) {
  return withSessions(g, (s) => {
    let t = 0;
    const now = () => (t += g.pick([1, 50, 300]));
    for (let i = 1 + g.below(8); i > 0; i--) {
      switch (g.below(5)) {
        case 0: s.step(); break;
        case 1: s.advance(1 + g.below(3), Infinity, now); break;
        case 2: s.addTrace(traceRows(g, g.pick([1, 3, LAYOUT.bounds.trace + 1]))); break;
        default: checkFrame(s.frame(), s);
      }
    }
    checkFrame(s.frame(), s);
    if (s.frame() !== null) throw new Broken('a frame right after a frame is not null');
    return 'accepted';
  });
}

// What stateMap takes: {plane, fixed, size}, each right, wrong or missing.
function stateMapSpec(g) {
  if (g.chance(0.1)) return g.value(2);
  const spec = {};
  if (g.chance(0.7)) spec.plane = g.chance(0.8) ? g.pick(['theta', 'x']) : g.valueLike('theta');
  if (g.chance(0.5)) spec.fixed = g.chance(0.8) ? [entry(g, 0.1, 2), entry(g, 0.1, 2)] : g.value(1);
  if (g.chance(0.7)) spec.size = g.chance(0.8) ? g.pick([2, 3, 8, 16]) : g.pick([0, 1, 129, 1.5, -1, NaN, '8', null]);
  if (g.chance(0.05)) setOwn(spec, g.key(['plane', 'fixed', 'size']), g.value(1));
  return spec;
}

// The run's own methods, as Trainer has them, on a session.
function sessionRunMethods(g) {
  return withSessions(g, (a, b) => {
    switch (g.below(3)) {
      case 0: {
        const input = weightsInput(g, a.weights());
        const r = unchangedSession(a, b, () => a.loadWeights(input), ['weights']);
        if (r.rejected) return r.rejected;
        const u = attempt(() => a.step());
        if (u.error) rejectedNaming(u.error, ['diverged']);
        return 'accepted';
      }
      case 1: {
        const obs = numbersAs(g, Array.from({ length: length(g, 4 * g.below(4)) }, () => entry(g, 0.02, 3)));
        const r = unchangedSession(a, b, () => a.forward(obs), ['obs']);
        if (r.rejected) return r.rejected;
        if (r.value.values.length * 2 !== r.value.probs.length) throw new Broken('forward: probs are not two per value');
        return 'accepted';
      }
      default: {
        const spec = stateMapSpec(g);
        // A key's value that is no JSON is named by its key.
        const keys = typeof spec === 'object' && spec !== null ? Object.keys(spec) : [];
        const r = unchangedSession(a, b, () => a.stateMap(spec), ['spec', 'plane', 'fixed', 'size', ...keys]);
        if (r.rejected) return r.rejected;
        if (r.value.value.length !== r.value.size ** 2 || r.value.p_right.length !== r.value.size ** 2) throw new Broken('stateMap: not size² cells');
        return 'accepted';
      }
    }
  });
}

function sessionFromCheckpoint(g) {
  const input = checkpointInput(g);
  const r = attempt(() => Session.fromCheckpoint(input));
  const alone = attempt(() => Trainer.fromCheckpoint(input));
  if (r.error) {
    const rejected = rejectedNaming(r.error, ['checkpoint']);
    if (!alone.error) throw new Broken(`refused a checkpoint Trainer.fromCheckpoint loads: ${clip(r.error.message)}`);
    return rejected;
  }
  const s = r.value;
  try {
    if (alone.error) throw new Broken(`loaded a checkpoint Trainer.fromCheckpoint refuses: ${clip(alone.error.message)}`);
    // A session's checkpoint is its trainer's with the page's charts beside it.
    const { charts, ...run } = JSON.parse(s.checkpoint());
    if (typeof charts !== 'string' || JSON.stringify(run) !== JSON.stringify(JSON.parse(alone.value.checkpoint()))) throw new Broken('the session resumes otherwise than the trainer');
    if (s.described().compare !== null) throw new Broken('a resumed session has a companion');
    const u = attempt(() => s.step());
    if (u.error) rejectedNaming(u.error, ['diverged']);
    else checkFrame(s.frame(), s);
    return 'accepted';
  } finally {
    s.free();
    alone.value?.free();
  }
}

const TARGETS = [
  ['validateConfig', 25, validate],
  ['checkConfig', 8, check],
  ['new Network', 6, newNetwork],
  ['new Trainer', 5, newTrainer],
  ['Network.loadWeights', 9, networkWeights],
  ['Trainer.loadWeights', 8, trainerWeights],
  ['Trainer.fromCheckpoint', 8, fromCheckpoint],
  ['Trainer.updateFromBatch', 9, updateFromBatch],
  ['Trainer.train/envState/forward', 6, trainerCalls],
  ['Network.forward', 4, networkForward],
  ['CartPole new/setState/step', 10, cartpole],
  ['presetConfig', 2, preset],
  ['new Session', 5, newSession],
  ['Session.fromCheckpoint', 5, sessionFromCheckpoint],
  ['Session.advance', 6, sessionAdvance],
  ['Session.train/restartSpeed', 4, sessionTrain],
  ['Session.addTrace', 4, sessionTrace],
  ['Session.frame', 3, sessionFrames],
  ['Session.loadWeights/forward/stateMap', 6, sessionRunMethods],
];

const ok = await fuzz('wasm entry point (via JS)', TARGETS, options(process.argv.slice(2), 20000), takePanics);
process.exitCode = ok ? 0 : 1;
