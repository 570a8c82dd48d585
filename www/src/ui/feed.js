// A panel's supply of data from the worker. It asks again only when the
// panel is shown, nothing is on its way, and what it would show (its key:
// the update, the slice of states) has changed; while training, no sooner
// than `every` ms after it last asked, so a panel never holds training up.

export class Feed {
  constructor(every) {
    this.every = every;
    this.key = null;
    this.at = -Infinity;
    this.pending = false;
  }

  // A new run, or new colours: the next poll asks afresh, and an answer
  // still on its way is dropped.
  forget() {
    this.key = null;
  }

  // fetch(): a promise of the data; show(value) gets it, unless the feed
  // has moved on meanwhile; failed(error) gets a refusal. Returns whether it asked.
  poll({ now, key, running, open }, fetch, show, failed) {
    if (!open || this.pending || key === this.key || (running && now - this.at < this.every)) return false;
    this.pending = true;
    this.key = key;
    this.at = now;
    fetch()
      .then((value) => {
        if (this.key === key) show(value);
      }, failed)
      .finally(() => {
        this.pending = false;
      });
    return true;
  }
}

// Whether a panel (a <details>) is open and not hidden: only then does it
// ask for data.
export function isOpen(panel) {
  return panel.open && !panel.hidden;
}
