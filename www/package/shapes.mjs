// What the core API's declarations say beyond wasm-bindgen's: the shapes of
// the objects it returns that no table describes, each key documented once
// here and checked by types.mjs against a live sample (taken from a trainer,
// a session with a companion, and frameLayout()), and the parameter and
// return types that replace wasm-bindgen's `any`.

const PER_SAMPLE = 'per sample, step-major (index t*n_envs + e), or episode after episode when episode_lengths is set';

export const SHAPES = [
  {
    name: 'UpdateLosses',
    doc: 'The loss terms of an update (LastUpdate.losses).',
    sample: ({ trainer }) => trainer.lastUpdate?.()?.losses,
    fields: {
      policy_loss: ['number', 'The policy-gradient loss: −mean(Â_t · log π(a_t|s_t)).'],
      value_loss: ['number', 'The critic\'s loss: mean((R_t − V(s_t))²).'],
      entropy: ['number', 'The policy\'s mean entropy, in nats.'],
      total_loss: ['number', 'policy_loss + value_term + entropy_term.'],
      value_term: ['number', 'value_coef · value_loss.'],
      entropy_term: ['number', '−entropy_coef · entropy.'],
      grad_norm: ['number', 'The gradient norm before clipping.'],
      clip_coef: ['number', 'The factor clipping applied to the gradient (1 when none).'],
    },
  },
  {
    name: 'LastUpdate',
    method: 'Trainer.lastUpdate',
    doc: 'What the last update computed, for teaching: the rollout, the advantages and the losses (trainer.lastUpdate()).',
    sample: ({ trainer }) => trainer.lastUpdate?.() ?? undefined,
    fields: {
      n_envs: ['number', 'Envs in the rollout.'],
      n_steps: ['number | null', 'Steps in each env; null when the update learned from whole episodes (advantage "mc" or "mc_baseline").'],
      episode_lengths: ['Uint32Array | null', 'With advantage "mc" or "mc_baseline": each env\'s episode length, the per-sample arrays holding env 0\'s episode, then env 1\'s, …; null for a rollout of n_steps.'],
      gamma: ['number', 'The discount used.'],
      gae_lambda: ['number', 'GAE\'s λ used.'],
      obs: ['Float32Array', `s_t, 4 numbers ${PER_SAMPLE}.`],
      actions: ['Float32Array', `a_t (0 left, 1 right), ${PER_SAMPLE}.`],
      rewards: ['Float32Array', `r_t, ${PER_SAMPLE}.`],
      terminated: ['Float32Array', `1 where the pole fell, else 0, ${PER_SAMPLE}.`],
      truncated: ['Float32Array', `1 where the time limit cut the episode, else 0, ${PER_SAMPLE}.`],
      values: ['Float32Array', `V(s_t) as recorded in the rollout, ${PER_SAMPLE}.`],
      next_values: ['Float32Array', `V(s_{t+1}) the bootstrap used, ${PER_SAMPLE}.`],
      deltas: ['Float32Array', `δ_t = r_t + γ V(s_{t+1}) − V(s_t) (masked), ${PER_SAMPLE}.`],
      advantages: ['Float32Array', `Â_t before normalisation (GAE's, or G_t, or G_t − V(s_t)), ${PER_SAMPLE}.`],
      normalized_advantages: ['Float32Array', `What the policy loss used (= advantages when the config does not normalise), ${PER_SAMPLE}.`],
      returns: ['Float32Array', `The critic's targets: Â_t + V(s_t), or G_t for whole episodes, ${PER_SAMPLE}.`],
      log_probs: ['Float32Array', `log π(a_t|s_t), ${PER_SAMPLE}.`],
      entropies: ['Float32Array', `The policy's entropy at s_t, ${PER_SAMPLE}.`],
      losses: ['UpdateLosses', 'The loss terms.'],
      value_step_losses: ['number[]', 'Each value step\'s loss when critic_updates > 1, else [].'],
    },
  },
  {
    name: 'StateMapSpec',
    doc: 'Which slice of the state space trainer.stateMap(spec) evaluates; every key is optional ({} for the defaults).',
    sample: () => undefined,
    fields: {
      plane: ['"theta" | "x"', '"theta" (default): θ across, θ̇ up, x and ẋ fixed; "x": x across, ẋ up, θ and θ̇ fixed.'],
      fixed: ['[number, number]', 'The two coordinates held fixed (default [0, 0]).'],
      size: ['number', 'Cells per side, a whole number 2 to 128 (default 64).'],
    },
    optionalKeys: true,
  },
  {
    name: 'StateMap',
    method: 'Trainer.stateMap',
    doc: 'V(s) and π(right|s) of the current network over a grid of states (trainer.stateMap()); row-major, row 0 at the low end of y.',
    sample: ({ trainer }) => trainer.stateMap?.({ size: 2 }) ?? undefined,
    fields: {
      plane: ['"theta" | "x"', 'The plane evaluated.'],
      size: ['number', 'Cells per side.'],
      x_range: ['[number, number]', 'The horizontal axis\'s first and last cell centres.'],
      y_range: ['[number, number]', 'The vertical axis\'s first and last cell centres.'],
      value: ['Float32Array', 'V(s), size*size, index row*size + col.'],
      p_right: ['Float32Array', 'π(right|s), size*size, index row*size + col.'],
    },
  },
  {
    name: 'FrameBounds',
    doc: 'How much of each part a Session\'s frame holds (frameLayout().bounds).',
    sample: ({ layout }) => layout.bounds,
    fields: {
      series: ['number', 'The most points a chart series holds over the whole run, besides its open bucket\'s two.'],
      scatter: ['number', 'The most scatter rows: the newest.'],
      trace: ['number', 'The most trace rows waiting for the next frame: the newest.'],
    },
  },
  {
    name: 'FrameLayout',
    doc: 'The columns of a Session\'s frames, and how much they hold (frameLayout()).',
    sample: ({ layout }) => layout,
    fields: {
      metrics: ['string[]', 'The names of Frame.metrics\'s columns after x = global_step: each charted metric, then "sps".'],
      episodes: ['string[]', 'The names of Frame.episodes\'s and Frame.compare\'s columns after x: "reward", "mean100".'],
      trace: ['string[]', 'The columns of a row of Frame.trace and of addTrace (traceColumns()).'],
      bounds: ['FrameBounds', 'How much of each part a frame holds.'],
    },
  },
  {
    name: 'Frame',
    doc: 'Everything new since the last frame (session.frame()). A part that has not changed is null, and the page keeps what it has; every array is fresh, so it can be transferred.',
    sample: ({ frame }) => frame,
    fields: {
      metrics: ['Float64Array[] | null', 'The columns [x, ...frameLayout().metrics] over the whole run, min/max downsampled: x is global_step, sps env steps per second.'],
      episodes: ['Float64Array[] | null', 'The columns [x, ...frameLayout().episodes] of the run\'s finished episodes, x the global step of the update each ended in.'],
      compare: ['Float64Array[] | null', 'The same of the companion\'s episodes; null without a companion.'],
      scatter: ['Float32Array | null', 'The newest value-vs-return rows [G_t, V(s_t), completed, episode], oldest first.'],
      scatterEv: ['number | null', 'The explained variance of the scatter\'s V(s_t) for its G_t, NaN when the returns do not vary; null when scatter is.'],
      trace: ['Float32Array', 'Env 0\'s rows of frameLayout().trace since the last frame, from training or addTrace (possibly none).'],
      latest: ['Float64Array | null', 'The run\'s metricsArray() after its last update, in described().names order.'],
      compareLatest: ['Float64Array | null', 'The companion\'s metricsArray() after its last update, in described().compare.names order.'],
      sps: ['number', 'Env steps per second of wall-clock training at the last update; NaN before a whole window, or for step().'],
    },
  },
  {
    name: 'DescribedRun',
    doc: 'One run of a Session, as described() tells it.',
    sample: ({ described }) => described.compare,
    fields: {
      config: ['Config', 'Its full config.'],
      names: ['string[]', 'Its metricNames(): the scalars of metricNames(), then each layer\'s gradient norms.'],
      metrics: ['Float64Array', 'Its metricsArray(), in names\' order (a null metric is NaN).'],
    },
  },
  {
    name: 'Described',
    extends: 'DescribedRun',
    doc: 'A Session\'s run and its companion (session.described()).',
    sample: ({ described }) => described,
    fields: {
      loadNote: ['string | null', 'Its loadNote(): for a run resumed from a checkpoint of an older version, what of it starts afresh; null otherwise.'],
      compare: ['DescribedRun | null', 'The companion trained beside it; null for none.'],
    },
  },
  {
    name: 'Trained',
    doc: 'What session.train() trained, undrawn: the run\'s latest metrics, the episodes it finished on the way, in order, and the pg_variance readings it took.',
    sample: ({ trained }) => trained,
    fields: {
      latest: ['Float64Array', 'The run\'s metricsArray() after its last update.'],
      steps: ['Float64Array', 'For each finished episode, the global step of the update it ended in.'],
      rewards: ['Float64Array', 'Each finished episode\'s return.'],
      pg_steps: ['Float64Array', 'For each update that measured pg_variance (every diagnostics_every-th), its global step.'],
      pg_variance: ['Float64Array', 'That update\'s pg_variance, beside its step in pg_steps.'],
    },
  },
];

