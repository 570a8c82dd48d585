// Fuzzes the page's pure parsers in Node: URL hashes and share links
// (share/link-hash.js), element attributes (settings/pairs.js,
// elements/layout.js), the form's field text (settings/fields.js) and its
// state machine (settings/form-state.js), the compare attribute
// (compare/comparisons.js), on the real configFields() and checked by the real
// validator. None may throw on any text; what they reject is named; what they
// accept comes back exactly; nothing touches Object.prototype.
// Run: node www/test/fuzz/parsers.mjs [--cases 100000] [--seed 0]
import { readFileSync } from 'node:fs';
import { initSync, configFields, checkConfig, presetNames, presetsVersion } from '../../pkg/a2c_playground.js';
import { configFromPairs, isConfigName, unknownAttributes } from '../../src/settings/pairs.js';
import { layoutFrom, parseList, CHARTS, PANELS, CONTROLS } from '../../src/elements/layout.js';
import { ELEMENT_ATTRIBUTES } from '../../src/elements/element-attributes.js';
import { encodeRun, decodePairs, partialLinkNote, unknownLinkKeys, unknownLinkKeysMessage } from '../../src/share/link-hash.js';
import { parseFieldValue, formatFieldValue } from '../../src/settings/fields.js';
import { normalizeField } from '../../src/worker/catalog.js';
import { FormState } from '../../src/settings/form-state.js';
import { parseCompare, compareText, COMPARISONS } from '../../src/compare/comparisons.js';
import { PROTOTYPE_KEYS, setOwn } from './gen.js';
import { Broken, clip, fuzz, options } from './run.js';

initSync({ module: readFileSync(new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url)) });

const FIELDS = configFields().map(normalizeField);
const NAMES = FIELDS.map((f) => f.name);
const PAIR_NAMES = [...NAMES, 'preset', 'sync-hash', 'controls', 'charts', 'hide', 'class', 'id', 'compare'];
const PROTOTYPE_BEFORE = Object.getOwnPropertyNames(Object.prototype).join();

// Nothing a parser did may have added to every object.
function unpolluted() {
  if (Object.getOwnPropertyNames(Object.prototype).join() !== PROTOTYPE_BEFORE || ({}).polluted !== undefined) {
    throw new Broken('Object.prototype was changed');
  }
}

// A valid value of each field, at the edges of its type.
function validValue(g, field) {
  if (field.nullable && g.chance(0.2)) return null;
  switch (field.type) {
    case 'bool': return g.chance(0.5);
    case 'choice': return g.pick(field.choices);
    case 'int': return g.chance(0.3) ? field.max : field.min + g.below(Math.min(field.max - field.min + 1, 1000));
    default: {
      const x = g.chance(0.3) ? g.pick([field.max, 5e-324, 1e-300, 0.1 + 0.2, 1 / 3]) : g.uniform(field.min, field.max);
      return x > field.min || (x === field.min && !field.min_exclusive) ? x : field.max;
    }
  }
}

const validConfig = (g) => Object.fromEntries(FIELDS.map((f) => [f.name, validValue(g, f)]));

// A pair's text: a field's valid text, an edge or random string, or a near miss.
function text(g) {
  if (g.chance(0.4)) {
    const f = g.pick(FIELDS);
    return formatFieldValue(f, validValue(g, f));
  }
  return g.chance(0.5) ? g.string() : g.mutateText(String(g.number()));
}

function randomPairs(g) {
  return Array.from({ length: g.below(8) }, () => [g.key(PAIR_NAMES), text(g)]);
}

// Every pair that names a config field or the preset is in the config,
// with the last such pair's value, parsed or as its text.
function configHoldsPairs(pairs, config) {
  if (Object.getPrototypeOf(config) !== Object.prototype) throw new Broken('the config object has another prototype');
  const last = new Map(pairs.filter(([name]) => name === 'preset' || isConfigName(name, NAMES)));
  for (const [name, raw] of last) {
    if (!Object.hasOwn(config, name)) throw new Broken(`the pair ${clip(JSON.stringify(name))} is missing from the config`);
    const field = FIELDS.find((f) => f.name === name);
    const parsed = field ? parseFieldValue(field, field.type === 'bool' ? raw.trim() : raw) : { error: '' };
    const want = 'error' in parsed ? raw : parsed.value;
    if (!Object.is(config[name], want)) throw new Broken(`${name}: ${clip(JSON.stringify(raw))} became ${clip(JSON.stringify(config[name]))}`);
  }
  for (const name of Object.keys(config)) if (!last.has(name)) throw new Broken(`the config has ${clip(name)}, which no pair gave`);
  unpolluted();
}

