// What the worker and the element agree on: column orders of the batched
// typed arrays and the speed settings. Message shapes are listed in worker.js.

// Metric columns after x = global_step, in the learner's names; `sps` is env
// steps per second measured by the worker over wall-clock training time.
export const METRIC_COLUMNS = ['policy_loss', 'value_loss', 'entropy', 'grad_norm', 'total_loss', 'sps', 'explained_variance', 'grad_cosine', 'entropy_coef'];

// Episode columns after x = global_step at the update the episode ended in.
export const EPISODE_COLUMNS = ['reward', 'mean100'];

// One env-0 row as env0Trace() gives it (s_t, π(·|s_t), V(s_t), end flag),
// followed by what the worker adds: env 0's episode number and its return so
// far including the reward of this step.
export const TRACE = { x: 0, x_dot: 1, theta: 2, theta_dot: 3, p_left: 4, p_right: 5, value: 6, flag: 7, episode: 8, ret: 9 };
export const TRACE_WIDTH = 10;
export const TRACE_FROM_TRAINER = 8;
export const FLAG_TERMINATED = 1;
export const FLAG_TRUNCATED = 2;

// Env-0 steps per second for each speed setting: real time is 1 / tau with
// CartPole's tau = 0.02 s.
export const SPEEDS = { 1: 50, 10: 500, 100: 5000, max: Infinity };

export function speedRate(speed) {
  const key = String(speed);
  if (!Object.hasOwn(SPEEDS, key)) throw new Error(`speed must be one of ${Object.keys(SPEEDS).map((s) => `"${s}"`).join(', ')}, got "${speed}"`);
  return SPEEDS[key];
}

// Presets the menu offers, in this order, when the trainer knows them: the
// three base ones, then the failure modes of the tutorial and their remedies
// (issue 5). Names in presetNotes() are added after these.
export const KNOWN_PRESETS = [
  'fast', 'seed', 'sb3', 'online',
  'entropy-collapse', 'entropy-collapse-fixed',
  'critic-too-slow', 'critic-too-slow-fixed',
  'coupling-instability', 'coupling-instability-fixed',
];
