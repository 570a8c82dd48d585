// A run as text for a link: the preset, the seed and every other config
// field, e.g. "preset=seed&seed=3&n_envs=8&...". Numbers are written as
// JavaScript writes them, the shortest text that reads back as the same
// double, so the link rebuilds the exact config and the run bit for bit.
// Naming every field makes the link independent of the presets' values:
// the preset only says which menu entry and note to show.
//
// Links made before this named only the fields that differed from the
// preset, so they replay their run only on the preset values of their day.

// The presets' version (the trainer's presetsVersion()) when links named
// only what differed from their preset.
export const DIFF_LINKS_PRESETS_VERSION = 1;

// The presets whose values have changed since then (the trainer's
// presets_version history: 2 gave critic-too-slow's critic 1e-6 instead of
// 1e-5; 3 retuned entropy-collapse and coupling-instability, whose remedies
// are built on them). A link naming only what differed from any other
// preset, or naming no preset at all (it then means fast, unchanged), still
// replays exactly.
export const CHANGED_SINCE_DIFF_LINKS = [
  'critic-too-slow',
  'entropy-collapse', 'entropy-collapse-fixed', 'coupling-instability', 'coupling-instability-fixed',
];

// config: the run's full config; preset: its preset's name; fields:
// configFields(). extra: further pairs (e.g. compare) appended as given.
export function encodeRun(config, preset, fields, extra = {}) {
  const params = new URLSearchParams();
  params.set('preset', preset);
  params.set('seed', String(config.seed));
  for (const field of fields) {
    if (field.name === 'seed') continue;
    const value = config[field.name];
    params.set(field.name, value === null ? 'off' : String(value));
  }
  for (const [name, value] of Object.entries(extra)) if (value != null) params.set(name, String(value));
  return params.toString();
}

// The [name, text] pairs of a URL hash or query ("#a=1&b=2", "?a=1").
export function decodePairs(text) {
  return [...new URLSearchParams(text.replace(/^[#?]/, ''))];
}

// Why a link's pairs cannot replay the run they were made from, or null if
// they can: a link that names every field replays whatever the presets are
// now; one that names only what differed from its preset, only on the
// preset values it was made with.
export function staleLink(pairs, fields, presetsVersion) {
  const named = new Set(pairs.map(([name]) => name));
  if (fields.every((f) => named.has(f.name)) || presetsVersion === DIFF_LINKS_PRESETS_VERSION) return null;
  const preset = pairs.find(([name]) => name === 'preset')?.[1];
  if (!CHANGED_SINCE_DIFF_LINKS.includes(preset)) return null;
  return `This link was made when the presets had other values (version ${DIFF_LINKS_PRESETS_VERSION}; now ${presetsVersion}) and names only the settings that differed from its preset, so it cannot replay its run exactly. Its settings are in the form on today's presets; nothing was started.`;
}
