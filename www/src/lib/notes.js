// What the page says about a preset, from the trainer's presetNotes(). The
// contract gives each note flat ({name, title, symptom, cause, remedy,
// remedy_preset}); the learner may nest the failure mode's text under
// `lesson` (shared by the failure preset and its remedy, with
// failure_preset). Either way the page gets one shape:
// {name, title, summary, symptom, cause, remedy, remedy_preset}, where
// remedy_preset is only set on a preset that shows a failure, since the
// remedy's own note has nothing further to apply.

export function normalizeNote(note) {
  const lesson = note.lesson ?? note;
  const failure = lesson.failure_preset ?? note.name;
  const text = (v) => (typeof v === 'string' && v.trim() !== '' ? v : null);
  return {
    name: note.name,
    title: text(note.title) ?? note.name,
    summary: text(note.summary),
    symptom: text(lesson.symptom),
    cause: text(lesson.cause),
    remedy: text(lesson.remedy),
    remedy_preset: failure === note.name && text(lesson.remedy_preset) !== note.name ? text(lesson.remedy_preset) : null,
  };
}