// The documented keys of a shape, its base's too.
export function shapeKeys(shape) {
  const base = shape.extends ? shapeKeys(SHAPES.find((s) => s.name === shape.extends)) : [];
  return [...base, ...Object.keys(shape.fields)];
}

export function shapeDocs(shape) {
  let out = `/** ${shape.doc} */\nexport interface ${shape.name}${shape.extends ? ` extends ${shape.extends}` : ''} {\n`;
  for (const [key, [type, doc]] of Object.entries(shape.fields)) out += `  /** ${doc} */\n  ${key}${shape.optionalKeys ? '?' : ''}: ${type};\n`;
  return `${out}}\n\n`;
}

const OBS = 'obs: Float32Array | ArrayLike<number>';
const FORWARD = '{ probs: Float32Array; values: Float32Array }';
// The clock a Session reads: ms, as () => performance.now().
const CLOCK = 'now: () => number';

// What run_methods! in src/wasm.rs gives both Trainer and Session, refined alike.
const RUN_METHODS = {
  forward: { params: OBS, returns: FORWARD },
  loadWeights: { params: 'json: string' },
  lastUpdate: { returns: 'LastUpdate | null' },
  loadNote: { returns: 'string | null' },
  stateMap: { params: 'spec: StateMapSpec', returns: 'StateMap' },
};
const runMethods = (cls) => Object.fromEntries(Object.entries(RUN_METHODS).map(([name, r]) => [`${cls}.${name}`, r]));

