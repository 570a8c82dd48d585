// What every element that holds a run answers to, <a2c-playground>,
// <a2c-run> and <a2c-figure> alike: the run's metrics and config, and
// Train, Pause, Reset and Step. A subclass gives `session`, its run
// (run/run.js), or null while it has none, and the static attributeTable,
// the attributes it takes besides the config fields (element-attributes.js).

export class RunHost extends HTMLElement {
  get metrics() {
    return this.session?.metrics ?? null;
  }

  get config() {
    return this.session?.config ?? null;
  }

  play() {
    this.session?.act('play');
  }

  pause() {
    this.session?.act('pause');
  }

  reset() {
    this.session?.act('reset');
  }

  step() {
    this.session?.act('step');
  }
}
