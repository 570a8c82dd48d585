// What the core API's declarations say beyond wasm-bindgen's: the shapes of
// the objects it returns that no table describes, each key documented once
// here and checked by types.mjs against a live sample, and the parameter and
// return types that replace wasm-bindgen's `any`.

const PER_SAMPLE = 'per sample, step-major (index t*n_envs + e), or episode after episode when episode_lengths is set';

export const SHAPES = [
  {
    name: 'UpdateLosses',
    doc: 'The loss terms of an update (LastUpdate.losses).',
    sample: (trainer) => trainer.lastUpdate?.()?.losses,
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
    sample: (trainer) => trainer.lastUpdate?.() ?? undefined,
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
    sample: (trainer) => trainer.stateMap?.({ size: 2 }) ?? undefined,
    fields: {
      plane: ['"theta" | "x"', 'The plane evaluated.'],
      size: ['number', 'Cells per side.'],
      x_range: ['[number, number]', 'The horizontal axis\'s first and last cell centres.'],
      y_range: ['[number, number]', 'The vertical axis\'s first and last cell centres.'],
      value: ['Float32Array', 'V(s), size*size, index row*size + col.'],
      p_right: ['Float32Array', 'π(right|s), size*size, index row*size + col.'],
    },
  },
];

export function shapeDocs(shape) {
  let out = `/** ${shape.doc} */\nexport interface ${shape.name} {\n`;
  for (const [key, [type, doc]] of Object.entries(shape.fields)) out += `  /** ${doc} */\n  ${key}${shape.optionalKeys ? '?' : ''}: ${type};\n`;
  return `${out}}\n\n`;
}

const OBS = 'obs: Float32Array | ArrayLike<number>';
const FORWARD = '{ probs: Float32Array; values: Float32Array }';

// "Class.method" or a free function's name → {params?, returns?}.
export const REFINE = {
  configFields: { returns: 'ConfigField[]' },
  metricNames: { returns: 'MetricName[]' },
  presetNames: { returns: 'PresetName[]' },
  presetConfig: { params: 'name: PresetName', returns: 'Config' },
  validateConfig: { params: 'obj: ConfigInput', returns: 'Config' },
  checkConfig: { params: 'obj: ConfigInput', returns: '{ config: Config | null; errors: Record<string, string> }' },
  traceColumns: { returns: 'string[]' },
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
  'Trainer.forward': { params: OBS, returns: FORWARD },
  'Trainer.loadWeights': { params: 'json: string' },
  'Trainer.fromCheckpoint': { params: 'json: string' },
  'Trainer.envState': { params: 'i: number' },
  'Trainer.lastUpdate': { returns: 'LastUpdate | null' },
  'Trainer.stateMap': { params: 'spec: StateMapSpec', returns: 'StateMap' },
};
