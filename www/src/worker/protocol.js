// How the element and its worker talk, and the layouts of the typed arrays
// they pass. Three kinds of message, each a {type, ...} object:
//
// - a request, {type: 'call', id, method, arg}: the element's client makes it
//   a promise, which the worker's {type: 'reply', id, ok, value | message}
//   resolves or rejects;
// - a notice, {type: name, ...}: element → worker, never answered (frequent,
//   or nothing to wait for);
// - a push, {type: name, ...}: worker → element, unasked.

import { METRIC_FIELDS } from './metric-fields.js';

export const CALL = 'call';
export const REPLY = 'reply';

// method: arg → value
export const REQUESTS = [
  'reset', //        {config, compare: A3C workers of a second run beside it, or null} → a run (below)
  'importRun', //    the text of an exported run → a run
  'step', //         pause, then one update
  'play', //         train until paused
  'validate', //     a config → {config: normalised or null, errors: {field | "": message}}
  'companion', //    {config, workers} → {config}: the full config of the A3C companion of a run of config (companionConfig), or {reason}: why there is none
  'randomSeed', //   → a fresh seed
  'forward', //      obs → {probs, values}
  'exportWeights', // → JSON text
  'importWeights', // JSON text; all or nothing
  'exportRun', //    → JSON text
  'metricsCsv', //   → CSV text
  'debugMemory', //  → {wasmBytes}: the size of the trainer's wasm memory (make soak watches it)
  'lastUpdate', //   → the trainer's lastUpdate(): the last update's batch and losses, or null
  'stateMap', //     {plane, fixed, size} → the trainer's stateMap(): V(s) and π(right|s) over a grid of states
  'train', //        env steps → {latest: metricsArray(), steps, rewards, pg_steps, pg_variance: Float64Array}: updates towards that many in all, undrawn (one of several seeds' runs)
];
// A run, as reset and importRun answer (the session's described()):
// {config, names, metrics, loadNote, compare: {config, names, metrics} | null}, where
// metrics is a Float64Array in the order of names (the trainer's
// metricNames(), sent once per run) and loadNote says what a checkpoint of
// an older version could not restore (null for none).

export const NOTICES = [
  'pause', //   {}
  'speed', //   {speed: "1" | "10" | "100" | "max"}
  'suspend', // {on}: the element is off screen or its tab hidden, so nothing runs
  'pull', //    {}: the page is ready for the next batch
  'policy', //  {mode: "watch" | "play" | null, greedy, pace}: run the policy at `pace` × real time (PLAY_PACES), no learning
  'key', //     {action: 0 | 1 | null}: the arrow key held in "play"
  'poke', //    {direction: ±1}: push the pole (watch or play)
  'crash', //   {}: throw an uncaught error (the tests' way to kill a worker; element.debugCrashWorker())
];

export const PUSHES = [
  'loaded', //  {fields, presets: {name: config}, notes, presetsVersion, solve: solveTest()}, presets in menu order
  'batch', //   a frame (below): everything new since the last pull, at most one per pull
  'running', // {running}
  'policy', //  {mode, greedy, pace, ended}: policy mode changed or one of its episodes ended
  'error', //   {message}: wasm failed to load or trapped; training stopped
];

// A frame, the 'batch' push: what the page draws of a run, as the session
// (src/a2c/session.rs and frame.rs; Session.frame() in src/wasm.rs) hands it
// over, every typed array transferred rather than copied:
//   {type: 'batch', metrics, episodes, compare, scatter, scatterEv, trace, latest, compareLatest, sps}
// - metrics: [x, ...METRIC_COLUMNS], Float64Arrays over the whole run, min/max
//   downsampled in Rust to a few thousand points; null if no update since the last;
// - episodes, compare: [x, ...EPISODE_COLUMNS] of the run's and of its
//   companion's episodes, likewise; null if none finished since the last;
// - scatter: the newest value-vs-return rows (SCATTER_WIDTH each), a
//   Float32Array; null if none came since the last;
// - scatterEv: those rows' explained variance (NaN when the returns do not
//   vary), with the scatter; null when it is;
// - trace: env 0's rows (TRACE_WIDTH each) since the last frame, from
//   training or from watch and play, a Float32Array (possibly empty);
// - latest, compareLatest: each run's metricsArray() after its last update
//   (in the order of its names), or null if it did not update;
// - sps: env steps per second of wall-clock training time at the last
//   update, NaN before a whole window was measured or after a single step.
// The series and the scatter replace what the page shows; the trace is a
// stream, which the page plays back at its own pace.