// "Class.method" or a free function's name → {params?, returns?}.
export const REFINE = {
  configFields: { returns: 'ConfigField[]' },
  metricNames: { returns: 'MetricName[]' },
  presetNames: { returns: 'PresetName[]' },
  presetConfig: { params: 'name: PresetName', returns: 'Config' },
  validateConfig: { params: 'obj: ConfigInput', returns: 'Config' },
  checkConfig: { params: 'obj: ConfigInput', returns: '{ config: Config | null; errors: Record<string, string> }' },
  traceColumns: { returns: 'string[]' },
  frameLayout: { returns: 'FrameLayout' },
  'CartPole.constructor': { params: 'seed: number' },
  'CartPole.step': { params: 'action: 0 | 1', returns: '{ obs: Float32Array; reward: number; terminated: boolean; truncated: boolean }' },
  'CartPole.setState': { params: 'state: ArrayLike<number>' },
  'Network.constructor': { params: 'config: Partial<Pick<Config, "architecture" | "hidden_dim" | "shared_dim" | "separate_dim" | "activation" | "seed">>' },
  'Network.forward': { params: OBS, returns: FORWARD },
  'Network.loadWeights': { params: 'json: string' },
  'Trainer.constructor': { params: 'config: ConfigInput' },
  'Trainer.update': { returns: 'Metrics' },
  'Trainer.train': { params: 'env_steps: number', returns: 'Metrics' },
  'Trainer.metrics': { returns: 'Metrics' },
  'Trainer.metricNames': { returns: 'string[]' },
  'Trainer.config': { returns: 'Config' },
  'Trainer.fromCheckpoint': { params: 'json: string' },
  'Trainer.envState': { params: 'i: number' },
  ...runMethods('Trainer'),
  'Session.constructor': { params: 'config: ConfigInput, compare?: number | null' },
  'Session.fromCheckpoint': { params: 'json: string' },
  'Session.described': { returns: 'Described' },
  'Session.advance': { params: `due: number, budget_ms: number, ${CLOCK}` },
  'Session.restartSpeed': { params: 'now_ms: number' },
  'Session.addTrace': { params: 'rows: Float32Array | ArrayLike<number>' },
  'Session.frame': { returns: 'Frame | null' },
  'Session.train': { params: `env_steps: number, budget_ms: number, ${CLOCK}`, returns: 'Trained' },
  ...runMethods('Session'),
};