// A URL hash: a share link of a valid run, broken in its text, or any text.
function hash(g) {
  let link = encodeRun(validConfig(g), g.pick(presetNames()), FIELDS, { compare: g.chance(0.2) ? g.below(5) : null });
  if (g.chance(0.3)) link += `&${encodeURIComponent(g.key(PAIR_NAMES))}=${encodeURIComponent(text(g))}`;
  if (g.chance(0.1)) link = `${g.pick(PROTOTYPE_KEYS)}=1&${link}`;
  const input = g.chance(0.7) ? `#${g.mutateText(link)}` : g.pick(['', '#', '?', '#&&', '#=', '#%', '#a=%zz']) + g.string();
  const pairs = decodePairs(input);
  if (!pairs.every((p) => p.length === 2 && typeof p[0] === 'string' && typeof p[1] === 'string')) throw new Broken('decodePairs gave no [name, text] pairs');
  configHoldsPairs(pairs, configFromPairs(pairs, FIELDS));
  const note = partialLinkNote(pairs, FIELDS, g.chance(0.5) ? presetsVersion() : 1 + g.below(3));
  if (note !== null && (typeof note !== 'string' || note.includes('\n'))) throw new Broken('partialLinkNote gave neither null nor one line');
  const unknown = unknownLinkKeys(pairs, FIELDS);
  if (unknown.some((name) => NAMES.includes(name) || name.includes('_'))) throw new Broken('unknownLinkKeys named a field, or a name the validator names');
  if (unknown.length > 0 && !unknownLinkKeysMessage(unknown, FIELDS).includes(`"${unknown[0]}"`)) throw new Broken('the message does not name the key');
  return 'accepted';
}

// A share link of a valid run gives back that run, bit for bit.
function shareRoundTrip(g) {
  const config = validConfig(g);
  const preset = g.pick(presetNames());
  const pairs = decodePairs(`#${encodeRun(config, preset, FIELDS)}`);
  const back = configFromPairs(pairs, FIELDS);
  for (const f of FIELDS) {
    if (!Object.is(back[f.name], config[f.name]) && !(back[f.name] === 0 && config[f.name] === 0)) {
      throw new Broken(`${f.name}: ${config[f.name]} came back as ${back[f.name]}`);
    }
  }
  if (back.preset !== preset) throw new Broken('the preset did not come back');
  if (partialLinkNote(pairs, FIELDS, presetsVersion()) !== null) throw new Broken('a link naming every field is called partial');
  if (unknownLinkKeys(pairs, FIELDS).length > 0) throw new Broken('a share link has a key that is no setting');
  return 'accepted';
}

// The element's attributes: config pairs, and the layout ones.
function attributes(g) {
  configHoldsPairs(...(() => {
    const pairs = randomPairs(g);
    return [pairs, configFromPairs(pairs, FIELDS)];
  })());
  const layoutText = (names) => (g.chance(0.3) ? null : g.chance(0.5) ? g.mutateText(Array.from({ length: g.below(4) }, () => g.pick(names)).join(',')) : g.string());
  const given = { controls: g.chance(0.5) ? g.pick([...CONTROLS, null]) : layoutText(CONTROLS), charts: layoutText(CHARTS), hide: layoutText([...PANELS, ...NAMES]) };
  const { panels, fields, errors } = layoutFrom(given, NAMES);
  for (const p of panels) if (!PANELS.includes(p)) throw new Broken(`layoutFrom hides ${p}, no panel`);
  for (const f of fields) if (!NAMES.includes(f)) throw new Broken(`layoutFrom hides ${f}, no field`);
  for (const e of errors) if (!/^(controls|charts|hide)\b/.test(e)) throw new Broken(`a layout error names no attribute: ${clip(e)}`);
  const named = unknownAttributes(randomPairs(g).map(([name]) => name), ELEMENT_ATTRIBUTES, NAMES);
  const taken = new Set([...NAMES, ...ELEMENT_ATTRIBUTES.map((a) => a.name), 'id', 'class']);
  if (named.some((name) => taken.has(name) || name.includes('_'))) throw new Broken(`unknownAttributes named one the element takes: ${clip(named.join(' '))}`);
  unpolluted();
  return errors.length > 0 ? 'rejected' : 'accepted';
}

function list(g) {
  const allowed = g.chance(0.5) ? CHARTS : PANELS;
  const input = g.chance(0.5) ? g.mutateText(allowed.slice(0, g.below(4)).join(', ')) : g.string();
  const r = parseList(input, allowed, 'charts');
  if (r.error !== undefined) {
    if (!r.error.startsWith('charts: ')) throw new Broken(`parseList: the error names no attribute: ${clip(r.error)}`);
    return 'rejected';
  }
  for (const n of r.names) if (!allowed.includes(n)) throw new Broken(`parseList accepted ${n}`);
  return 'accepted';
}

