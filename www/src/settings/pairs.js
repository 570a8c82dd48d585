// The element's attributes, embed.html's URL parameters and a share link's
// hash all name settings the same way: config fields by their own names
// (entropy_coef="0.05"), plus a few of the element's own. This turns such
// name → text pairs into values and error messages, before the validator
// (in the worker) has the last word.

import { parseFieldValue } from './fields.js';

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

// HTML's own attributes, which the elements take besides their tables'.
const HTML_ATTRIBUTES = new Set([
  'id', 'class', 'style', 'title', 'lang', 'dir', 'hidden', 'tabindex', 'accesskey', 'autocapitalize', 'autofocus',
  'contenteditable', 'draggable', 'enterkeyhint', 'exportparts', 'inert', 'inputmode', 'is', 'itemid', 'itemprop',
  'itemref', 'itemscope', 'itemtype', 'nonce', 'part', 'popover', 'role', 'slot', 'spellcheck', 'translate',
]);
const HTML_PREFIXES = /^(data-|aria-|on)/;

// The attribute names an element with attribute table `table`
// (elements/element-attributes.js) does not take: none of the table's, not
// HTML's, and no config name (isConfigName: a field, or a name with "_",
// which goes to the validator, and it names that one itself).
export function unknownAttributes(names, table, fieldNames) {
  const own = new Set(table.map((a) => a.name));
  return names.filter((name) => !own.has(name) && !HTML_ATTRIBUTES.has(name) && !HTML_PREFIXES.test(name) && !isConfigName(name, fieldNames));
}

export function unknownAttributesMessage(tag, unknown, table) {
  const list = unknown.map((name) => `"${name}"`).join(', ');
  return `<${tag}> takes no attribute ${list}: it takes ${table.map((a) => a.name).join(', ')}, each config field by its name (e.g. n_envs, lr) and HTML's own (id, class, style, data-*, aria-*, …). ${unknown.length === 1 ? 'It is' : 'They are'} ignored.`;
}
