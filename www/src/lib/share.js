// A run as text for a link: the preset, the seed and every field that differs
// from the preset, e.g. "preset=seed&seed=3&entropy_coef=0.05". Numbers are
// written as JavaScript writes them, the shortest text that reads back as the
// same double, so the link rebuilds the exact config and the run bit for bit.

// config: the run's full config; preset: its preset's name and full config;
// fields: configFields(). extra: further pairs (e.g. compare) appended as given.
export function encodeRun(config, preset, presetConfig, fields, extra = {}) {
  const params = new URLSearchParams();
  params.set('preset', preset);
  params.set('seed', String(config.seed));
  for (const field of fields) {
    if (field.name === 'seed' || !(field.name in config)) continue;
    const value = config[field.name];
    if (Object.is(value, presetConfig[field.name])) continue;
    params.set(field.name, value === null ? 'off' : String(value));
  }
  for (const [name, value] of Object.entries(extra)) if (value != null) params.set(name, String(value));
  return params.toString();
}

// The [name, text] pairs of a URL hash or query ("#a=1&b=2", "?a=1").
export function decodePairs(text) {
  return [...new URLSearchParams(text.replace(/^[#?]/, ''))];
}
