// Settings another setting makes moot: they stay in the config, so full
// configs, checkpoints and links keep working, but the form greys them out
// and its doc says why.

// The advantage estimates that learn from one whole episode per env (the
// learner's AdvantageKind::whole_episodes).
const WHOLE_EPISODES = new Set(['mc', 'mc_baseline']);

// name → why it does not apply, for the form's values.
export function mootFields(values) {
  const moot = new Map();
  if (WHOLE_EPISODES.has(values.advantage)) {
    const why = `advantage "${values.advantage}" learns from one whole episode per env, not from rollouts of n_steps`;
    moot.set('n_steps', why);
    moot.set('gae_lambda', why);
  }
  return moot;
}