// The compare attribute's text: a choice it accepts writes back as text that
// reads as the same choice; what it rejects is named.
function compare(g) {
  const words = ['none', '0', '', 'a3c', ...COMPARISONS.map((c) => c.name), String(1 + g.below(64))];
  const input = g.chance(0.5) ? g.mutateText(g.pick(words)) : g.chance(0.5) ? g.pick(words) : g.string();
  const r = parseCompare(input, 64);
  if (r.error !== undefined) {
    if (!r.error.startsWith('compare: ')) throw new Broken(`parseCompare: the error names no attribute: ${clip(r.error)}`);
    return 'rejected';
  }
  const again = parseCompare(compareText(r.value) ?? '', 64);
  if (JSON.stringify(again.value) !== JSON.stringify(r.value)) throw new Broken(`compare ${clip(JSON.stringify(input))} read back as ${JSON.stringify(again)}`);
  if (r.value && !COMPARISONS.some((c) => c.name === r.value.name)) throw new Broken(`compare accepted ${r.value.name}`);
  unpolluted();
  return 'accepted';
}

// A field's text: the formatted valid value reads back exactly; other text
// reads as a value of the field's type, or an error naming the field.
function fieldText(g) {
  const field = g.pick(FIELDS);
  if (g.chance(0.3)) {
    const v = validValue(g, field);
    const back = parseFieldValue(field, formatFieldValue(field, v));
    if (!Object.is(back.value, v)) throw new Broken(`${field.name}: ${v} formatted and read back as ${JSON.stringify(back)}`);
    return 'accepted';
  }
  const raw = field.type === 'bool' && g.chance(0.2) ? g.chance(0.5) : g.chance(0.5) ? text(g) : g.mutateText(formatFieldValue(field, validValue(g, field)));
  const r = parseFieldValue(field, raw);
  if ('error' in r) {
    if (!r.error.startsWith(`${field.name} `)) throw new Broken(`the error names no field: ${clip(r.error)}`);
    return 'rejected';
  }
  const v = r.value;
  const typed = { bool: typeof v === 'boolean', choice: field.choices?.includes(v), int: Number.isInteger(v), float: Number.isFinite(v) }[field.type];
  if (!typed && !(field.nullable && v === null)) throw new Broken(`${field.name}: read ${clip(JSON.stringify(raw))} as ${clip(String(v))}`);
  return 'accepted';
}

// The form checked by the real validator: every wrong field is an error,
// text that did not parse stays one, and an invalid form has no config.
async function form(g) {
  const state = new FormState((c) => Promise.resolve(checkConfig(c)), FIELDS);
  const pairs = randomPairs(g).filter(([name]) => NAMES.includes(name) || name === 'preset');
  const settings = {};
  const syntaxErrors = {};
  for (const [name, raw] of pairs) {
    const field = FIELDS.find((f) => f.name === name);
    const r = field ? parseFieldValue(field, raw) : { value: raw };
    setOwn(settings, name, r.value);
    if ('error' in r) setOwn(syntaxErrors, name, r.error);
  }
  if (!(await state.edit(settings, syntaxErrors))) throw new Broken('a lone edit was superseded');
  const { errors } = await state.settled();
  for (const name of Object.keys(syntaxErrors)) if (errors[name] !== syntaxErrors[name]) throw new Broken(`the syntax error of ${name} is lost`);
  if (state.invalid !== (Object.keys(errors).length > 0) || (state.invalid && state.config !== null)) throw new Broken('an invalid form has a config');
  // An unknown preset is said in its own words; any other wrong field asks to fix the highlighted ones.
  const said = state.status(null);
  if (state.invalid && !(said.startsWith('Fix') || (errors.preset && said === errors.preset))) throw new Broken('an invalid form does not say so');
  return state.invalid ? 'rejected' : 'accepted';
}

const TARGETS = [
  ['URL hash (decodePairs, configFromPairs)', 25, hash],
  ['share link round trip (encodeRun)', 10, shareRoundTrip],
  ['attributes (configFromPairs, layoutFrom)', 25, attributes],
  ['parseList', 10, list],
  ['compare (parseCompare)', 5, compare],
  ['field text (parseFieldValue)', 20, fieldText],
  ['FormState.edit', 5, form],
];

const ok = await fuzz('page parser (Node)', TARGETS, options(process.argv.slice(2), 100000));
process.exitCode = ok ? 0 : 1;
