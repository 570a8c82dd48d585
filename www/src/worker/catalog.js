// What the trainer tells the page once it has loaded (the 'loaded' push),
// in the shapes the page works with: its config fields and its presets' notes.

// configFields() describes each field as {name, type, default, min?, max?,
// choices?, nullable, accepts, doc}, spelling types as JSON Schema does
// (integer, number, boolean, string with choices); the page works with four
// short names: int, float, bool and choice.
const TYPE_NAMES = { integer: 'int', number: 'float', boolean: 'bool', string: 'choice' };

export function normalizeField(field) {
  const type = TYPE_NAMES[field.type] ?? field.type;
  if (type === 'choice' && !Array.isArray(field.choices)) throw new Error(`config field ${field.name}: type "${field.type}" needs a list of choices`);
  return { ...field, type };
}

// What the page says about a preset, from the trainer's presetNotes(): each
// preset's {name, title, summary, lesson}, where lesson is null or the
// failure mode it shows or cures ({symptom, cause, remedy, remedy_shows,
// failure_preset, remedy_preset}, shared by the failure preset and its remedy). The page
// gets one flat shape: {name, title, summary, symptom, cause, remedy,
// failure_preset, remedy_preset}, where remedy_preset is only set on the
// preset that shows the failure, since the remedy's own note has nothing
// further to apply, and failure_preset on both (null without a lesson).

export function normalizeNote({ name, title, summary, lesson }) {
  const text = (v) => (typeof v === 'string' && v.trim() !== '' ? v : null);
  return {
    name,
    title: text(title) ?? name,
    summary: text(summary),
    // Under "What you see": the failure's symptom, or what its remedy shows instead.
    symptom: text(lesson?.remedy_preset === name ? lesson.remedy_shows : lesson?.symptom),
    cause: text(lesson?.cause),
    remedy: text(lesson?.remedy),
    failure_preset: text(lesson?.failure_preset),
    remedy_preset: lesson?.failure_preset === name ? text(lesson.remedy_preset) : null,
  };
}
