// Turning the settings form into a config object. A field is a
// configFields() entry as the worker hands it over (worker/catalog.js):
// {name, type, default, min?, max?, choices?, nullable, accepts, doc}, its
// type one of int, float, bool and choice.

// Parses what the user typed for one field. Returns {value} or {error}; the
// ranges are left to validateConfig so there is one source of truth for them.
export function parseFieldValue(field, raw) {
  const { name, type } = field;
  if (type === 'bool') {
    if (typeof raw === 'boolean') return { value: raw };
    if (raw === 'true' || raw === 'false') return { value: raw === 'true' };
    return { error: `${name} must be true or false, got "${raw}"` };
  }
  if (type === 'choice') {
    if (field.choices.includes(raw)) return { value: raw };
    return { error: `${name} must be one of ${field.choices.map((c) => `"${c}"`).join(', ')}, got "${raw}"` };
  }
  const text = String(raw).trim();
  // A nullable field (e.g. an optional schedule) is off when left empty.
  if (field.nullable && (text === '' || text === 'null' || text === 'off')) return { value: null };
  if (type === 'int') {
    if (!/^[+-]?\d+$/.test(text)) return { error: `${name} must be a whole number, got "${text}"` };
    return { value: Number(text) };
  }
  if (type === 'float') {
    const value = text === '' ? NaN : Number(text);
    if (!Number.isFinite(value)) return { error: `${name} must be a number, got "${text}"` };
    return { value };
  }
  return { error: `${name} has an unknown field type "${type}"` };
}

// Names of the fields (configFields() entries) whose values differ between
// two config objects. The learner keeps float settings as doubles and reports
// them unchanged, so equal means exactly equal.
export function changedFields(a, b, fields) {
  return fields.filter((f) => a[f.name] !== b[f.name]).map((f) => f.name);
}

// How a field's value is shown in its input: the shortest text that reads
// back as the same double, so a form that is not edited reproduces its run
// bit for bit.
export function formatFieldValue(field, value) {
  if (value === null || value === undefined) return '';
  return String(value);
}
