// Whether the A3C run of a comparison can be trained beside a run of these
// settings. The validator has the last word (some settings, such as several
// critic steps per update, have no A3C form), so the reason it gives is the
// one the page shows.

export class CompareGate {
  // check(config) → Promise<{errors: {field | "": message}}>: the validator.
  constructor(check) {
    this.check = check;
    this.key = null;
    this.answer = null;
  }

  // Resolves to null when the settings can be compared with `workers` A3C
  // workers, else to the validator's reason. A run that is itself A3C is
  // compared with plain A2C, which every valid setting allows. The answer
  // for the latest settings is kept, so asking again costs nothing.
  reason(settings, workers) {
    if ((settings.a3c_workers ?? 0) > 0) return Promise.resolve(null);
    const key = JSON.stringify([settings, workers]);
    if (key !== this.key) {
      this.key = key;
      this.answer = this.check({ ...settings, a3c_workers: workers }).then(
        ({ errors }) => (Object.keys(errors).length === 0 ? null : [...new Set(Object.values(errors))].join('; ')),
        (error) => error.message,
      );
    }
    return this.answer;
  }
}
