// A run as text for a link: the preset, the seed and every other config
// field, e.g. "preset=seed&seed=3&n_envs=8&...". Numbers are written as
// JavaScript writes them, the shortest text that reads back as the same
// double, so the link rebuilds the exact config and the run bit for bit.
// Naming every field makes the link independent of the presets' values:
// the preset only says which menu entry and note to show.
//
// Links made before this named only the fields that differed from the
// preset, as hand-written links do: they start today's preset values, and
// the page says so.

import { isConfigName } from '../settings/pairs.js';

// The presets' version (the trainer's presetsVersion()) when links named
// only what differed from their preset.
export const DIFF_LINKS_PRESETS_VERSION = 1;

// The presets whose values have changed since then (the trainer's
// presets_version history: 2 gave critic-too-slow's critic 1e-6 instead of
// 1e-5; 3 retuned entropy-collapse and coupling-instability, whose remedies
// are built on them; 4 gave coupling-instability 64 envs). A link of that time naming only what differed from
// any other preset, or naming no preset at all (it then means fast,
// unchanged), still replays exactly.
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

// The keys a link takes besides the config fields.
export const LINK_KEYS = ['preset', 'seed', 'compare', 'seeds'];

// The keys of a link's pairs that are neither one of LINK_KEYS nor a config
// name (isConfigName): a name with "_" goes to the validator as a config
// field, and it names that one itself.
export function unknownLinkKeys(pairs, fields) {
  const names = fields.map((f) => f.name);
  return [...new Set(pairs.map(([name]) => name))].filter((name) => !LINK_KEYS.includes(name) && !isConfigName(name, names));
}

export function unknownLinkKeysMessage(unknown, fields) {
  const list = unknown.map((name) => `"${name}"`).join(', ');
  return `This link's ${list} ${unknown.length === 1 ? 'is not a setting' : 'are not settings'}: a link takes ${LINK_KEYS.join(', ')} and the config fields (${fields.map((f) => f.name).join(', ')}). Nothing was started.`;
}

// What a link that names only some config fields starts: the fields it
// names on today's values of its preset ("fast" when it names none), said in
// one line; null for a link that names every field, which replays its run
// whatever the presets are now.
export function partialLinkNote(pairs, fields, presetsVersion) {
  const named = new Set(pairs.map(([name]) => name));
  const missing = fields.filter((f) => !named.has(f.name));
  if (missing.length === 0) return null;
  const preset = pairs.find(([name]) => name === 'preset')?.[1] ?? 'fast';
  const retuned = CHANGED_SINCE_DIFF_LINKS.includes(preset) && presetsVersion > DIFF_LINKS_PRESETS_VERSION
    ? ` It has been retuned since version ${DIFF_LINKS_PRESETS_VERSION}, so a run this link gave then may differ.`
    : '';
  return `This link names ${fields.length - missing.length} of the ${fields.length} settings; the other ${missing.length} are today's "${preset}" preset (presets version ${presetsVersion}).${retuned}`;
}
