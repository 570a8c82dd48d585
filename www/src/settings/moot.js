// Settings another setting makes moot: they stay in the config, so full
// configs, checkpoints and links keep working, but the form greys them out
// and its doc says why. Which, and when, the learner says: a configFields()
// entry's moot_when is {key, values, why}.

// name → why it does not apply, for the form's values and the fields.
export function mootFields(values, fields) {
  const moot = new Map();
  for (const { name, moot_when: when } of fields) {
    if (when && when.values.includes(values[when.key])) moot.set(name, `${when.key} "${values[when.key]}" ${when.why}`);
  }
  return moot;
}
