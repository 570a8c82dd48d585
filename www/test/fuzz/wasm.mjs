// Fuzzes the wasm package through its real JS API, in Node: every export
// that takes data, called with JS values of every type, random and broken
// from valid ones. No call may trap or panic; every rejection is a JS Error
// naming the field or argument; a rejected call leaves the object as it was
// (its checkpoint() or state() unchanged); an accepted config is the config
// used. Run: node www/test/fuzz/wasm.mjs [--cases 20000] [--seed 0] [--only NAME]
import { readFileSync } from 'node:fs';
import {
  initSync, Trainer, Network, CartPole, validateConfig, checkConfig, configFields, presetConfig, presetNames,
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
];

const ok = await fuzz('wasm entry point (via JS)', TARGETS, options(process.argv.slice(2), 20000), takePanics);
process.exitCode = ok ? 0 : 1;
