// The element's attributes, embed.html's URL parameters and a share link's
// hash all name settings the same way: config fields by their own names
// (entropy_coef="0.05"), plus a few of the element's own. This turns such
// name → text pairs into values and error messages, before the validator
// (in the worker) has the last word.

import { parseFieldValue } from './fields.js';

// What the `charts` attribute can list, and what `hide` can hide besides fields.
export const CHARTS = ['cartpole', 'reward', 'seeds', 'losses', 'entropy', 'grad_norm', 'sps', 'scatter', 'diagnostics', 'compare', 'maps', 'update'];
export const PANELS = [...CHARTS, 'controls', 'stats', 'policy', 'notes', 'share', 'settings', 'differences'];
export const CONTROLS = ['full', 'minimal', 'none'];

// HTML's own attributes never contain "_", config fields mostly do: such a
// name is passed to the validator, which names it and suggests the field meant.
export function isConfigName(name, fieldNames) {
  return fieldNames.includes(name) || name.includes('_');
}

// pairs: [name, text] (attributes or URL parameters); fields: configFields().
// Returns the config they give: preset, seed and each config field, parsed
// where the text parses. Text that does not parse, and names that are no
// field, stay text, for the validator to reject with its own message.
export function configFromPairs(pairs, fields) {
  const byName = new Map(fields.map((f) => [f.name, f]));
  const config = {};
  for (const [name, text] of pairs) {
    if (name === 'preset') {
      config.preset = text;
      continue;
    }
    if (!isConfigName(name, [...byName.keys()])) continue;
    const field = byName.get(name);
    const parsed = field ? parseFieldValue(field, field.type === 'bool' ? text.trim() : text) : { error: null };
    // Defined, not assigned: `config.__proto__ = text` would set no key, and
    // the validator could not reject a name it never sees.
    Object.defineProperty(config, name, { value: 'error' in parsed ? text : parsed.value, enumerable: true, writable: true, configurable: true });
  }
  return config;
}

// A comma list of names from `allowed`. Returns {names: Set} or {error}.
export function parseList(text, allowed, what) {
  const names = text.split(',').map((s) => s.trim()).filter((s) => s !== '');
  const wrong = names.filter((n) => !allowed.includes(n));
  if (wrong.length > 0) {
    return { error: `${what}: ${wrong.map((n) => `"${n}"`).join(', ')} ${wrong.length > 1 ? 'are' : 'is'} not one of ${allowed.join(', ')}` };
  }
  return { names: new Set(names) };
}

// The parts of the element to hide for its controls, charts and hide
// attributes (null when absent). Returns {panels: Set, fields: Set, errors:
// [message]}. The minimal level keeps the bar, trimmed to Train and Reset by
// the stylesheet, since without it nothing could start a run.
export function layoutFrom({ controls, charts, hide }, fieldNames) {
  const panels = new Set();
  const fields = new Set();
  const errors = [];
  const level = controls ?? 'full';
  if (!CONTROLS.includes(level)) errors.push(`controls must be one of ${CONTROLS.map((c) => `"${c}"`).join(', ')}, got "${controls}"`);
  if (level === 'minimal') for (const p of ['settings', 'share', 'policy', 'differences']) panels.add(p);
  if (level === 'none') for (const p of ['controls', 'settings', 'share', 'policy', 'differences']) panels.add(p);
  if (charts != null) {
    const shown = parseList(charts, CHARTS, 'charts');
    if (shown.error) errors.push(shown.error);
    else for (const c of CHARTS) if (!shown.names.has(c)) panels.add(c);
  }
  if (hide != null) {
    const hidden = parseList(hide, [...PANELS, ...fieldNames], 'hide (config fields or panels)');
    if (hidden.error) errors.push(hidden.error);
    else for (const name of hidden.names) (PANELS.includes(name) ? panels : fields).add(name);
  }
  return { panels, fields, errors };
}

// How many seeds "Run N seeds" trains (the `seeds` attribute), and the env
// steps each trains: each returns {value} or {error} naming what it reads.
export const MAX_SEEDS = 16;
export const SEED_BUDGET = { min: 1000, max: 10_000_000, initial: 50_000 };

export function parseSeedCount(text) {
  return wholeNumber(text, 1, MAX_SEEDS, 'seeds: expected how many seeds to run');
}

export function parseSeedBudget(text) {
  return wholeNumber(text, SEED_BUDGET.min, SEED_BUDGET.max, 'env steps per seed: expected how many each seed trains');
}

function wholeNumber(text, min, max, what) {
  const trimmed = String(text).trim().replaceAll(',', '');
  const value = /^\d+$/.test(trimmed) ? Number(trimmed) : NaN;
  if (value >= min && value <= max) return { value };
  return { error: `${what}, a whole number from ${min.toLocaleString('en-US')} to ${max.toLocaleString('en-US')}, got "${text}"` };
}
