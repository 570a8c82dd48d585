// The settings panel: one labelled control per config field from
// configFields(), its doc behind a "?" button (tap, click or keyboard; a
// tooltip too), its error next to it.

import { parseFieldValue, formatFieldValue } from './fields.js';

// Fields the bar above the panel already controls.
const OWN_CONTROLS = new Set(['seed', 'preset']);

export class SettingsPanel {
  // container: where the fields go; onInput(): called after every edit.
  constructor(container, fields, idPrefix, onInput) {
    this.fields = fields.filter((f) => !OWN_CONTROLS.has(f.name));
    this.rows = new Map();
    container.replaceChildren();
    for (const field of this.fields) {
      const row = fieldRow(field, `${idPrefix}-${field.name}`);
      row.input.addEventListener(field.type === 'bool' || field.type === 'choice' ? 'change' : 'input', onInput);
      container.append(row.el);
      this.rows.set(field.name, row);
    }
  }

  get names() {
    return this.fields.map((f) => f.name);
  }

  // Text that did not parse (from an attribute or a link) is shown as typed,
  // so the field's error is next to it; a checkbox keeps its state.
  setValues(config) {
    for (const [name, row] of this.rows) {
      if (!(name in config)) continue;
      const value = config[name];
      if (row.field.type === 'bool') {
        if (typeof value === 'boolean') row.input.checked = value;
      } else {
        row.input.value = typeof value === 'string' ? value : formatFieldValue(row.field, value);
      }
    }
  }

  // Fields the host page chose to hide (the hide attribute).
  setHidden(names) {
    for (const [name, row] of this.rows) row.el.hidden = names.has(name);
  }

  // {values, errors}: what parses, and a message for each field that does not.
  read() {
    const values = {};
    const errors = {};
    for (const [name, row] of this.rows) {
      const raw = row.field.type === 'bool' ? row.input.checked : row.input.value;
      const parsed = parseFieldValue(row.field, raw);
      if ('error' in parsed) errors[name] = parsed.error;
      else values[name] = parsed.value;
    }
    return { values, errors };
  }

  showErrors(errors) {
    for (const [name, row] of this.rows) {
      const message = errors[name] ?? '';
      row.err.textContent = message;
      row.el.classList.toggle('invalid', message !== '');
      row.input.setAttribute('aria-invalid', String(message !== ''));
    }
  }

  // Greys out the fields `moot` names (name → why), the reason in their doc.
  setMoot(moot) {
    for (const [name, row] of this.rows) {
      const why = moot.get(name);
      row.el.classList.toggle('moot', why !== undefined);
      row.input.disabled = why !== undefined;
      const text = row.docText + (why === undefined ? '' : ` Greyed out: ${why}.`);
      row.doc.textContent = text;
      row.el.title = text;
    }
  }

  markChanged(names) {
    const changed = new Set(names);
    for (const [name, row] of this.rows) row.el.classList.toggle('changed', changed.has(name));
  }
}

function fieldRow(field, id) {
  const el = document.createElement('div');
  el.className = 'field';
  const label = document.createElement('label');
  label.htmlFor = id;
  label.textContent = field.name;
  let input;
  if (field.type === 'choice') {
    input = document.createElement('select');
    for (const choice of field.choices) input.append(new Option(choice, choice));
  } else {
    input = document.createElement('input');
    if (field.type === 'bool') {
      input.type = 'checkbox';
    } else {
      input.type = 'text';
      input.inputMode = field.type === 'int' ? 'numeric' : 'decimal';
      input.autocomplete = 'off';
      input.spellcheck = false;
      if (field.nullable) input.placeholder = 'off';
    }
  }
  input.id = id;
  input.name = field.name;
  const doc = document.createElement('p');
  doc.className = 'doc';
  doc.id = `${id}-doc`;
  doc.hidden = true;
  doc.textContent = field.doc + rangeText(field);
  const toggle = document.createElement('button');
  toggle.type = 'button';
  toggle.className = 'doc-toggle';
  toggle.textContent = '?';
  toggle.setAttribute('aria-label', `What is ${field.name}?`);
  toggle.setAttribute('aria-expanded', 'false');
  toggle.setAttribute('aria-controls', doc.id);
  toggle.addEventListener('click', () => {
    doc.hidden = !doc.hidden;
    toggle.setAttribute('aria-expanded', String(!doc.hidden));
  });
  const head = document.createElement('div');
  head.className = 'field-head';
  head.append(label, toggle);
  const err = document.createElement('span');
  err.className = 'err';
  err.id = `${id}-err`;
  err.setAttribute('aria-live', 'polite');
  input.setAttribute('aria-describedby', `${doc.id} ${err.id}`);
  const docText = field.doc + rangeText(field);
  el.title = docText;
  el.append(head, input, doc, err);
  return { el, input, err, field, doc, docText };
}

function rangeText(field) {
  if (field.accepts) return ` Accepts ${field.accepts}.`;
  if (field.min == null && field.max == null) return '';
  const lo = field.min ?? '−∞';
  const hi = field.max ?? '∞';
  return ` (${lo} … ${hi})`;
}