// The charts' metric columns after x = global_step, in the learner's names:
// every metric whose declaration row names a chart, in row order, then
// `sps`, env steps per second measured by the session over wall-clock
// training time. The session's own list is frameLayout().metrics, which the
// worker checks against this one (checkFrameLayout) when it loads.
export const METRIC_COLUMNS = [...METRIC_FIELDS.filter((f) => f.chart !== null).map((f) => f.name), 'sps'];

// Episode columns after x = global_step at the update the episode ended in
// (frameLayout().episodes, checked likewise).
export const EPISODE_COLUMNS = ['reward', 'mean100'];

// One env-0 row of a frame's trace (frameLayout().trace, checked likewise):
// s_t, π(·|s_t), V(s_t), the end flag, env 0's episode number and its
// return so far including this step's reward.
export const TRACE_COLUMNS = ['x', 'x_dot', 'theta', 'theta_dot', 'p_left', 'p_right', 'value', 'flag', 'episode', 'ret'];
export const TRACE = Object.fromEntries(TRACE_COLUMNS.map((name, i) => [name, i]));
export const TRACE_WIDTH = TRACE_COLUMNS.length;
export const FLAG_TERMINATED = 1;
export const FLAG_TRUNCATED = 2;

// One value-vs-return scatter row of a frame, as the trainer's takeFinished() gives it:
// [G_t, V(s_t), completed (0/1), episode number]. Completed: the time limit
// cut the episode and G_t is its return completed past the limit with the
// current policy (in Rust, on an env copy training never sees); 0: the pole
// fell and G_t is exact.
export const SCATTER_WIDTH = 4;
export const SCATTER_RETURN = 0;
export const SCATTER_VALUE = 1;
export const SCATTER_COMPLETED = 2;
export const SCATTER_EPISODE = 3;

// Throws unless the session's frameLayout() names the columns the page draws.
export function checkFrameLayout(layout) {
  for (const [part, page] of [['metrics', METRIC_COLUMNS], ['episodes', EPISODE_COLUMNS], ['trace', TRACE_COLUMNS]]) {
    const columns = layout[part].join(',');
    if (columns !== page.join(',')) throw new Error(`the trainer's ${part} columns (${columns}) are not the page's (${page.join(',')})`);
  }
}

// The buffers of a message's typed arrays, at its top level or in an array
// there (a frame's series), so that posting it moves them rather than copying.
export function transferables(message) {
  const arrays = Object.values(message).flatMap((value) => (Array.isArray(value) ? value : [value]));
  return arrays.filter((value) => ArrayBuffer.isView(value)).map((array) => array.buffer);
}

// Env-0 steps per second for each speed setting: real time is 1 / tau with
// CartPole's tau = 0.02 s. ×5 is the playground page's first pace, at which
// the default preset's learning takes about half a minute to watch; the
// failure_modes bench times the coupling lesson's collapse at it (PAGE_PACE).
export const SPEEDS = { 1: 50, 5: 250, 10: 500, 100: 5000, max: Infinity };
export const REAL_TIME = SPEEDS[1];

// The paces of Watch and Play, as fractions of real time: a person playing
// for the first time keeps the pole up longer at half speed.
export const PLAY_PACES = [0.5, 1];

export function playPace(pace) {
  if (!PLAY_PACES.includes(pace)) throw new Error(`pace must be one of ${PLAY_PACES.join(', ')} (times real time), got ${JSON.stringify(pace)}`);
  return pace;
}

export function speedRate(speed) {
  const key = String(speed);
  if (!Object.hasOwn(SPEEDS, key)) throw new Error(`speed must be one of ${Object.keys(SPEEDS).map((s) => `"${s}"`).join(', ')}, got "${speed}"`);
  return SPEEDS[key];
}
